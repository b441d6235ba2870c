#include "curve.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include <zmq.h>

#include "bad_input.h"

namespace cosim::transport {

namespace {

constexpr size_t kZ85KeyLength = 40;
constexpr size_t kBinaryKeyLength = 32;
// Where libzmq asks a context's authentication handler (RFC 27).
constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";
constexpr const char* kZapDomain = "cosim";

std::string take_variable(const char* name) {
  const char* value = std::getenv(name);
  std::string text = value != nullptr ? value : "";
  ::unsetenv(name);
  return text;
}

// The value of a key variable, or BadInput naming it (never echoing it).
std::string checked_key(const char* name, const std::string& value) {
  if (!is_curve_key(value)) {
    throw BadInput(std::string(name) + ": not a Z85 CURVE key (40 characters)");
  }
  return value;
}

}  // namespace

std::string curve_server_key_variable(const std::string& role) {
  std::string upper;
  for (const char c : role) upper += static_cast<char>(c >= 'a' && c <= 'z' ? c - 'a' + 'A' : c);
  return "COSIM_CURVE_" + upper + "_KEY";
}

bool curve_available() {
  return zmq_has("curve") != 0;
}

CurveKeyPair make_curve_key_pair() {
  char public_key[kZ85KeyLength + 1];
  char secret_key[kZ85KeyLength + 1];
  if (!curve_available() || zmq_curve_keypair(public_key, secret_key) != 0) {
    throw RunFailure("this libzmq has no CURVE (built without libsodium)");
  }
  return {public_key, secret_key};
}

std::string curve_public_key_of(const std::string& secret_key) {
  if (!is_curve_key(secret_key)) return "";
  char public_key[kZ85KeyLength + 1];
  if (zmq_curve_public(public_key, secret_key.c_str()) != 0) return "";
  return public_key;
}

bool is_curve_key(const std::string& key) {
  if (key.size() != kZ85KeyLength) return false;
  uint8_t binary[kBinaryKeyLength];
  return zmq_z85_decode(binary, key.c_str()) != nullptr;
}

std::optional<CurveServerKeys> take_curve_server_keys_from_environment() {
  const std::string secret = take_variable(kCurveSecretKeyVariable);
  const std::string client = take_variable(kCurveClientKeyVariable);
  if (secret.empty() && client.empty()) return std::nullopt;
  if (secret.empty() || client.empty()) {
    throw BadInput(std::string("CURVE needs both ") + kCurveSecretKeyVariable + " and " +
                   kCurveClientKeyVariable + " in the environment");
  }
  if (!curve_available()) throw BadInput("CURVE keys given, but this libzmq has no CURVE");
  return CurveServerKeys{checked_key(kCurveSecretKeyVariable, secret),
                         checked_key(kCurveClientKeyVariable, client)};
}

CurveClientEnvironment CurveClientEnvironment::take() {
  CurveClientEnvironment keys;
  const std::string secret = take_variable(kCurveSecretKeyVariable);
  const std::string fluid_variable = curve_server_key_variable("fluid");
  const std::string grain_variable = curve_server_key_variable("grain");
  keys.fluid_key_ = take_variable(fluid_variable.c_str());
  keys.grain_key_ = take_variable(grain_variable.c_str());
  if (secret.empty() && keys.fluid_key_.empty() && keys.grain_key_.empty()) return keys;
  if (!curve_available()) throw BadInput("CURVE keys given, but this libzmq has no CURVE");
  if (secret.empty()) {
    throw BadInput(std::string("service keys given without ") + kCurveSecretKeyVariable);
  }
  keys.secret_key_ = checked_key(kCurveSecretKeyVariable, secret);
  keys.public_key_ = curve_public_key_of(keys.secret_key_);
  if (!keys.fluid_key_.empty()) checked_key(fluid_variable.c_str(), keys.fluid_key_);
  if (!keys.grain_key_.empty()) checked_key(grain_variable.c_str(), keys.grain_key_);
  return keys;
}

std::optional<CurveClientKeys> CurveClientEnvironment::for_role(const std::string& role) const {
  const std::string& server = role == "fluid" ? fluid_key_ : role == "grain" ? grain_key_ : "";
  if (server.empty() || secret_key_.empty()) return std::nullopt;
  return CurveClientKeys{secret_key_, public_key_, server};
}

void make_curve_server(zmq::socket_t& socket, const CurveServerKeys& keys) {
  socket.set(zmq::sockopt::curve_server, true);
  socket.set(zmq::sockopt::curve_secretkey, keys.secret_key);
  socket.set(zmq::sockopt::zap_domain, kZapDomain);
}

void make_curve_client(zmq::socket_t& socket, const CurveClientKeys& keys) {
  socket.set(zmq::sockopt::curve_serverkey, keys.server_public_key);
  socket.set(zmq::sockopt::curve_publickey, keys.public_key);
  socket.set(zmq::sockopt::curve_secretkey, keys.secret_key);
}

struct CurveAuthenticator::State {
  explicit State(zmq::context_t& context) : socket(context, zmq::socket_type::rep) {}
  zmq::socket_t socket;
  uint8_t allowed[kBinaryKeyLength] = {};
  std::atomic<bool> stopping{false};
  std::thread thread;

  void answer_requests() {
    // Stop signals belong to the main thread.
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, nullptr);
    zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
    while (!stopping.load()) {
      try {
        zmq::poll(items, 1, std::chrono::milliseconds(50));
        if ((items[0].revents & ZMQ_POLLIN) == 0) continue;
        std::vector<zmq::message_t> request;
        do {
          request.emplace_back();
          (void)socket.recv(request.back());
        } while (request.back().more());
        answer(request);
      } catch (const zmq::error_t&) {
        // EINTR, or the context ending: the loop checks the flag.
      }
    }
  }

  // RFC 27: version, request id, domain, address, routing id, mechanism,
  // credentials (for CURVE, the client's 32-byte public key).
  void answer(const std::vector<zmq::message_t>& request) {
    const auto text = [&](size_t i) { return i < request.size() ? request[i].to_string() : ""; };
    const bool admitted = request.size() >= 7 && text(5) == "CURVE" &&
                          request[6].size() == kBinaryKeyLength &&
                          std::memcmp(request[6].data(), allowed, kBinaryKeyLength) == 0;
    const std::string status = admitted ? "200" : "400";
    const std::string reason = admitted ? "OK" : "not this run's orchestrator";
    socket.send(zmq::buffer(std::string("1.0")), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(text(1)), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(status), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(reason), zmq::send_flags::sndmore);
    socket.send(zmq::buffer(std::string("orchestrator")), zmq::send_flags::sndmore);
    socket.send(zmq::message_t(), zmq::send_flags::none);
  }
};

CurveAuthenticator::CurveAuthenticator(zmq::context_t& context,
                                       const std::string& allowed_client_public_key)
    : state_(std::make_unique<State>(context)) {
  if (!is_curve_key(allowed_client_public_key)) {
    throw BadInput("the allowed CURVE client key is not a Z85 key");
  }
  zmq_z85_decode(state_->allowed, allowed_client_public_key.c_str());
  state_->socket.set(zmq::sockopt::linger, 0);
  state_->socket.bind(kZapEndpoint);
  State* state = state_.get();
  state_->thread = std::thread([state] { state->answer_requests(); });
}

CurveAuthenticator::~CurveAuthenticator() {
  state_->stopping.store(true);
  state_->thread.join();
}

}  // namespace cosim::transport
