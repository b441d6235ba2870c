// One participant as the lockstep drives it: the request and reply of the
// current step, the latest diagnostics it reported, and its clock. The
// coupling schemes move data between two channels; they never see an engine.
#pragma once

#include <cstdint>

#include "cosim.pb.h"
#include "participant.h"

namespace cosim::coupling {

// Time spent on one participant: computing (as it reports) and in total
// (computing + messaging + waiting), for summary.json.
struct ParticipantClock {
  double compute = 0;
  double total = 0;
};

class ParticipantChannel {
 public:
  explicit ParticipantChannel(Participant* participant) : participant_(participant) {}

  bool present() const { return participant_ != nullptr; }
  Participant& participant() const { return *participant_; }

  // Sends the request and waits for the reply to `step`; the clock counts both.
  void advance(int64_t step) { complete(step, true); }
  // Waits for the reply to a request already sent; the clock counts the wait.
  void collect(int64_t step) { complete(step, false); }

  wire::Request request;
  wire::Reply reply;
  wire::Diagnostics diagnostics;  // latest reported, may be older than the step
  ParticipantClock clock;
  int64_t failed_step = 0;  // the step a failed reply named, 0 if none did

 private:
  // Throws RunFailure when the reply is an error or answers another step.
  void complete(int64_t step, bool send_first);

  Participant* participant_;
};

}  // namespace cosim::coupling
