#include "serve.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

#include <unistd.h>

#include <zmq.hpp>

#include "bad_input.h"
#include "curve.h"
#include "endpoint.h"
#include "frame.h"
#include "request_gate.h"
#include "stop_signal.h"

namespace cosim::transport {

namespace {

// `max_message_bytes` is set before bind: libzmq copies a socket's options
// into its listener when it binds, so a limit set later never applies to the
// connections that listener accepts.
zmq::socket_t bound_socket(
    zmq::context_t& context, zmq::socket_type type, const std::string& endpoint,
    const std::string& role, int64_t max_message_bytes,
    const std::function<void(zmq::socket_t&)>& configure = [](zmq::socket_t&) {}) {
  zmq::socket_t socket(context, type);
  socket.set(zmq::sockopt::maxmsgsize, max_message_bytes);
  configure(socket);
  try {
    socket.bind(endpoint);
  } catch (const zmq::error_t& e) {
    throw RunFailure("the " + role + " service cannot listen on " + endpoint + ": " + e.what());
  }
  return socket;
}

// Answers every heartbeat ping with a sequence number, from its own thread,
// for as long as the process runs, whatever the service's main thread is
// doing. A ROUTER socket, not a publisher: a publisher keeps every distinct
// subscription a peer sends until that peer leaves (a flood of them grew
// one to gigabytes), where a ROUTER frees each ping once answered, and drops
// answers to a peer that does not read them (a small high-water mark).
class HeartbeatResponder {
 public:
  HeartbeatResponder(zmq::context_t& context, const std::string& endpoint, const std::string& role,
                     const std::optional<CurveServerKeys>& curve)
      : socket_(bound_socket(context, zmq::socket_type::router, endpoint, role,
                             kMaxSmallMessageBytes, [&curve](zmq::socket_t& socket) {
                               socket.set(zmq::sockopt::sndhwm, kHeartbeatHighWaterMark);
                               socket.set(zmq::sockopt::linger, 0);
                               if (curve) make_curve_server(socket, *curve);
                             })) {
    thread_ = std::thread([this] { respond(); });
  }
  ~HeartbeatResponder() {
    stopping_.store(true);
    thread_.join();
  }
  HeartbeatResponder(const HeartbeatResponder&) = delete;
  HeartbeatResponder& operator=(const HeartbeatResponder&) = delete;

 private:
  void respond() {
    // Stop signals belong to the main thread, which polls for them.
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, nullptr);
    uint64_t sequence = 0;
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    zmq::message_t peer;
    zmq::message_t part;
    while (!stopping_.load()) {
      try {
        // Wakes at least every kStopCheck for the stop flag.
        zmq::poll(items, 1, kStopCheck);
      } catch (const zmq::error_t&) {
        continue;  // EINTR
      }
      try {
        while (socket_.recv(peer, zmq::recv_flags::dontwait)) {
          // The peer's routing id, then its ping (whatever it holds).
          bool more = peer.more();
          while (more) {
            (void)socket_.recv(part, zmq::recv_flags::dontwait);
            more = part.more();
          }
          ++sequence;
          // A peer at its high-water mark, or gone, loses this answer.
          if (socket_.send(peer, zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
            (void)socket_.send(zmq::buffer(&sequence, sizeof sequence), zmq::send_flags::dontwait);
          }
        }
      } catch (const zmq::error_t&) {
        // A peer that left mid-answer: the next ping is answered afresh.
      }
    }
  }

  // Answers queued to one peer before further ones are dropped.
  static constexpr int kHeartbeatHighWaterMark = 8;
  static constexpr std::chrono::milliseconds kStopCheck{50};
  zmq::socket_t socket_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

void reject(wire::Reply& reply, const std::string& role, const std::string& why) {
  reply.Clear();
  reply.mutable_error()->set_message(role + " service: request rejected: " + why);
}

// ZeroMQ leaves the socket files of ipc endpoints behind; a service removes
// its own on the way out, however it leaves.
class IpcFileRemover {
 public:
  explicit IpcFileRemover(std::vector<std::string> endpoints) : endpoints_(std::move(endpoints)) {}
  ~IpcFileRemover() {
    for (const auto& endpoint : endpoints_) {
      if (endpoint.rfind("ipc://", 0) == 0) ::unlink(endpoint.c_str() + 6);
    }
  }
  IpcFileRemover(const IpcFileRemover&) = delete;
  IpcFileRemover& operator=(const IpcFileRemover&) = delete;

 private:
  std::vector<std::string> endpoints_;
};

ServeEnd serve_loop(const CoreBuilder& build_core, const std::string& requests_endpoint,
                    const std::string& beats_endpoint, const ServeOptions& options) {
  zmq::context_t context(1);
  // Before the sockets bind, and closed after them.
  std::optional<CurveAuthenticator> authenticator;
  if (options.curve) authenticator.emplace(context, options.curve->client_public_key);
  zmq::socket_t socket =
      bound_socket(context, zmq::socket_type::rep, requests_endpoint, options.role,
                   options.max_request_bytes, [&options](zmq::socket_t& s) {
                     if (options.curve) make_curve_server(s, *options.curve);
                   });
  // Long enough for the last reply (to Finish) to leave before the process
  // ends; a peer that has gone cannot hold the exit up for longer.
  socket.set(zmq::sockopt::linger, 1000);
  HeartbeatResponder heartbeat(context, beats_endpoint, options.role, options.curve);
  // Built only now, with the heartbeat running: building a grain sample can
  // take longer than a client waits for a silent service, but not for one it
  // hears. Requests that arrive meanwhile wait in the socket.
  ServiceCore& core = build_core();

  RequestGate gate(core, options.role, options.session_token);
  zmq::message_t incoming;
  zmq::message_t outgoing;
  zmq::pollitem_t items[] = {{socket.handle(), 0, ZMQ_POLLIN, 0}};
  while (!stop_requested()) {
    try {
      zmq::poll(items, 1, options.liveness.poll_interval);
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) continue;
      throw;
    }
    if ((items[0].revents & ZMQ_POLLIN) == 0) continue;
    if (!socket.recv(incoming, zmq::recv_flags::dontwait)) continue;
    // A REP socket must answer every request once; extra parts are drained
    // and the whole message refused.
    bool multipart = false;
    while (incoming.more()) {
      multipart = true;
      zmq::message_t extra;
      (void)socket.recv(extra);
      incoming.swap(extra);
    }
    bool finish = false;
    if (multipart) {
      wire::Reply reply;
      reject(reply, options.role, "multipart messages are not part of the protocol");
      encode_frame(reply, outgoing);
    } else {
      finish = gate.answer(incoming.data(), incoming.size(), outgoing);
    }
    socket.send(outgoing, zmq::send_flags::none);
    if (finish) return ServeEnd::kFinished;
  }
  return ServeEnd::kStopped;
}

}  // namespace

ServeEnd serve(ServiceCore& core, const std::string& endpoint, const ServeOptions& options) {
  return serve([&core]() -> ServiceCore& { return core; }, endpoint, options);
}

ServeEnd serve(const CoreBuilder& build_core, const std::string& endpoint,
               const ServeOptions& options) {
  const std::string requests_endpoint = bind_endpoint(endpoint);
  const std::string beats_endpoint = heartbeat_endpoint(requests_endpoint);
  if (options.handle_stop_signals) install_stop_signal_handlers();
  // Its destructor runs once serve_loop has closed the sockets.
  const IpcFileRemover remover({requests_endpoint, beats_endpoint});
  return serve_loop(build_core, requests_endpoint, beats_endpoint, options);
}

}  // namespace cosim::transport
