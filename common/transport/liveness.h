// How the two ends of a connection tell a busy peer from a lost one. While it
// awaits a reply, the orchestrator pings the service's heartbeat endpoint;
// the service answers from its own thread while the process lives, so a long
// engine step is not mistaken for a hang; a killed or stopped (SIGSTOP)
// process falls silent, and the orchestrator gives up on it after
// heartbeat_timeout. A main thread that is alive but stuck is caught by the
// reply deadlines.
#pragma once

#include <chrono>

namespace cosim::transport {

struct Liveness {
  // Between two pings.
  std::chrono::milliseconds heartbeat_interval{200};
  // Counted from the oldest ping not answered: 1.5 s keeps detection within
  // 2 s of the loss; a sleeping heartbeat thread is not starved for that long
  // even on a loaded machine.
  std::chrono::milliseconds heartbeat_timeout{1500};
  // How long a client waits for a service that has not come up yet.
  std::chrono::milliseconds startup_timeout{10000};
  // How long a reply may take once its request is sent, however alive the
  // heartbeat (a wedged main thread, a reply libzmq dropped): a step, and
  // any other request (a handshake that builds a sample, a checkpoint, the
  // final outputs). Zero: no limit. The orchestrator derives them from the
  // scene (request_deadline.h).
  std::chrono::milliseconds step_reply_deadline{0};
  std::chrono::milliseconds other_reply_deadline{0};
  // How often wait loops wake to check the clock and the stop flag.
  std::chrono::milliseconds poll_interval{50};
};

}  // namespace cosim::transport
