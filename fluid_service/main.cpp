// fluid_service: the fluid side of the co-simulation as a process. A thin
// adapter: the logic is in FluidServiceCore, the wire in cosim_transport.
#include <memory>

#include "fluid_service_core.h"
#include "service_main.h"

int main(int argc, char** argv) {
  return cosim::transport::service_main(
      argc, argv, "fluid", [](const cosim::LoadedScene& loaded, const std::string& run_folder) {
        return std::make_unique<cosim::FluidServiceCore>(loaded, run_folder);
      });
}
