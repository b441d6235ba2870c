// A service in another process, as a coupling::Participant: requests and
// replies travel as frames over a ZeroMQ REQ socket, and a second socket
// (DEALER) pings the service's heartbeat thread while a reply is awaited. Construction only
// connects; the first receive waits (up to Liveness::startup_timeout) for the service to come up,
// which is how the launcher waits until each service is ready.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include <zmq.hpp>

#include "curve.h"
#include "liveness.h"
#include "participant.h"

namespace cosim::transport {

class RemoteParticipant : public coupling::Participant {
 public:
  // `name` is the role ("fluid" or "grain"); throws BadInput for a malformed
  // endpoint. A non-empty session token goes with every request (the
  // service refuses requests without its run's token). With `curve`, both
  // sockets are CURVE clients of the service's key.
  RemoteParticipant(std::string name, const std::string& endpoint, Liveness liveness = {},
                    const std::string& session_token = "",
                    const std::optional<CurveClientKeys>& curve = std::nullopt);
  // Asks a service that accepted the handshake and waits for work to finish
  // (after another one was lost, say), so that it exits cleanly; a lost one,
  // or one that refused the handshake, is left to the launcher.
  ~RemoteParticipant() override;
  RemoteParticipant(const RemoteParticipant&) = delete;
  RemoteParticipant& operator=(const RemoteParticipant&) = delete;

  const std::string& name() const override { return name_; }
  const std::string& endpoint() const { return endpoint_; }
  void send(const wire::Request& request) override;
  // Throws RunFailure naming the service when it falls silent, when it never
  // came up, when its reply is garbled or late (the Liveness deadlines), or
  // when a stop signal arrives.
  void receive(wire::Reply& reply) override;

 private:
  // Waits for the reply to the request in flight; returns false on timeout
  // (or a stop signal) with `why` set, instead of throwing.
  bool await_reply(wire::Reply& reply, std::chrono::steady_clock::time_point deadline,
                   std::string& why);
  void drain_heartbeats();
  // Sends a heartbeat ping every Liveness::heartbeat_interval.
  void ping_if_due(std::chrono::steady_clock::time_point now);
  std::string who() const;

  std::string name_;
  std::string endpoint_;
  Liveness liveness_;
  zmq::context_t context_;
  zmq::socket_t requests_;
  zmq::socket_t heartbeats_;
  std::string session_field_;              // the session token as a serialized Request field
  std::chrono::milliseconds deadline_{0};  // of the request in flight
  std::chrono::steady_clock::time_point sent_at_;
  zmq::message_t outgoing_;
  zmq::message_t incoming_;
  zmq::message_t beat_;
  std::chrono::steady_clock::time_point connected_at_;
  std::chrono::steady_clock::time_point last_ping_;
  // When the oldest ping not answered yet (by a heartbeat or a reply) was sent.
  std::optional<std::chrono::steady_clock::time_point> unanswered_since_;
  bool heard_ = false;      // at least one heartbeat arrived
  bool in_flight_ = false;  // a request awaits its reply
  bool finishing_ = false;  // the request in flight is a Finish
  bool finished_ = false;   // a Finish was answered: the service has gone
  bool accepted_ = false;   // a HelloReply arrived
  bool lost_ = false;
};

}  // namespace cosim::transport
