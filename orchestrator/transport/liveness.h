// How the two ends of a connection tell a busy peer from a lost one. A service
// publishes a heartbeat from its own thread while the process lives, so a long
// engine step is not mistaken for a hang; a killed or stopped (SIGSTOP)
// process falls silent, and the orchestrator gives up on it after
// heartbeat_timeout.
#pragma once

#include <chrono>

namespace cosim::transport {

struct Liveness {
  std::chrono::milliseconds heartbeat_interval{200};
  // Counted from the last heartbeat heard, so a lost service is detected at
  // most this long after it stopped.
  std::chrono::milliseconds heartbeat_timeout{2000};
  // How long a client waits for a service that has not come up yet.
  std::chrono::milliseconds startup_timeout{10000};
  // How often wait loops wake to check the clock and the stop flag.
  std::chrono::milliseconds poll_interval{50};
};

}  // namespace cosim::transport
