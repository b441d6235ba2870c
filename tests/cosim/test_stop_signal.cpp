// The first stop signal names the stop. A Ctrl-C reaches the whole process
// group, and the launcher then sends SIGTERM to its children; both can be
// pending at once, and the one the kernel delivers second must not rename
// the stop. Each case runs in a child process, so that this test's own
// signal dispositions stay untouched.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <gtest/gtest.h>

#include "stop_signal.h"

namespace {

// In a child: the handlers installed, `first` then `second` made pending
// while both are blocked, then unblocked together; exits with the signal
// stop_signal() names.
int stop_signal_after(int first, int second) {
  const pid_t child = fork();
  if (child == 0) {
    cosim::transport::install_stop_signal_handlers();
    sigset_t both;
    sigemptyset(&both);
    sigaddset(&both, SIGINT);
    sigaddset(&both, SIGTERM);
    sigprocmask(SIG_BLOCK, &both, nullptr);
    raise(first);
    raise(second);
    sigprocmask(SIG_UNBLOCK, &both, nullptr);
    _exit(cosim::transport::stop_signal());
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(StopSignal, AnInterruptStaysTheCauseWhenATerminateIsPendingWithIt) {
  // The kernel delivers the lower-numbered SIGINT first; without both
  // signals masked in each handler, SIGTERM's handler ran on top of it
  // before SIGINT's had recorded anything.
  EXPECT_EQ(stop_signal_after(SIGINT, SIGTERM), SIGINT);
}

TEST(StopSignal, OneSignalAloneIsTheCause) {
  EXPECT_EQ(stop_signal_after(SIGTERM, SIGTERM), SIGTERM);
  EXPECT_EQ(stop_signal_after(SIGINT, SIGINT), SIGINT);
}

}  // namespace
