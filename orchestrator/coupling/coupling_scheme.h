// The coupling schemes: how one coupled step moves the grains' states to the
// fluid and the fluid's forces to the grains. They see two channels and the
// wire messages, never an engine.
//
// Both start the same way: the grains advance under the forces of the
// previous step (none at step 0). Serial (Gauss-Seidel, serial_scheme.cpp):
// the fluid then maps the grains' new states. Parallel (Jacobi,
// parallel_scheme.cpp): the fluid maps the states of the previous step, so
// both compute at once.
#pragma once

#include <cstdint>

#include "participant_channel.h"

namespace cosim::coupling {

// Both channels hold their step request (step number and outputs) already.
void advance_serial(int64_t step, ParticipantChannel& grain, ParticipantChannel& fluid);
// Step 0 only places the grains: it runs serially.
void advance_parallel(int64_t step, ParticipantChannel& grain, ParticipantChannel& fluid);

// The grains' loads for `step`: the fluid's forces of the step before.
inline void pass_previous_forces(int64_t step, const ParticipantChannel& fluid,
                                 ParticipantChannel& grain) {
  auto* loads = grain.request.mutable_step()->mutable_loads();
  if (step > 0) {
    *loads = fluid.reply.step().forces();
  } else {
    loads->Clear();
  }
}

}  // namespace cosim::coupling
