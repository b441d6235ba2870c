// grain_service: the grain side of the co-simulation as a process. A thin
// adapter: the logic is in GrainServiceCore, the wire in cosim_transport.
#include <memory>

#include "grain_service_core.h"
#include "service_main.h"

int main(int argc, char** argv) {
  return cosim::transport::service_main(
      argc, argv, "grain", [](const cosim::LoadedScene& loaded, const std::string& run_folder) {
        return std::make_unique<cosim::GrainServiceCore>(loaded, run_folder);
      });
}
