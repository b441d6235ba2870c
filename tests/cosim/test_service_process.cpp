// The fluid service as a real process, over ipc and tcp loopback: what it
// does with bytes that are not requests, with a peer of another protocol
// version or scene, with Finish and SIGTERM; and how RemoteParticipant tells
// a lost service (SIGSTOP, never started) from a busy one.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "bad_input.h"
#include "frame.h"
#include "lockstep.h"
#include "remote_participant.h"
#include "scene_loader.h"
#include "serve.h"
#include "service_core.h"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

const std::string kScene = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";
const std::vector<std::string> kOverrides = {"run.end.T=0.3",
                                             "fluid.resolution.cells_per_reference=20",
                                             "outputs.profiles[1].T=0.1",
                                             "outputs.profiles[2].T=0.2",
                                             "outputs.snapshots[1].T=0.1",
                                             "outputs.snapshots[2].T=0.2",
                                             "outputs.snapshots[3].T=0.3"};

// One service under test: its executable, a small scene it serves, and the
// engine the orchestrator would ask it for.
struct ServiceCase {
  std::string role;
  std::string transport;
  std::string scene;
  std::vector<std::string> overrides;
  std::string engine;
  std::string executable() const {
    return std::string(COSIM_BINARY_DIR) + "/" + role + "_service/" + role + "_service";
  }
};

// For gtest's messages.
void PrintTo(const ServiceCase& service, std::ostream* out) {
  *out << service.role << " service over " << service.transport;
}

ServiceCase fluid_case(const std::string& transport) {
  return {"fluid", transport, kScene, kOverrides, "lbm"};
}

// A column of a few dozen discs: the sample is built in a fraction of a second.
ServiceCase grain_case(const std::string& transport) {
  return {"grain",
          transport,
          std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt",
          {"run.end.seconds=0.01", "grains.sample.column_height=0.005",
           "grains.sample.column_width=0.005", "grains.gate_x=0.005"},
          "dem"};
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A loopback port P with P + 1 (the heartbeat) free too, as the kernel hands
// them out now.
int free_port_pair() {
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int probe = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = 0;
    socklen_t length = sizeof address;
    bind(probe, reinterpret_cast<sockaddr*>(&address), sizeof address);
    getsockname(probe, reinterpret_cast<sockaddr*>(&address), &length);
    const int port = ntohs(address.sin_port);
    const int next = socket(AF_INET, SOCK_STREAM, 0);
    address.sin_port = htons(static_cast<uint16_t>(port + 1));
    const bool next_free = bind(next, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    close(next);
    close(probe);
    if (next_free && port < 65534) return port;
  }
  throw std::runtime_error("no free port pair");
}

std::string make_endpoint(const std::string& transport, const std::string& tag) {
  static int counter = 0;
  if (transport == "ipc") {
    return "ipc:///tmp/cosim-test-" + std::to_string(getpid()) + "-" + tag + "-" +
           std::to_string(++counter);
  }
  return "tcp://127.0.0.1:" + std::to_string(free_port_pair());
}

// A child process, killed and reaped at the end of the test whatever happens.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
      throw std::runtime_error("cannot start " + args[0]);
    }
  }
  ~ChildProcess() {
    if (exit_code_) return;
    kill(pid_, SIGKILL);
    kill(pid_, SIGCONT);
    waitpid(pid_, nullptr, 0);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running() {
    if (exit_code_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == 0) return true;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  // The exit code, or nothing if it still runs after `timeout`.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (running() && Clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return exit_code_;
  }

 private:
  pid_t pid_ = 0;
  std::optional<int> exit_code_;
};

// A bare REQ socket: it sends whatever bytes a test likes.
class RawClient {
 public:
  explicit RawClient(const std::string& endpoint) : socket_(context_, zmq::socket_type::req) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  // Sends `bytes` and returns the decoded reply; fails the test on silence.
  cosim::wire::Reply exchange_bytes(const std::string& bytes) {
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, std::chrono::milliseconds(10000));
    cosim::wire::Reply reply;
    zmq::message_t message;
    if (!socket_.recv(message, zmq::recv_flags::dontwait)) {
      ADD_FAILURE() << "no reply within 10 s";
      return reply;
    }
    const std::string why = cosim::transport::decode_frame(message.data(), message.size(), reply);
    EXPECT_EQ(why, "") << "the service's reply is not a frame";
    return reply;
  }
  cosim::wire::Reply exchange(const cosim::wire::Request& request) {
    return exchange_bytes(framed(request));
  }
  static std::string framed(const cosim::wire::Request& request) {
    zmq::message_t frame;
    cosim::transport::encode_frame(request, frame);
    return frame.to_string();
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

cosim::wire::Request hello_request(uint32_t version, const std::string& digest,
                                   const std::string& engine = "lbm") {
  cosim::wire::Request request;
  auto* hello = request.mutable_hello();
  hello->set_protocol_version(version);
  hello->set_scene_digest(digest);
  hello->set_engine(engine);
  return request;
}

class ServiceProcess : public testing::TestWithParam<ServiceCase> {
 protected:
  ServiceProcess()
      : case_(GetParam()),
        loaded_(cosim::load_scene(case_.scene, case_.overrides)),
        digest_(cosim::scene_digest(loaded_.scene)),
        endpoint_(make_endpoint(case_.transport, case_.role)) {
    fs::create_directories(run_folder());
  }
  ~ServiceProcess() override { fs::remove_all(run_folder()); }

  // Where the service is told to write on its command line (the grain
  // service writes its final state at Finish).
  static fs::path run_folder() {
    return fs::temp_directory_path() / ("cosim-test-run-" + std::to_string(getpid()));
  }

  cosim::wire::Request hello(uint32_t version, const std::string& digest) const {
    return hello_request(version, digest, case_.engine);
  }

  std::unique_ptr<ChildProcess> start_service() {
    std::vector<std::string> args = {case_.executable(),   "--scene", case_.scene,
                                     "--endpoint",         endpoint_, "--run-folder",
                                     run_folder().string()};
    for (const auto& o : case_.overrides) {
      args.push_back("--set");
      args.push_back(o);
    }
    return std::make_unique<ChildProcess>(args);
  }

  void expect_rejected(const cosim::wire::Reply& reply, const std::string& what) {
    ASSERT_TRUE(reply.has_error()) << what;
    EXPECT_FALSE(reply.error().fatal()) << what;
    EXPECT_NE(reply.error().message().find(case_.role + " service: request rejected"),
              std::string::npos)
        << what << ": " << reply.error().message();
  }

  void expect_hello_accepted(RawClient& client) {
    const cosim::wire::Reply reply = client.exchange(hello(1, digest_));
    ASSERT_TRUE(reply.has_hello()) << reply.ShortDebugString();
    EXPECT_EQ(reply.hello().role(), case_.role);
    EXPECT_EQ(reply.hello().scene_digest(), digest_);
  }

  ServiceCase case_;
  cosim::LoadedScene loaded_;
  std::string digest_;
  std::string endpoint_;
};

TEST_P(ServiceProcess, RejectsRandomBytesAndKeepsServing) {
  auto service = start_service();
  RawClient client(endpoint_);
  std::mt19937 random(20261214);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> length(0, 3000);
  const std::string magic = RawClient::framed(hello(1, digest_)).substr(0, 4);
  for (int i = 0; i < 150; ++i) {
    std::string bytes(length(random), '\0');
    for (auto& b : bytes) b = static_cast<char>(byte(random));
    // A third look like frames (the magic word), a third are frames with a
    // consistent length and a random payload.
    if (i % 3 >= 1 && bytes.size() >= 8) bytes.replace(0, 4, magic);
    if (i % 3 == 2 && bytes.size() >= 8) {
      const auto payload = static_cast<uint32_t>(bytes.size() - 8);
      for (int k = 0; k < 4; ++k) bytes[4 + k] = static_cast<char>(payload >> (8 * k));
    }
    const cosim::wire::Reply reply = client.exchange_bytes(bytes);
    // A random payload can parse as a Request (protobuf skips unknown
    // fields); then the core refuses it, still without a fatal error.
    ASSERT_TRUE(reply.has_error()) << "message " << i << " of " << bytes.size() << " bytes";
    EXPECT_FALSE(reply.error().fatal()) << reply.error().message();
  }
  EXPECT_TRUE(service->running());
  expect_hello_accepted(client);
}

TEST_P(ServiceProcess, RejectsTruncatedMessagesAndKeepsServing) {
  auto service = start_service();
  RawClient client(endpoint_);
  cosim::wire::Request step;
  step.mutable_step()->set_step(1);
  step.mutable_step()->mutable_outputs()->set_probes(true);
  step.mutable_step()->mutable_outputs()->set_profile_label("T0.1");
  for (const auto& request : {hello(1, digest_), step}) {
    const std::string whole = RawClient::framed(request);
    for (size_t cut = 0; cut < whole.size(); ++cut) {
      expect_rejected(client.exchange_bytes(whole.substr(0, cut)),
                      "cut at " + std::to_string(cut) + " of " + std::to_string(whole.size()));
    }
  }
  EXPECT_TRUE(service->running());
  expect_hello_accepted(client);
}

TEST_P(ServiceProcess, RefusesAnotherProtocolVersionClearly) {
  auto service = start_service();
  RawClient client(endpoint_);
  const cosim::wire::Reply reply = client.exchange(hello(2, digest_));
  ASSERT_TRUE(reply.has_error());
  EXPECT_EQ(reply.error().message(),
            case_.role + " service: protocol version mismatch: peer speaks 2, this side speaks 1");
  EXPECT_TRUE(service->running());
  expect_hello_accepted(client);
}

TEST_P(ServiceProcess, RefusesAnotherSceneDigestClearly) {
  auto service = start_service();
  RawClient client(endpoint_);
  const cosim::wire::Reply reply = client.exchange(hello(1, "0123456789abcdef"));
  ASSERT_TRUE(reply.has_error());
  const std::string message = reply.error().message();
  EXPECT_NE(message.find("scene digest mismatch"), std::string::npos) << message;
  // The digest that guards the handshake is not told to a peer that got it wrong.
  EXPECT_EQ(message.find(digest_), std::string::npos) << message;
}

TEST_P(ServiceProcess, FinishEndsTheServiceWithExitCodeZero) {
  auto service = start_service();
  RawClient client(endpoint_);
  expect_hello_accepted(client);
  // Step 0 (the initial outputs) first, as the orchestrator does.
  cosim::wire::Request step;
  step.mutable_step()->set_step(0);
  step.mutable_step()->mutable_outputs()->set_probes(true);
  EXPECT_TRUE(client.exchange(step).has_step());
  cosim::wire::Request finish;
  finish.mutable_finish()->set_step(0);
  const cosim::wire::Reply reply = client.exchange(finish);
  EXPECT_TRUE(reply.has_finish()) << reply.ShortDebugString();
  EXPECT_EQ(service->wait_exit(std::chrono::milliseconds(3000)), 0);
  if (case_.transport == "ipc") {
    EXPECT_FALSE(fs::exists(endpoint_.substr(6)));
  }
}

TEST_P(ServiceProcess, SigtermStopsTheServiceCleanly) {
  auto service = start_service();
  RawClient client(endpoint_);
  expect_hello_accepted(client);
  kill(service->pid(), SIGTERM);
  EXPECT_EQ(service->wait_exit(std::chrono::milliseconds(2000)), 0);
  if (case_.transport == "ipc") {
    EXPECT_FALSE(fs::exists(endpoint_.substr(6)));
    EXPECT_FALSE(fs::exists(endpoint_.substr(6) + ".heartbeat"));
  }
}

TEST_P(ServiceProcess, RemoteParticipantDetectsAStoppedServiceWithinTwoSeconds) {
  auto service = start_service();
  cosim::transport::RemoteParticipant service_participant(case_.role, endpoint_);
  cosim::wire::Reply reply;
  service_participant.exchange(hello(1, digest_), reply);
  ASSERT_TRUE(reply.has_hello());
  // Long enough for heartbeats to flow before the service freezes.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(service->pid(), SIGSTOP);
  const auto stopped = Clock::now();
  cosim::wire::Request step;
  step.mutable_step()->set_step(1);
  try {
    service_participant.exchange(step, reply);
    FAIL() << "a stopped service went unnoticed";
  } catch (const cosim::RunFailure& e) {
    const double detection = seconds_since(stopped);
    // The 1.5 s heartbeat timeout, counted from the last heartbeat heard
    // (sent up to one 200 ms interval before the stop, heard up to the 500 ms
    // sleep later): within the 2 s the issue asks for.
    EXPECT_LE(detection, 2.0);
    EXPECT_GE(detection, 1.2);
    EXPECT_EQ(std::string(e.what()), "the " + case_.role + " service (" + endpoint_ +
                                         ") stopped answering: no heartbeat for 1.5 s");
    std::printf("detected a stopped service after %.3f s\n", detection);
  }
}

TEST_P(ServiceProcess, RemoteParticipantReportsAServiceThatNeverCameUp) {
  cosim::transport::Liveness liveness;
  liveness.startup_timeout = std::chrono::milliseconds(300);
  cosim::transport::RemoteParticipant absent(case_.role, endpoint_, liveness);
  cosim::wire::Reply reply;
  const auto start = Clock::now();
  try {
    absent.exchange(hello(1, digest_), reply);
    FAIL() << "no service, yet an answer";
  } catch (const cosim::RunFailure& e) {
    EXPECT_NE(std::string(e.what()).find("the " + case_.role + " service (" + endpoint_ +
                                         ") did not come up within 0.3 s"),
              std::string::npos)
        << e.what();
    EXPECT_LT(seconds_since(start), 1.0);
  }
}

std::string case_name(const testing::TestParamInfo<ServiceCase>& param) {
  return param.param.role + "_" + param.param.transport;
}

INSTANTIATE_TEST_SUITE_P(Services, ServiceProcess,
                         testing::Values(fluid_case("ipc"), fluid_case("tcp"), grain_case("ipc"),
                                         grain_case("tcp")),
                         case_name);

// A core that takes its time, or that speaks another protocol version: for
// what the real fluid core cannot be made to do on demand.
class ScriptedCore : public cosim::ServiceCore {
 public:
  ScriptedCore(std::chrono::milliseconds step_time, uint32_t version, std::string digest)
      : step_time_(step_time), version_(version), digest_(std::move(digest)) {}
  void handle(const cosim::wire::Request& request, cosim::wire::Reply& reply) override {
    reply.Clear();
    if (request.has_hello()) {
      auto* hello = reply.mutable_hello();
      hello->set_protocol_version(version_);
      hello->set_scene_digest(digest_);
      hello->set_engine("lbm");
      hello->set_role("fluid");
      hello->set_dt(1e-3);
    } else if (request.has_step()) {
      std::this_thread::sleep_for(step_time_);
      reply.mutable_step()->set_step(request.step().step());
    } else if (request.has_finish()) {
      reply.mutable_finish();
    }
  }

 private:
  std::chrono::milliseconds step_time_;
  uint32_t version_;
  std::string digest_;
};

class ServedInThread {
 public:
  ServedInThread(ScriptedCore& core, const std::string& endpoint) {
    cosim::transport::ServeOptions options;
    options.role = "fluid";
    options.handle_stop_signals = false;
    thread_ = std::thread(
        [&core, endpoint, options] { cosim::transport::serve(core, endpoint, options); });
  }
  ~ServedInThread() { thread_.join(); }
  ServedInThread(const ServedInThread&) = delete;
  ServedInThread& operator=(const ServedInThread&) = delete;

 private:
  std::thread thread_;
};

TEST(RemoteParticipant, AStepLongerThanTheHeartbeatTimeoutIsNotAHang) {
  const std::string endpoint = make_endpoint("ipc", "slow");
  ScriptedCore core(std::chrono::milliseconds(3000), 1, "x");
  ServedInThread served(core, endpoint);
  {
    cosim::transport::RemoteParticipant fluid("fluid", endpoint);
    cosim::wire::Reply reply;
    fluid.exchange(hello_request(1, "x"), reply);
    ASSERT_TRUE(reply.has_hello());
    cosim::wire::Request step;
    step.mutable_step()->set_step(1);
    const auto start = Clock::now();
    ASSERT_NO_THROW(fluid.exchange(step, reply));
    EXPECT_GE(seconds_since(start), 3.0);
    EXPECT_EQ(reply.step().step(), 1);
  }  // after a handshake, the participant's destructor sends Finish: serve() ends
}

TEST(RemoteParticipant, TheOrchestratorRefusesAServiceOfAnotherProtocolVersion) {
  const cosim::LoadedScene loaded = cosim::load_scene(kScene, kOverrides);
  const std::string endpoint = make_endpoint("tcp", "version");
  ScriptedCore core(std::chrono::milliseconds(0), 2, cosim::scene_digest(loaded.scene));
  ServedInThread served(core, endpoint);
  const fs::path out =
      fs::temp_directory_path() / ("cosim-test-refused-" + std::to_string(getpid()));
  cosim::Participants participants;
  participants.fluid = std::make_unique<cosim::transport::RemoteParticipant>("fluid", endpoint);
  cosim::RunOptions options;
  options.output_folder = out.string();
  options.show_progress = false;
  try {
    cosim::run_scene(loaded, participants, options);
    FAIL() << "a service of another protocol version was accepted";
  } catch (const cosim::BadInput& e) {
    EXPECT_EQ(std::string(e.what()),
              "orchestrator: the fluid service: protocol version mismatch: peer speaks 2, this "
              "side speaks 1");
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused handshake must write nothing";
  // A refused service is left running (the launcher stops it); this one is
  // told to finish so that its thread ends.
  cosim::wire::Request finish;
  finish.mutable_finish();
  cosim::wire::Reply reply;
  participants.fluid->exchange(finish, reply);
  EXPECT_TRUE(reply.has_finish());
}

}  // namespace
