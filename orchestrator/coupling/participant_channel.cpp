#include "participant_channel.h"

#include <chrono>
#include <string>

#include "bad_input.h"

namespace cosim::coupling {

void ParticipantChannel::complete(int64_t step, bool send_first) {
  const auto t0 = std::chrono::steady_clock::now();
  if (send_first) participant_->send(request);
  participant_->receive(reply);
  const auto t1 = std::chrono::steady_clock::now();
  if (reply.has_error()) {
    // A request for several steps may fail before its last.
    if (reply.error().step() > 0) failed_step = reply.error().step();
    throw RunFailure("the " + participant_->name() + " service failed at step " +
                     std::to_string(reply.error().step() > 0 ? reply.error().step() : step) + ": " +
                     reply.error().message());
  }
  if (!reply.has_step() || reply.step().step() != step) {
    throw RunFailure("the " + participant_->name() + " service answered step " +
                     std::to_string(step) + " out of turn");
  }
  clock.total += std::chrono::duration<double>(t1 - t0).count();
  clock.compute += reply.step().compute_seconds();
  if (reply.step().has_diagnostics()) diagnostics = reply.step().diagnostics();
}

}  // namespace cosim::coupling
