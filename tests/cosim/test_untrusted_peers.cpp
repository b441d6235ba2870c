// The wire trusts no peer: what a service and the orchestrator do with
// messages above the size limit, with requests from a peer outside the run,
// with a rejected request, and with a service that stops answering while its
// heartbeat lives.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <unistd.h>

#include <sys/socket.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include <zmq.hpp>

#include "bad_input.h"
#include "checkpoint_file.h"
#include "curve.h"
#include "fluid_service_core.h"
#include "frame.h"
#include "grain_service_core.h"
#include "remote_participant.h"
#include "request_gate.h"
#include "scene_loader.h"
#include "serve.h"
#include "service_core.h"
#include "subscription_flood.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
const std::string kScenes = std::string(COSIM_SOURCE_DIR) + "/scenes/";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

cosim::wire::Reply send(cosim::ServiceCore& core, const cosim::wire::Request& request) {
  cosim::wire::Reply reply;
  core.handle(request, reply);
  return reply;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("cosim-untrusted-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string ipc_endpoint(const std::string& tag) {
  static int counter = 0;
  return "ipc:///tmp/cosim-untrusted-" + std::to_string(getpid()) + "-" + tag + "-" +
         std::to_string(++counter);
}

// Answers every request in kind and counts the steps it was given.
class CountingCore : public cosim::ServiceCore {
 public:
  void handle(const cosim::wire::Request& request, cosim::wire::Reply& reply) override {
    reply.Clear();
    if (request.has_hello()) {
      reply.mutable_hello()->set_protocol_version(cosim::wire::PROTOCOL_CURRENT);
      reply.mutable_hello()->set_role("fluid");
    } else if (request.has_step()) {
      ++steps;
      std::this_thread::sleep_for(step_time);
      reply.mutable_step()->set_step(request.step().step());
    } else if (request.has_finish()) {
      reply.mutable_finish();
    } else {
      reply.mutable_error()->set_message("unexpected request");
    }
  }
  int steps = 0;
  std::chrono::milliseconds step_time{0};
};

// serve() on its own thread until a Finish arrives.
class ServedInThread {
 public:
  ServedInThread(cosim::ServiceCore& core, const std::string& endpoint,
                 cosim::transport::ServeOptions options) {
    options.handle_stop_signals = false;
    thread_ = std::thread([&core, endpoint, options] {
      try {
        cosim::transport::serve(core, endpoint, options);
      } catch (const std::exception& e) {
        ADD_FAILURE() << "serve: " << e.what();
      }
    });
  }
  ~ServedInThread() { thread_.join(); }
  ServedInThread(const ServedInThread&) = delete;
  ServedInThread& operator=(const ServedInThread&) = delete;

 private:
  std::thread thread_;
};

// A bare REQ socket sending whatever bytes a test likes.
class RawClient {
 public:
  explicit RawClient(const std::string& endpoint) : socket_(context_, zmq::socket_type::req) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  // The reply, or nothing within `timeout`.
  std::optional<cosim::wire::Reply> exchange_bytes(const std::string& bytes,
                                                   std::chrono::milliseconds timeout) {
    socket_.send(zmq::buffer(bytes), zmq::send_flags::none);
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, timeout);
    zmq::message_t message;
    if (!socket_.recv(message, zmq::recv_flags::dontwait)) return std::nullopt;
    cosim::wire::Reply reply;
    EXPECT_EQ(cosim::transport::decode_frame(message.data(), message.size(), reply), "");
    return reply;
  }
  std::optional<cosim::wire::Reply> exchange(
      const cosim::wire::Request& request,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(10000)) {
    zmq::message_t frame;
    cosim::transport::encode_frame(request, frame);
    return exchange_bytes(frame.to_string(), timeout);
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

cosim::wire::Request hello_request(const std::string& session = "") {
  cosim::wire::Request request;
  request.set_session(session);
  request.mutable_hello()->set_protocol_version(cosim::wire::PROTOCOL_CURRENT);
  return request;
}

cosim::wire::Request step_request(int64_t step, const std::string& session = "") {
  cosim::wire::Request request;
  request.set_session(session);
  request.mutable_step()->set_step(step);
  return request;
}

cosim::wire::Request finish_request(const std::string& session = "") {
  cosim::wire::Request request;
  request.set_session(session);
  request.mutable_finish();
  return request;
}

}  // namespace

// libzmq applies ZMQ_MAXMSGSIZE to the connections of a listener only if it
// was set before bind; set after, a 300 MB message was accepted whole.
TEST(UntrustedPeers, AMessageAboveTheSizeLimitIsRefusedAndTheServiceKeepsServing) {
  const std::string endpoint = ipc_endpoint("size");
  CountingCore core;
  cosim::transport::ServeOptions options;
  options.role = "fluid";
  options.max_request_bytes = 1 << 20;
  ServedInThread served(core, endpoint, options);
  RawClient flooder(endpoint);
  const auto flood = flooder.exchange_bytes(std::string(2 << 20, 'x'), std::chrono::seconds(2));
  EXPECT_FALSE(flood.has_value()) << "a 2 MiB message passed a limit of 1 MiB: "
                                  << flood->ShortDebugString();
  RawClient peer(endpoint);
  const auto reply = peer.exchange(hello_request());
  ASSERT_TRUE(reply.has_value()) << "the service stopped serving after the oversized message";
  EXPECT_TRUE(reply->has_hello()) << reply->ShortDebugString();
  EXPECT_TRUE(peer.exchange(finish_request()).has_value());
}

// The launcher's token binds the service to its orchestrator: a peer
// without it can neither greet, step nor end the run, and the run goes on.
TEST(UntrustedPeers, OnlyTheSessionsOrchestratorIsServed) {
  const std::string endpoint = ipc_endpoint("session");
  const std::string token = "0123456789abcdef0123456789abcdef";
  CountingCore core;
  cosim::transport::ServeOptions options;
  options.role = "fluid";
  options.session_token = token;
  ServedInThread served(core, endpoint, options);
  RawClient stranger(endpoint);
  RawClient orchestrator(endpoint);
  auto expect_refused = [&](const std::optional<cosim::wire::Reply>& reply, const char* what) {
    ASSERT_TRUE(reply.has_value()) << what << ": no reply";
    ASSERT_TRUE(reply->has_error()) << what << ": " << reply->ShortDebugString();
    EXPECT_FALSE(reply->error().fatal()) << what;
    EXPECT_NE(reply->error().message().find("request rejected"), std::string::npos) << what;
    EXPECT_EQ(reply->error().message().find(token), std::string::npos) << "the token was echoed";
  };
  expect_refused(stranger.exchange(hello_request()), "a Hello without the token");
  expect_refused(stranger.exchange(hello_request("wrong")), "a Hello with another token");
  const auto greeting = orchestrator.exchange(hello_request(token));
  ASSERT_TRUE(greeting && greeting->has_hello()) << greeting->ShortDebugString();
  expect_refused(stranger.exchange(step_request(1)), "a stray Step");
  expect_refused(stranger.exchange(finish_request()), "a stray Finish");
  expect_refused(orchestrator.exchange(hello_request(token)), "a second handshake");
  EXPECT_EQ(core.steps, 0) << "a refused request reached the core";
  const auto step = orchestrator.exchange(step_request(1, token));
  ASSERT_TRUE(step && step->has_step()) << step->ShortDebugString();
  EXPECT_EQ(core.steps, 1);
  const auto finish = orchestrator.exchange(finish_request(token));
  EXPECT_TRUE(finish && finish->has_finish());
}

// Without a token (a service started by hand), the first handshake still
// binds the session, and nothing but a Hello comes before it.
TEST(UntrustedPeers, WithoutATokenTheFirstHandshakeBindsTheSession) {
  CountingCore core;
  cosim::transport::RequestGate gate(core, "fluid", "");
  bool finished = true;
  auto exchange = [&](const cosim::wire::Request& request) {
    zmq::message_t frame;
    cosim::transport::encode_frame(request, frame);
    const std::string bytes = gate.answer(frame.to_string(), &finished);
    cosim::wire::Reply reply;
    EXPECT_EQ(cosim::transport::decode_frame(bytes.data(), bytes.size(), reply), "");
    return reply;
  };
  EXPECT_TRUE(exchange(step_request(1)).has_error());
  EXPECT_TRUE(exchange(finish_request()).has_error());
  EXPECT_FALSE(finished) << "a Finish before the handshake ended the service";
  EXPECT_TRUE(exchange(hello_request()).has_hello());
  EXPECT_TRUE(exchange(hello_request()).has_error()) << "a second handshake was accepted";
  EXPECT_TRUE(exchange(step_request(1)).has_step());
  EXPECT_EQ(core.steps, 1);
  EXPECT_TRUE(exchange(finish_request()).has_finish());
  EXPECT_TRUE(finished);
}

// A request the core refuses (out of order, a label that is a path) leaves
// it serving: "failed earlier" belongs to real engine failures only.
TEST(UntrustedPeers, ARejectedRequestDoesNotPoisonTheService) {
  const auto loaded = cosim::load_scene(
      kScenes + "dam_break.pbtxt", {"run.end.T=0.3", "fluid.resolution.cells_per_reference=20"});
  const fs::path folder = fresh_folder("poison");
  cosim::FluidServiceCore core(loaded, folder.string());
  ASSERT_TRUE(send(core, step_request(0)).has_step());
  const auto out_of_order = send(core, step_request(5));
  ASSERT_TRUE(out_of_order.has_error());
  EXPECT_FALSE(out_of_order.error().fatal()) << out_of_order.error().message();
  auto escape = step_request(1);
  escape.mutable_step()->mutable_outputs()->set_profile_label("../../escaped");
  const auto refused = send(core, escape);
  ASSERT_TRUE(refused.has_error());
  EXPECT_FALSE(refused.error().fatal()) << refused.error().message();
  EXPECT_NE(refused.error().message().find("outputs.profile_label"), std::string::npos)
      << refused.error().message();
  EXPECT_FALSE(fs::exists(folder.parent_path() / "escaped.csv"));
  const auto good = send(core, step_request(1));
  ASSERT_TRUE(good.has_step()) << good.ShortDebugString();
  EXPECT_EQ(good.step().step(), 1);
  fs::remove_all(folder);
}

// Checkpoints go where the service's own run folder says; a restore from
// something that is not a regular file (a FIFO would block for ever) is
// refused without harm.
TEST(UntrustedPeers, CheckpointsGoToTheServicesOwnRunFolder) {
  const auto loaded = cosim::load_scene(
      kScenes + "dry_collapse.pbtxt", {"run.end.seconds=0.02", "grains.sample.column_height=0.005",
                                       "grains.sample.column_width=0.005", "grains.gate_x=0.005"});
  const fs::path folder = fresh_folder("checkpoint");
  cosim::GrainServiceCore core(loaded, folder.string());
  ASSERT_TRUE(send(core, step_request(0)).has_step());
  ASSERT_TRUE(send(core, step_request(1)).has_step());
  cosim::wire::Request save;
  save.mutable_checkpoint()->set_step(1);
  const auto saved = send(core, save);
  ASSERT_TRUE(saved.has_checkpoint()) << saved.ShortDebugString();
  EXPECT_TRUE(fs::is_regular_file(
      cosim::service_state_path(cosim::checkpoint_folder(folder.string(), 1), "grain")));

  cosim::GrainServiceCore fresh(loaded, folder.string());
  const std::string fifo =
      cosim::service_state_path(cosim::checkpoint_folder(folder.string(), 2), "grain");
  fs::create_directories(fs::path(fifo).parent_path());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  cosim::wire::Request restore;
  restore.mutable_restore()->set_step(2);
  const auto start = Clock::now();
  const auto refused = send(fresh, restore);
  EXPECT_LT(seconds_since(start), 1.0);
  ASSERT_TRUE(refused.has_error());
  EXPECT_FALSE(refused.error().fatal()) << refused.error().message();
  restore.mutable_restore()->set_step(1);
  const auto restored = send(fresh, restore);
  EXPECT_TRUE(restored.has_restore()) << restored.ShortDebugString();
  fs::remove_all(folder);
}

// A service whose main thread is stuck while its heartbeat lives is named
// once the reply deadline passes, instead of being waited for for ever.
TEST(UntrustedPeers, AWedgedServiceIsNamedAtTheReplyDeadline) {
  const std::string endpoint = ipc_endpoint("wedged");
  CountingCore core;
  core.step_time = std::chrono::milliseconds(4000);
  cosim::transport::ServeOptions options;
  options.role = "fluid";
  ServedInThread served(core, endpoint, options);
  cosim::transport::Liveness liveness;
  liveness.step_reply_deadline = std::chrono::milliseconds(800);
  {
    cosim::transport::RemoteParticipant fluid("fluid", endpoint, liveness);
    cosim::wire::Reply reply;
    fluid.exchange(hello_request(), reply);
    ASSERT_TRUE(reply.has_hello());
    const auto start = Clock::now();
    try {
      fluid.exchange(step_request(1), reply);
      ADD_FAILURE() << "a wedged service was waited for until it answered";
    } catch (const cosim::RunFailure& e) {
      const double named = seconds_since(start);
      EXPECT_GE(named, 0.75);
      EXPECT_LT(named, 2.0);
      EXPECT_NE(std::string(e.what()).find("did not reply within 0.8 s although its heartbeat "
                                           "lives"),
                std::string::npos)
          << e.what();
    }
  }
  // The service ends with a Finish once its step is over.
  RawClient closer(endpoint);
  EXPECT_TRUE(closer.exchange(finish_request()).has_value());
}

// A flood of distinct subscriptions on the heartbeat grew its PUB socket's
// subscription tree by about 100 MB per 60,000 random 40-byte topics (and
// to gigabytes in longer floods), never freed. The heartbeat endpoint keeps
// nothing a peer sends: neither a subscriber's flood nor a pinger's.
TEST(UntrustedPeers, AFloodOnTheHeartbeatEndpointKeepsMemoryBounded) {
  const int port = cosim::testing_support::free_port_pair();
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(port);
  CountingCore core;
  cosim::transport::ServeOptions options;
  options.role = "fluid";
  ServedInThread served(core, endpoint, options);
  cosim::transport::RemoteParticipant fluid("fluid", endpoint);
  cosim::wire::Reply reply;
  fluid.exchange(hello_request(), reply);
  ASSERT_TRUE(reply.has_hello());
  const int64_t before = cosim::testing_support::resident_bytes();
  for (const char* type : {"SUB", "DEALER"}) {
    // Held open long enough for the service to have read everything.
    const int64_t sent = cosim::testing_support::flood_subscriptions(
        port + 1, 60000, 40, std::chrono::milliseconds(1500), type);
    // A subscriber is refused at the handshake (its connection is closed);
    // a pinger's messages are all read.
    if (std::string(type) == "DEALER") {
      EXPECT_EQ(sent, 60000);
    }
    std::printf("%s flood: %lld messages sent\n", type, static_cast<long long>(sent));
  }
  const int64_t grown = cosim::testing_support::resident_bytes() - before;
  std::printf("resident memory grew by %.1f MB under two floods of 60000 messages\n",
              static_cast<double>(grown) / 1e6);
  EXPECT_LT(grown, int64_t{20} << 20);
  // The run goes on, its heartbeat heard.
  fluid.exchange(step_request(1), reply);
  EXPECT_TRUE(reply.has_step()) << reply.ShortDebugString();
}

namespace {

// Opens a plain TCP connection to 127.0.0.1:port, sends `bytes` and keeps it
// open (a peer that does not speak ZMTP, or speaks it badly).
class RawTcpPeer {
 public:
  RawTcpPeer(int port, const std::string& bytes) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    address.sin_port = htons(static_cast<uint16_t>(port));
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
    if (connected_) (void)::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  }
  ~RawTcpPeer() { close(fd_); }
  RawTcpPeer(const RawTcpPeer&) = delete;
  RawTcpPeer& operator=(const RawTcpPeer&) = delete;
  bool connected() const { return connected_; }

 private:
  int fd_;
  bool connected_ = false;
};

}  // namespace

// Over tcp a service is a CURVE server admitting only the orchestrator's
// key: raw junk, a ZeroMQ client without keys, and one with the server's key
// but another client key all get nothing (before CURVE, a keyless client
// was answered, and 12 bytes of junk could make libzmq drop a reply), and
// the run steps on to its Finish undisturbed.
TEST(UntrustedPeers, OverTcpOnlyTheOrchestratorsCurveKeyIsAdmitted) {
  if (!cosim::transport::curve_available()) GTEST_SKIP() << "this libzmq has no CURVE";
  const auto server = cosim::transport::make_curve_key_pair();
  const auto client = cosim::transport::make_curve_key_pair();
  const auto stranger_keys = cosim::transport::make_curve_key_pair();
  const int port = cosim::testing_support::free_port_pair();
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(port);
  CountingCore core;
  cosim::transport::ServeOptions options;
  options.role = "fluid";
  options.curve = cosim::transport::CurveServerKeys{server.secret_key, client.public_key};
  ServedInThread served(core, endpoint, options);
  cosim::transport::RemoteParticipant fluid(
      "fluid", endpoint, {}, "",
      cosim::transport::CurveClientKeys{client.secret_key, client.public_key, server.public_key});
  cosim::wire::Reply reply;
  fluid.exchange(hello_request(), reply);
  ASSERT_TRUE(reply.has_hello()) << reply.ShortDebugString();

  constexpr int kSteps = 20;
  std::optional<RawTcpPeer> junk;
  std::optional<RawTcpPeer> heartbeat_junk;
  std::optional<std::optional<cosim::wire::Reply>> keyless_reply;
  std::optional<std::optional<cosim::wire::Reply>> wrong_key_reply;
  std::thread keyless([&] {
    RawClient stranger(endpoint);
    keyless_reply = stranger.exchange(step_request(99), std::chrono::milliseconds(1500));
  });
  std::thread wrong_key([&] {
    zmq::context_t context(1);
    zmq::socket_t socket(context, zmq::socket_type::req);
    socket.set(zmq::sockopt::linger, 0);
    cosim::transport::make_curve_client(
        socket, {stranger_keys.secret_key, stranger_keys.public_key, server.public_key});
    socket.connect(endpoint);
    zmq::message_t frame;
    cosim::transport::encode_frame(step_request(98), frame);
    socket.send(frame, zmq::send_flags::none);
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::poll(items, 1, std::chrono::milliseconds(1500));
    zmq::message_t message;
    if (socket.recv(message, zmq::recv_flags::dontwait)) {
      cosim::wire::Reply got;
      (void)cosim::transport::decode_frame(message.data(), message.size(), got);
      wrong_key_reply = std::optional<cosim::wire::Reply>(got);
    } else {
      wrong_key_reply = std::optional<cosim::wire::Reply>();
    }
  });
  for (int step = 1; step <= kSteps; ++step) {
    if (step == 3) {
      junk.emplace(port, "\x01\x02junk-bytes");
      heartbeat_junk.emplace(port + 1, "\xff\x00\x00\x00\x00\x00\x00\x00\x01\x7f\x03\x00");
      EXPECT_TRUE(junk->connected());
      EXPECT_TRUE(heartbeat_junk->connected());
    }
    fluid.exchange(step_request(step), reply);
    ASSERT_TRUE(reply.has_step()) << "step " << step << ": " << reply.ShortDebugString();
    EXPECT_EQ(reply.step().step(), step);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  keyless.join();
  wrong_key.join();
  ASSERT_TRUE(keyless_reply.has_value());
  EXPECT_FALSE(keyless_reply->has_value())
      << "a client without keys was answered: " << (*keyless_reply)->ShortDebugString();
  ASSERT_TRUE(wrong_key_reply.has_value());
  EXPECT_FALSE(wrong_key_reply->has_value())
      << "a client with another key was answered: " << (*wrong_key_reply)->ShortDebugString();
  fluid.exchange(finish_request(), reply);
  EXPECT_TRUE(reply.has_finish()) << reply.ShortDebugString();
  EXPECT_EQ(core.steps, kSteps) << "a stranger's step reached the core";
}

// Keys in the environment are taken once and checked: a malformed one is
// refused naming its variable (never echoing it), one without the other too.
TEST(UntrustedPeers, CurveKeysFromTheEnvironmentAreCheckedAndRemoved) {
  if (!cosim::transport::curve_available()) GTEST_SKIP() << "this libzmq has no CURVE";
  const auto pair = cosim::transport::make_curve_key_pair();
  EXPECT_EQ(cosim::transport::curve_public_key_of(pair.secret_key), pair.public_key);
  setenv(cosim::transport::kCurveSecretKeyVariable, pair.secret_key.c_str(), 1);
  setenv(cosim::transport::kCurveClientKeyVariable, pair.public_key.c_str(), 1);
  const auto keys = cosim::transport::take_curve_server_keys_from_environment();
  ASSERT_TRUE(keys.has_value());
  EXPECT_EQ(keys->secret_key, pair.secret_key);
  EXPECT_EQ(getenv(cosim::transport::kCurveSecretKeyVariable), nullptr);
  EXPECT_EQ(getenv(cosim::transport::kCurveClientKeyVariable), nullptr);
  EXPECT_FALSE(cosim::transport::take_curve_server_keys_from_environment().has_value());

  setenv(cosim::transport::kCurveSecretKeyVariable, "not-a-key", 1);
  setenv(cosim::transport::kCurveClientKeyVariable, pair.public_key.c_str(), 1);
  try {
    (void)cosim::transport::take_curve_server_keys_from_environment();
    ADD_FAILURE() << "a malformed key was taken";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find(cosim::transport::kCurveSecretKeyVariable),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("not-a-key"), std::string::npos) << e.what();
  }
  setenv(cosim::transport::kCurveClientKeyVariable, pair.public_key.c_str(), 1);
  EXPECT_THROW((void)cosim::transport::take_curve_server_keys_from_environment(), cosim::BadInput);

  setenv(cosim::transport::curve_server_key_variable("fluid").c_str(), pair.public_key.c_str(), 1);
  EXPECT_THROW((void)cosim::transport::CurveClientEnvironment::take(), cosim::BadInput)
      << "a service key without the orchestrator's secret key";
  setenv(cosim::transport::kCurveSecretKeyVariable, pair.secret_key.c_str(), 1);
  setenv(cosim::transport::curve_server_key_variable("fluid").c_str(), pair.public_key.c_str(), 1);
  const auto client = cosim::transport::CurveClientEnvironment::take();
  ASSERT_TRUE(client.for_role("fluid").has_value());
  EXPECT_EQ(client.for_role("fluid")->server_public_key, pair.public_key);
  EXPECT_FALSE(client.for_role("grain").has_value());
  EXPECT_EQ(getenv("COSIM_CURVE_FLUID_KEY"), nullptr);
}
