#include "in_process_participant.h"

#include "fluid_service_core.h"
#include "grain_service_core.h"

namespace cosim {

Participants make_in_process_participants(const LoadedScene& loaded,
                                          const std::string& output_folder) {
  Participants participants;
  if (loaded.scene.has_fluid()) {
    participants.fluid = std::make_unique<coupling::InProcessParticipant>(
        "fluid", std::make_unique<FluidServiceCore>(loaded, output_folder));
  }
  if (loaded.scene.has_grains()) {
    participants.grain = std::make_unique<coupling::InProcessParticipant>(
        "grain", std::make_unique<GrainServiceCore>(loaded, output_folder));
  }
  return participants;
}

}  // namespace cosim
