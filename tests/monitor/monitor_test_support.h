// Shared by the monitor tests: short scenes, in-process runs with an
// observer, plain ZeroMQ subscribers, and temporary paths named per process.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "in_process_participant.h"
#include "lockstep.h"
#include "monitor_publisher.h"
#include "scene_loader.h"

namespace cosim::monitor_test {

namespace fs = std::filesystem;
using cosim::monitor::MonitorPublisher;
using cosim::monitor::PublisherOptions;
using cosim::wire::MonitorFrame;

inline const std::string kDamBreak = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";
inline const std::string kDryCollapse =
    std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt";

// Named per process: other build folders may run these tests at the same time.
inline std::string unique_name(const std::string& name) {
  return "cosim_monitor_" + std::to_string(getpid()) + "_" + name;
}

// Run folders and sockets made here, removed when the tests end.
class TemporaryPaths : public ::testing::Environment {
 public:
  static fs::path add(const fs::path& path) {
    paths().push_back(path);
    return path;
  }
  void TearDown() override {
    std::error_code ignored;
    for (const auto& path : paths()) fs::remove_all(path, ignored);
  }

 private:
  static std::vector<fs::path>& paths() {
    static std::vector<fs::path> all;
    return all;
  }
};
inline const auto* const kTemporaryPaths = ::testing::AddGlobalTestEnvironment(new TemporaryPaths);

inline fs::path fresh_folder(const std::string& name) {
  const fs::path folder = TemporaryPaths::add(fs::temp_directory_path() / unique_name(name));
  fs::remove_all(folder);
  return folder;
}

inline std::string ipc_endpoint(const std::string& name) {
  return "ipc://" +
         TemporaryPaths::add(fs::temp_directory_path() / (unique_name(name) + ".sock")).string();
}

inline cosim::LoadedScene dam_break(int cells_per_reference, double end_T) {
  return cosim::load_scene(
      kDamBreak, {"fluid.resolution.cells_per_reference=" + std::to_string(cells_per_reference),
                  "run.end.T=" + std::to_string(end_T)});
}

inline double run_seconds(const cosim::LoadedScene& loaded, const std::string& folder,
                          cosim::RunObserver* observer) {
  cosim::RunOptions options{folder, false, observer};
  auto participants = cosim::make_in_process_participants(loaded, folder);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

inline zmq::socket_t subscriber(zmq::context_t& context, const std::string& endpoint) {
  zmq::socket_t socket(context, zmq::socket_type::sub);
  socket.set(zmq::sockopt::linger, 0);
  socket.set(zmq::sockopt::subscribe, "");
  socket.connect(endpoint);
  return socket;
}

// Frames until the final one or until the timeout; asserts they decode.
inline std::vector<MonitorFrame> read_until_final(zmq::socket_t& socket,
                                                  std::chrono::seconds timeout) {
  std::vector<MonitorFrame> frames;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  socket.set(zmq::sockopt::rcvtimeo, 200);
  while (std::chrono::steady_clock::now() < deadline) {
    zmq::message_t message;
    if (!socket.recv(message)) continue;
    MonitorFrame frame;
    EXPECT_TRUE(frame.ParseFromArray(message.data(), static_cast<int>(message.size())));
    frames.push_back(frame);
    if (frame.final()) break;
  }
  return frames;
}

inline void wait_for_frames(const MonitorPublisher& publisher, uint64_t count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (publisher.frames_sent() < count && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

}  // namespace cosim::monitor_test
