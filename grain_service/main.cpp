// grain_service: the grain side of the co-simulation as a process. A thin
// adapter: the logic is in GrainServiceCore, the wire in cosim_transport.
#include <memory>

#include "grain_service_core.h"
#include "lammps_ranks.h"
#include "service_main.h"

int main(int argc, char** argv) {
  // Under mpirun (--grain-ranks N) the ranks other than 0 follow rank 0's
  // LAMMPS engine and never touch the wire.
  if (cosim::grain::lammps::start_ranks() != 0) return cosim::grain::lammps::follow_rank0();
  return cosim::transport::service_main(
      argc, argv, "grain", [](const cosim::LoadedScene& loaded, const std::string& run_folder) {
        return std::make_unique<cosim::GrainServiceCore>(loaded, run_folder);
      });
}
