// The requirement, timed: a subscriber that never reads does not
// slow the run. Its own file so that ctest runs it alone (RUN_SERIAL, see
// tests/CMakeLists.txt): a timing taken beside another test measures that test.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "monitor_test_support.h"

using namespace cosim::monitor_test;

// The requirement: a subscriber that never reads does not slow the
// run. Same scene, same process, interleaved: no publisher, a publisher with
// nobody listening, and a publisher whose only subscriber is connected over
// tcp with tiny buffers and never reads. The publisher runs at 100 frames a
// second with the field at stride 1 (about 48 kB a frame), twenty times its
// default rate, so that the subscriber's queue certainly fills. The machine is
// shared and its noise only ever slows a run down, so each configuration's
// time is its best of seven short runs, taken in rotating order.
//
// The fluid runs on one OpenMP thread here: on a loaded 2-core machine two
// OpenMP threads spin at their barriers, and any third runnable thread (the
// publisher's, ZeroMQ's, or another user's) stalls both, which measures the
// machine rather than the subscriber (seen here: 0.43 s on one thread against
// 1.4 to 2.4 s on two, with or without monitoring).
TEST(MonitorStream, ASubscriberThatNeverReadsDoesNotSlowTheRun) {
  omp_set_num_threads(1);
  const auto loaded = dam_break(48, 2.5);
  double bare = 1e30, idle = 1e30, stuck = 1e30;
  uint64_t sent_to_stuck = 0;
  size_t stuck_received = 0;
  PublisherOptions options;
  options.endpoint = "tcp://127.0.0.1:*";
  options.frame_rate_hz = 100;
  options.field_samples_across = 1 << 20;
  const std::string folder = fresh_folder("stuck").string();
  auto time_bare = [&] { bare = std::min(bare, run_seconds(loaded, folder, nullptr)); };
  auto time_idle = [&] {
    MonitorPublisher publisher(loaded, options);
    idle = std::min(idle, run_seconds(loaded, folder, &publisher));
  };
  auto time_stuck = [&] {
    zmq::context_t context(1);
    zmq::socket_t never_reads(context, zmq::socket_type::sub);
    never_reads.set(zmq::sockopt::rcvhwm, 1);
    never_reads.set(zmq::sockopt::rcvbuf, 4096);
    never_reads.set(zmq::sockopt::linger, 0);
    never_reads.set(zmq::sockopt::subscribe, "");
    MonitorPublisher publisher(loaded, options);
    never_reads.connect(publisher.endpoint());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stuck = std::min(stuck, run_seconds(loaded, folder, &publisher));
    sent_to_stuck = publisher.frames_sent();
    // Only now read what queued up: far fewer than were sent.
    never_reads.set(zmq::sockopt::rcvtimeo, 100);
    zmq::message_t message;
    stuck_received = 0;
    while (never_reads.recv(message)) ++stuck_received;
  };
  // Each round in another order, so that a slow spell of the machine does
  // not always fall on the same configuration.
  const std::vector<std::function<void()>> configurations = {time_bare, time_idle, time_stuck};
  for (size_t round = 0; round < 7; ++round) {
    for (size_t k = 0; k < configurations.size(); ++k) {
      configurations[(round + k) % configurations.size()]();
    }
  }
  std::printf(
      "wall time: no publisher %.3f s, nobody listening %.3f s, stuck subscriber %.3f s "
      "(ratio %.3f, %.3f); %llu frames sent, %zu reached the stuck subscriber\n",
      bare, idle, stuck, stuck / bare, stuck / idle, static_cast<unsigned long long>(sent_to_stuck),
      stuck_received);
  ASSERT_GT(bare, 0.25) << "the run is too short to time";
  // The claim: the subscriber that never reads costs the run nothing.
  EXPECT_LT(stuck / idle, 1.2);
  // And the publisher itself, at 20 times its default rate with the full field.
  EXPECT_LT(stuck / bare, 1.2);
  // Enough frames to overflow the stuck subscriber's queue (one message of
  // high-water mark and a 4 kB buffer, against ~48 kB frames) many times
  // over; a quiet machine runs the scene in ~0.6 s, about 50 frames at 100 Hz.
  EXPECT_GT(sent_to_stuck, 20u);
  EXPECT_LT(stuck_received, sent_to_stuck / 2) << "the subscriber did not fall behind";
}
