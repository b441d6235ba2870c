#include "remote_participant.h"

#include <cstdio>

#include "bad_input.h"
#include "endpoint.h"
#include "frame.h"
#include "stop_signal.h"

namespace cosim::transport {

namespace {

using Clock = std::chrono::steady_clock;

std::string seconds_text(std::chrono::milliseconds duration) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(duration.count()) / 1000.0);
  return text;
}

}  // namespace

RemoteParticipant::RemoteParticipant(std::string name, const std::string& endpoint,
                                     Liveness liveness, const std::string& session_token,
                                     const std::optional<CurveClientKeys>& curve)
    : name_(std::move(name)),
      endpoint_(connect_endpoint(endpoint)),
      liveness_(liveness),
      context_(1),
      requests_(context_, zmq::socket_type::req),
      heartbeats_(context_, zmq::socket_type::dealer) {
  // Nothing may hold the orchestrator's exit up once a service is lost.
  requests_.set(zmq::sockopt::linger, 0);
  heartbeats_.set(zmq::sockopt::linger, 0);
  // A few pings queue while the service is not up yet; more are dropped.
  heartbeats_.set(zmq::sockopt::sndhwm, 4);
  // Before connect, where the limits take effect: a peer that announces a
  // larger message is disconnected before its bytes are buffered.
  requests_.set(zmq::sockopt::maxmsgsize, kMaxMessageBytes);
  heartbeats_.set(zmq::sockopt::maxmsgsize, kMaxSmallMessageBytes);
  if (curve) {
    make_curve_client(requests_, *curve);
    make_curve_client(heartbeats_, *curve);
  }
  requests_.connect(endpoint_);
  heartbeats_.connect(heartbeat_endpoint(endpoint_));
  connected_at_ = Clock::now();
  if (!session_token.empty()) {
    wire::Request stamp;
    stamp.set_session(session_token);
    session_field_ = stamp.SerializeAsString();
  }
}

RemoteParticipant::~RemoteParticipant() {
  // Finish makes a service write its final outputs: only into a run folder
  // that an accepted handshake named.
  if (lost_ || finished_ || in_flight_ || !accepted_) return;
  try {
    wire::Request finish;
    finish.mutable_finish();
    send(finish);
    wire::Reply reply;
    std::string why;
    await_reply(reply, Clock::now() + liveness_.heartbeat_timeout, why);
  } catch (const std::exception&) {
    // Best effort: the launcher stops whatever is left.
  }
}

std::string RemoteParticipant::who() const {
  return "the " + name_ + " service (" + endpoint_ + ")";
}

void RemoteParticipant::send(const wire::Request& request) {
  if (in_flight_) throw RunFailure(who() + ": a request was sent before the last reply arrived");
  if (lost_) throw RunFailure(who() + " was lost earlier");
  // Serialized messages concatenate as a merge: the token field appended to
  // the request's bytes saves copying a large request to stamp it.
  encode_frame(request, outgoing_, session_field_);
  try {
    // REQ queues the frame until the connection is up, so this does not
    // block on a service that is still starting.
    if (!requests_.send(outgoing_, zmq::send_flags::dontwait)) {
      throw RunFailure(who() + ": the request could not be queued");
    }
  } catch (const zmq::error_t& e) {
    lost_ = true;
    throw RunFailure(who() + ": cannot send: " + e.what());
  }
  in_flight_ = true;
  finishing_ = request.has_finish();
  sent_at_ = Clock::now();
  deadline_ = request.has_step() ? liveness_.step_reply_deadline : liveness_.other_reply_deadline;
}

void RemoteParticipant::drain_heartbeats() {
  while (heartbeats_.recv(beat_, zmq::recv_flags::dontwait)) {
    heard_ = true;
    unanswered_since_.reset();
  }
}

void RemoteParticipant::ping_if_due(Clock::time_point now) {
  if (now - last_ping_ < liveness_.heartbeat_interval) return;
  last_ping_ = now;
  // Dropped when the queue is full (the service is not up, or not reading):
  // the silence is what counts.
  try {
    (void)heartbeats_.send(zmq::message_t(), zmq::send_flags::dontwait);
  } catch (const zmq::error_t&) {
  }
  if (!unanswered_since_) unanswered_since_ = now;
}

bool RemoteParticipant::await_reply(wire::Reply& reply, Clock::time_point deadline,
                                    std::string& why) {
  zmq::pollitem_t items[] = {{requests_.handle(), 0, ZMQ_POLLIN, 0},
                             {heartbeats_.handle(), 0, ZMQ_POLLIN, 0}};
  while (true) {
    try {
      zmq::poll(items, 2, liveness_.poll_interval);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    drain_heartbeats();
    if (requests_.recv(incoming_, zmq::recv_flags::dontwait)) {
      // A reply is as good a sign of life as a heartbeat.
      heard_ = true;
      unanswered_since_.reset();
      in_flight_ = false;
      const std::string garbled = decode_frame(incoming_.data(), incoming_.size(), reply);
      if (!garbled.empty()) {
        lost_ = true;
        why = who() + " sent a garbled reply: " + garbled;
        return false;
      }
      if (finishing_) finished_ = true;
      if (reply.has_hello()) accepted_ = true;
      return true;
    }
    const auto now = Clock::now();
    ping_if_due(now);
    if (stop_requested()) {
      why =
          "interrupted by signal " + std::to_string(stop_signal()) + " while waiting for " + who();
      return false;
    }
    if (!heard_ && now - connected_at_ > liveness_.startup_timeout) {
      lost_ = true;
      why = who() + " did not come up within " + seconds_text(liveness_.startup_timeout) +
            " (is it running, on this endpoint?)";
      return false;
    }
    // Counted from the oldest ping not answered yet: only while a reply is
    // awaited, so time the orchestrator spends elsewhere is not silence.
    if (heard_ && unanswered_since_ && now - *unanswered_since_ > liveness_.heartbeat_timeout) {
      lost_ = true;
      why = who() + " stopped answering: no heartbeat for " +
            seconds_text(liveness_.heartbeat_timeout);
      return false;
    }
    if (now > deadline) {
      why = who() + " did not answer in time";
      return false;
    }
    // Only once the service was heard: before that, the startup timeout
    // applies.
    if (heard_ && deadline_.count() > 0 && now - sent_at_ > deadline_) {
      lost_ = true;
      why = who() + " did not reply within " + seconds_text(deadline_) +
            " although its heartbeat lives: it is wedged (an engine step far longer than the "
            "scene predicts) or its reply was lost";
      return false;
    }
  }
}

void RemoteParticipant::receive(wire::Reply& reply) {
  if (!in_flight_) throw RunFailure(who() + ": receive without a request");
  std::string why;
  if (!await_reply(reply, Clock::time_point::max(), why)) throw RunFailure(why);
}

}  // namespace cosim::transport
