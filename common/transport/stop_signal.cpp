#include "stop_signal.h"

#include <atomic>
#include <csignal>

#ifdef __linux__
#include <sys/prctl.h>
#include <unistd.h>
#endif

namespace cosim::transport {

namespace {

std::atomic<int> received_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free flag");

// The first stop signal is the cause: the launcher's own SIGTERM to its
// children after a Ctrl-C must not rename it.
extern "C" void on_stop_signal(int signal_number) {
  int none = 0;
  received_signal.compare_exchange_strong(none, signal_number);
}

}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  // Both blocked while either handler runs: with SIGINT and SIGTERM pending
  // together, the kernel would otherwise start SIGTERM's handler on top of
  // SIGINT's before that one had recorded anything.
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = 0;
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
}

bool stop_requested() {
  return received_signal.load() != 0;
}

int stop_signal() {
  return received_signal.load();
}

void stop_with_parent() {
#ifdef __linux__
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The parent may have gone before the request was made: then init (or a
  // subreaper) has adopted this process already.
  if (getppid() == 1) {
    int none = 0;
    received_signal.compare_exchange_strong(none, SIGTERM);
  }
#endif
}

}  // namespace cosim::transport
