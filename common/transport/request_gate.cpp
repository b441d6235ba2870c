#include "request_gate.h"

#include <cstdlib>

#include "frame.h"

namespace cosim::transport {

namespace {

// Compares in time independent of where the strings differ, so that the
// token cannot be guessed a byte at a time from reply latencies.
bool same_token(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char difference = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    difference |= static_cast<unsigned char>(a[i] ^ b[i]);
  }
  return difference == 0;
}

}  // namespace

std::string take_session_token_from_environment() {
  const char* value = std::getenv(kSessionTokenVariable);
  std::string token = value != nullptr ? value : "";
  ::unsetenv(kSessionTokenVariable);
  return token;
}

RequestGate::RequestGate(ServiceCore& core, std::string role, std::string session_token)
    : core_(core), role_(std::move(role)), session_token_(std::move(session_token)) {}

std::string RequestGate::refusal(const wire::Request& request) const {
  // The token is never echoed, nor how it differs.
  if (!session_token_.empty() && !same_token(request.session(), session_token_)) {
    return "not from this run's orchestrator (no or another session token)";
  }
  if (request.has_hello() && bound_) {
    return "the session already has its orchestrator: a second handshake is refused";
  }
  if (!bound_ && !request.has_hello() && !request.has_heartbeat() &&
      request.body_case() != wire::Request::BODY_NOT_SET) {
    return "no handshake yet: the first request must be a Hello";
  }
  return "";
}

bool RequestGate::answer(const void* data, size_t size, zmq::message_t& reply_frame) {
  bool finish = false;
  const auto reject = [this](const std::string& why) {
    reply_.Clear();
    reply_.mutable_error()->set_message(role_ + " service: request rejected: " + why);
  };
  if (const std::string garbled = decode_frame(data, size, request_); !garbled.empty()) {
    reject(garbled);
  } else if (const std::string why = refusal(request_); !why.empty()) {
    reject(why);
  } else {
    core_.handle(request_, reply_);
    if (request_.has_hello() && reply_.has_hello()) bound_ = true;
    finish = request_.has_finish();
  }
  encode_frame(reply_, reply_frame);
  return finish;
}

std::string RequestGate::answer(std::string_view request_frame, bool* finished) {
  zmq::message_t reply_frame;
  const bool finish = answer(request_frame.data(), request_frame.size(), reply_frame);
  if (finished != nullptr) *finished = finish;
  return reply_frame.to_string();
}

}  // namespace cosim::transport
