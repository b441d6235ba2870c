// SIGTERM and SIGINT as a request to stop: the handler only sets a flag, and
// the transport's wait loops, which wake at least every 100 ms, act on it.
// A service then stops serving cleanly; the orchestrator ends the run as a
// failure with its outputs written so far intact.
#pragma once

namespace cosim::transport {

// Idempotent. Without SA_RESTART, so that blocking calls return early.
void install_stop_signal_handlers();

bool stop_requested();

// The signal that asked to stop (0 if none), for messages.
int stop_signal();

// Asks the kernel for SIGTERM when the parent process ends, however it ends
// (even by SIGKILL): the launcher's children then stop with it instead of
// living on as orphans. Linux only; elsewhere a no-op.
void stop_with_parent();

}  // namespace cosim::transport
