// The monitoring stream end to end, in one process: the publisher as the
// lockstep run's observer, ZeroMQ subscribers joining mid-run, the frames
// they get, failed runs, dry scenes and CURVE. The timing proof is in
// test_monitor_timing.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>
#include <zmq.hpp>

#include "bad_input.h"
#include "failing_service_core.h"
#include "fluid_service_core.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "monitor_publisher.h"
#include "monitor_test_support.h"
#include "scene_loader.h"
#include "subscription_flood.h"

using namespace cosim::monitor_test;

TEST(MonitorEndpoint, OnlyLoopbackAndIpcPassWithoutTheRemoteOption) {
  EXPECT_TRUE(cosim::monitor::is_local_endpoint("tcp://127.0.0.1:5570"));
  EXPECT_TRUE(cosim::monitor::is_local_endpoint("tcp://localhost:5570"));
  EXPECT_TRUE(cosim::monitor::is_local_endpoint("tcp://[::1]:5570"));
  EXPECT_TRUE(cosim::monitor::is_local_endpoint("ipc:///tmp/x.sock"));
  EXPECT_FALSE(cosim::monitor::is_local_endpoint("tcp://*:5570"));
  EXPECT_FALSE(cosim::monitor::is_local_endpoint("tcp://0.0.0.0:5570"));
  EXPECT_FALSE(cosim::monitor::is_local_endpoint("tcp://192.168.1.4:5570"));
  EXPECT_FALSE(cosim::monitor::is_local_endpoint("tcp://[::]:5570"));
  const auto loaded = dam_break(20, 0.1);
  PublisherOptions options;
  options.endpoint = "tcp://*:5570";
  EXPECT_THROW(MonitorPublisher(loaded, options), cosim::BadInput);
  options.endpoint = "tcp://127.0.0.1:*";
  options.frame_rate_hz = 0;
  EXPECT_THROW(MonitorPublisher(loaded, options), cosim::BadInput);
}

// Beyond loopback, --monitor-remote is not enough: the stream must be
// encrypted, so that only viewers holding the key can read (or flood) it.
TEST(MonitorEndpoint, BeyondLoopbackACurveKeyIsRequired) {
  const auto loaded = dam_break(20, 0.1);
  PublisherOptions options;
  options.endpoint = "tcp://*:*";
  options.allow_remote = true;
  try {
    MonitorPublisher publisher(loaded, options);
    FAIL() << "published beyond loopback without a key on " << publisher.endpoint();
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("needs CURVE"), std::string::npos) << e.what();
  }
  char public_key[41], secret_key[41];
  ASSERT_EQ(zmq_curve_keypair(public_key, secret_key), 0);
  options.curve_secret_key = secret_key;
  EXPECT_NO_THROW(MonitorPublisher(loaded, options));
  EXPECT_EQ(cosim::monitor::curve_public_key(secret_key), std::string(public_key));
}

TEST(MonitorEndpoint, SceneBlockThenCommandLine) {
  auto loaded = cosim::load_scene(
      kDamBreak, {"monitoring.endpoint=ipc:///tmp/scene.sock", "monitoring.frame_rate_hz=12"});
  auto options = cosim::monitor::publisher_options(loaded.scene, "", false);
  EXPECT_EQ(options.endpoint, "ipc:///tmp/scene.sock");
  EXPECT_DOUBLE_EQ(options.frame_rate_hz, 12);
  options = cosim::monitor::publisher_options(loaded.scene, "tcp://127.0.0.1:6000", true);
  EXPECT_EQ(options.endpoint, "tcp://127.0.0.1:6000");
  EXPECT_TRUE(options.allow_remote);
  options = cosim::monitor::publisher_options(dam_break(20, 0.1).scene, "", false);
  EXPECT_EQ(options.endpoint, cosim::monitor::kDefaultMonitorEndpoint);
  EXPECT_DOUBLE_EQ(options.frame_rate_hz, cosim::monitor::kDefaultFrameRateHz);
}

TEST(MonitorFrameWire, RoundTrip) {
  MonitorFrame frame;
  frame.set_sequence(7);
  frame.set_step(1234);
  frame.set_t_nondimensional(1.5);
  frame.mutable_field()->set_nx(2);
  frame.mutable_field()->set_ny(1);
  frame.mutable_field()->set_fill(std::string("\xff\x80", 2));
  frame.add_grain_x(0.25);
  frame.add_grain_radius(0.001);
  auto* probe = frame.add_probes();
  probe->set_name("front");
  probe->set_value(0.1);
  frame.set_final(true);
  frame.set_status("failed");
  frame.set_reason("the fluid became non-finite");
  MonitorFrame decoded;
  ASSERT_TRUE(decoded.ParseFromString(frame.SerializeAsString()));
  EXPECT_EQ(decoded.SerializeAsString(), frame.SerializeAsString());
  EXPECT_EQ(decoded.field().fill(), std::string("\xff\x80", 2));
  EXPECT_EQ(decoded.probes(0).name(), "front");
  EXPECT_EQ(decoded.reason(), "the fluid became non-finite");
}

// Two subscribers join once the run is under way: both get frames of
// increasing sequence and step, fields that match their size, the probes, and
// the final frame that says the run completed.
TEST(MonitorStream, LateJoinersGetIncreasingFramesAndTheEnd) {
  const auto loaded = dam_break(60, 2.5);
  PublisherOptions options;
  options.endpoint = ipc_endpoint("late_join");
  options.frame_rate_hz = 20;
  MonitorPublisher publisher(loaded, options);
  std::thread run([&] { run_seconds(loaded, fresh_folder("late_join").string(), &publisher); });
  wait_for_frames(publisher, 3);
  zmq::context_t context(1);
  auto first = subscriber(context, publisher.endpoint());
  auto second = subscriber(context, publisher.endpoint());
  std::vector<MonitorFrame> second_frames;
  std::thread second_reader(
      [&] { second_frames = read_until_final(second, std::chrono::seconds(60)); });
  const auto frames = read_until_final(first, std::chrono::seconds(60));
  second_reader.join();
  run.join();

  for (const std::vector<MonitorFrame>* received : {&frames, &std::as_const(second_frames)}) {
    ASSERT_GE(received->size(), 3u) << "the run was too short to see frames mid-run";
    EXPECT_GT(received->front().step(), 0) << "joined mid-run, so the first frame is not step 0";
    EXPECT_GT(received->front().sequence(), 1u);
    for (size_t i = 1; i < received->size(); ++i) {
      EXPECT_GT((*received)[i].sequence(), (*received)[i - 1].sequence());
      EXPECT_GE((*received)[i].step(), (*received)[i - 1].step());
      if (!(*received)[i].final()) {
        EXPECT_GT((*received)[i].step(), (*received)[i - 1].step());
      }
    }
    const MonitorFrame& last = received->back();
    ASSERT_TRUE(last.final());
    EXPECT_EQ(last.status(), "completed");
    EXPECT_EQ(last.step(), last.total_steps());
    EXPECT_EQ(last.scene(), "dam_break");
    EXPECT_TRUE(last.has_fluid());
    EXPECT_FALSE(last.has_grains());
    for (const auto& frame : *received) {
      if (frame.final()) continue;
      ASSERT_TRUE(frame.has_field());
      EXPECT_EQ(frame.field().nx(), 210);  // 7 a at 60 cells per a, stride 2 (<= 240)
      EXPECT_EQ(static_cast<int>(frame.field().fill().size()),
                frame.field().nx() * frame.field().ny());
      EXPECT_EQ(frame.field().type().size(), frame.field().fill().size());
      EXPECT_NEAR(frame.mass_drift(), 0.0, 1e-6);
      EXPECT_GT(frame.steps_per_second(), 0);
      EXPECT_FALSE(frame.probes().empty());
    }
  }
  // Throttled: about 20 frames a second, never one per step.
  EXPECT_LT(frames.size(), static_cast<size_t>(frames.back().total_steps() / 4));
}

// A run that fails ends its stream with a final frame that says so and why.
TEST(MonitorStream, TheFinalFrameOfAFailedRunGivesTheReason) {
  const auto loaded = dam_break(20, 0.5);
  PublisherOptions options;
  options.endpoint = ipc_endpoint("failed");
  MonitorPublisher publisher(loaded, options);
  zmq::context_t context(1);
  auto socket = subscriber(context, publisher.endpoint());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the subscription land
  const std::string folder = fresh_folder("failed").string();
  auto participants = cosim::make_in_process_participants(loaded, folder);
  participants.fluid = std::make_unique<cosim::coupling::InProcessParticipant>(
      "fluid", std::make_unique<cosim::test_support::FailingServiceCore>(
                   std::make_unique<cosim::FluidServiceCore>(loaded, folder), 40));
  cosim::RunOptions run_options{folder, false, &publisher};
  EXPECT_EQ(cosim::run_scene(loaded, participants, run_options), cosim::kExitRunFailure);
  const auto frames = read_until_final(socket, std::chrono::seconds(10));
  ASSERT_FALSE(frames.empty());
  const MonitorFrame& last = frames.back();
  ASSERT_TRUE(last.final());
  EXPECT_EQ(last.status(), "failed");
  EXPECT_NE(last.reason().find("failed at step 40"), std::string::npos) << last.reason();
  // The last step the orchestrator saw: a grain-free run sees the end of
  // each request, which may cover several steps.
  EXPECT_GT(last.step(), 0);
  EXPECT_LE(last.step(), 39);
  EXPECT_LT(last.step(), last.total_steps());
}

// Dry scenes send no fluid field, but the grain service includes its bodies
// when a frame is due.
TEST(MonitorStream, DryScenesCarryGrains) {
  const auto loaded = cosim::load_scene(kDryCollapse, {"run.end.seconds=0.05"});
  PublisherOptions options;
  options.endpoint = ipc_endpoint("dry");
  options.frame_rate_hz = 50;
  MonitorPublisher publisher(loaded, options);
  zmq::context_t context(1);
  auto socket = subscriber(context, publisher.endpoint());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let the subscription land
  std::thread run([&] { run_seconds(loaded, fresh_folder("dry").string(), &publisher); });
  const auto frames = read_until_final(socket, std::chrono::seconds(60));
  run.join();
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(frames.back().final());
  for (const auto& frame : frames) {
    EXPECT_FALSE(frame.has_field());
    EXPECT_TRUE(frame.has_grains());
    ASSERT_GT(frame.grain_x_size(), 10);
    EXPECT_EQ(frame.grain_y_size(), frame.grain_x_size());
    EXPECT_EQ(frame.grain_radius_size(), frame.grain_x_size());
    for (int g = 0; g < frame.grain_x_size(); ++g) {
      EXPECT_GT(frame.grain_radius(g), 0);
      EXPECT_GE(frame.grain_x(g), 0);
      EXPECT_LE(frame.grain_x(g), frame.domain_length());
    }
  }
}

// With a CURVE key the stream is encrypted: a viewer that knows the run's
// public key gets the frames, one that does not gets none.
TEST(MonitorStream, ACurveKeyedStreamReachesOnlyViewersWithTheKey) {
  char public_key[41], secret_key[41];
  ASSERT_EQ(zmq_curve_keypair(public_key, secret_key), 0) << "libzmq without CURVE";
  const auto loaded = dam_break(20, 1.0);
  PublisherOptions options;
  options.endpoint = "tcp://127.0.0.1:*";
  options.curve_secret_key = secret_key;
  MonitorPublisher publisher(loaded, options);
  zmq::context_t context(1);
  auto plain = subscriber(context, publisher.endpoint());
  zmq::socket_t keyed(context, zmq::socket_type::sub);
  char viewer_public[41], viewer_secret[41];
  ASSERT_EQ(zmq_curve_keypair(viewer_public, viewer_secret), 0);
  keyed.set(zmq::sockopt::curve_serverkey, std::string(public_key, 40));
  keyed.set(zmq::sockopt::curve_publickey, std::string(viewer_public, 40));
  keyed.set(zmq::sockopt::curve_secretkey, std::string(viewer_secret, 40));
  keyed.set(zmq::sockopt::linger, 0);
  keyed.set(zmq::sockopt::subscribe, "");
  keyed.connect(publisher.endpoint());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::thread run([&] { run_seconds(loaded, fresh_folder("curve").string(), &publisher); });
  const auto frames = read_until_final(keyed, std::chrono::seconds(30));
  run.join();
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(frames.back().final());
  EXPECT_EQ(frames.back().status(), "completed");
  plain.set(zmq::sockopt::rcvtimeo, 500);
  zmq::message_t message;
  EXPECT_FALSE(plain.recv(message)) << "a viewer without the key read the stream";
}

TEST(MonitorEndpoint, KeyFilesMustHoldAZ85SecretKey) {
  char public_key[41], secret_key[41];
  ASSERT_EQ(zmq_curve_keypair(public_key, secret_key), 0);
  const fs::path good = TemporaryPaths::add(fs::temp_directory_path() / unique_name("good.key"));
  const fs::path bad = TemporaryPaths::add(fs::temp_directory_path() / unique_name("bad.key"));
  std::ofstream(good) << secret_key << "\n";
  std::ofstream(bad) << "not a key\n";
  EXPECT_EQ(cosim::monitor::read_curve_secret_key(good.string()), std::string(secret_key));
  EXPECT_THROW(cosim::monitor::read_curve_secret_key(bad.string()), cosim::BadInput);
  EXPECT_THROW(cosim::monitor::read_curve_secret_key("/nonexistent/monitor.key"), cosim::BadInput);
}

// A flood of distinct subscriptions (60,000 random 40-byte topics) grew the
// PUB socket's subscription tree by about 100 MB, never freed while the
// flooder stayed connected. The publisher keeps memory bounded, and a viewer
// that subscribed before the flood gets frames again after it.
TEST(MonitorStream, ASubscriptionFloodKeepsMemoryBoundedAndViewersServed) {
  const auto loaded = dam_break(20, 1.0);
  PublisherOptions options;
  const int port = cosim::testing_support::free_port_pair();
  options.endpoint = "tcp://127.0.0.1:" + std::to_string(port);
  options.frame_rate_hz = 20;
  MonitorPublisher publisher(loaded, options);
  std::atomic<bool> stop{false};
  // Frames by hand, 20 a second, as a run would hand them over.
  std::thread frames;
  struct Joiner {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~Joiner() {
      stop.store(true);
      if (thread.joinable()) thread.join();
    }
  } joiner{stop, frames};
  frames = std::thread([&] {
    for (int64_t step = 1; !stop.load(); ++step) {
      cosim::StepObservation observation;
      observation.step = step;
      observation.total_steps = 1000000000;
      if (publisher.monitor_field_stride(step) != 0) publisher.observe(observation);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  zmq::context_t context(1);
  auto viewer = subscriber(context, publisher.endpoint());
  viewer.set(zmq::sockopt::rcvtimeo, 5000);
  zmq::message_t message;
  ASSERT_TRUE(viewer.recv(message)) << "no frame before the flood";
  const int64_t before = cosim::testing_support::resident_bytes();
  int64_t sent = 0;
  for (int flood = 0; flood < 2; ++flood) {
    sent += cosim::testing_support::flood_subscriptions(port, 60000, 40,
                                                        std::chrono::milliseconds(1500));
  }
  const int64_t grown = cosim::testing_support::resident_bytes() - before;
  std::printf(
      "resident memory grew by %.1f MB under two floods (%lld subscriptions sent, the socket "
      "bound afresh %llu times)\n",
      static_cast<double>(grown) / 1e6, static_cast<long long>(sent),
      static_cast<unsigned long long>(publisher.reopenings()));
  // Frames queued before and during the flood are drained; a fresh one must come.
  const uint64_t sent_before = publisher.frames_sent();
  bool fresh = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!fresh && std::chrono::steady_clock::now() < deadline) {
    fresh = viewer.recv(message).has_value() && publisher.frames_sent() > sent_before;
  }
  EXPECT_LT(grown, int64_t{20} << 20);
  EXPECT_TRUE(fresh) << "the viewer got no frame after the flood";
}
