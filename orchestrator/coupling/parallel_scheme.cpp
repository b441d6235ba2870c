// Parallel (Jacobi) coupling: both participants compute step k at once from
// step k-1's data.
#include <chrono>

#include "coupling_scheme.h"

namespace cosim::coupling {

void advance_parallel(int64_t step, ParticipantChannel& grain, ParticipantChannel& fluid) {
  if (step == 0) {
    advance_serial(step, grain, fluid);
    return;
  }
  pass_previous_forces(step, fluid, grain);
  *fluid.request.mutable_step()->mutable_bodies() = grain.reply.step().bodies();
  const auto t0 = std::chrono::steady_clock::now();
  grain.participant().send(grain.request);
  fluid.participant().send(fluid.request);
  const auto t1 = std::chrono::steady_clock::now();
  // Each clock counts from the moment both requests were out.
  grain.clock.total += std::chrono::duration<double>(t1 - t0).count();
  grain.collect(step);
  fluid.collect(step);
}

}  // namespace cosim::coupling
