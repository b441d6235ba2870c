// Serial (Gauss-Seidel) coupling: grains first, then the fluid on the
// grains' new states.
#include "coupling_scheme.h"

namespace cosim::coupling {

void advance_serial(int64_t step, ParticipantChannel& grain, ParticipantChannel& fluid) {
  pass_previous_forces(step, fluid, grain);
  grain.advance(step);
  *fluid.request.mutable_step()->mutable_bodies() = grain.reply.step().bodies();
  fluid.advance(step);
}

}  // namespace cosim::coupling
