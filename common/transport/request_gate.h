// What a service does with the raw bytes of one request, before and around
// its core: decode the frame, check that it comes from this run's
// orchestrator (the session token) and in the order the protocol allows (a
// handshake first, one handshake only), hand it to the core, and encode the
// reply. Everything a peer can send arrives here, so the serve loop and the
// fuzz harnesses call the same code.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <zmq.hpp>

#include "cosim.pb.h"
#include "service_core.h"

namespace cosim::transport {

// The environment variable through which the launcher hands the run's
// session token to the orchestrator and the services: out of band, since a
// command line is readable by every user of the machine.
inline constexpr const char* kSessionTokenVariable = "COSIM_SESSION_TOKEN";

// The session token in the environment (empty if none), removed from it so
// that no child process inherits it.
std::string take_session_token_from_environment();

class RequestGate {
 public:
  // An empty `session_token` accepts requests without one (a service started
  // by hand); the single-handshake rule holds either way.
  RequestGate(ServiceCore& core, std::string role, std::string session_token);

  // Answers one request frame into `reply_frame`; returns true when it was a
  // Finish of the bound session (the service ends after sending the reply).
  // Never throws for anything in the bytes.
  bool answer(const void* data, size_t size, zmq::message_t& reply_frame);
  // The same with the reply's bytes returned.
  std::string answer(std::string_view request_frame, bool* finished = nullptr);

  bool bound() const { return bound_; }

 private:
  // Empty when the request may reach the core, else why not.
  std::string refusal(const wire::Request& request) const;

  ServiceCore& core_;
  std::string role_;
  std::string session_token_;
  bool bound_ = false;  // a handshake was accepted: the session has its orchestrator
  wire::Request request_;
  wire::Reply reply_;
};

}  // namespace cosim::transport
