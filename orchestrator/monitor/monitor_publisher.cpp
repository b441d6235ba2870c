#include "monitor_publisher.h"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "bad_input.h"
#include "units.h"

namespace cosim::monitor {

PublisherOptions publisher_options(const scene::Scene& scene, const std::string& endpoint_override,
                                   bool allow_remote) {
  PublisherOptions options;
  if (scene.has_monitoring()) {
    if (!scene.monitoring().endpoint().empty()) options.endpoint = scene.monitoring().endpoint();
    if (scene.monitoring().frame_rate_hz() > 0)
      options.frame_rate_hz = scene.monitoring().frame_rate_hz();
  }
  if (!endpoint_override.empty()) options.endpoint = endpoint_override;
  options.allow_remote = allow_remote;
  return options;
}

std::string curve_public_key(const std::string& secret_key) {
  char public_key[41];
  if (zmq_curve_public(public_key, secret_key.c_str()) != 0) return "";
  return std::string(public_key, 40);
}

std::string read_curve_secret_key(const std::string& file) {
  std::ifstream in(file);
  std::string key;
  if (!in || !std::getline(in, key)) throw BadInput("monitor: cannot read the key file " + file);
  key = key.substr(0, key.find_last_not_of(" \t\r") + 1);
  char public_key[41];
  if (key.size() != 40 || zmq_curve_public(public_key, key.c_str()) != 0) {
    throw BadInput("monitor: " + file + " does not hold a Z85 CURVE secret key (40 characters)");
  }
  return key;
}

bool is_local_endpoint(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0) return true;
  if (endpoint.rfind("tcp://", 0) != 0) return false;
  const std::string address = endpoint.substr(6);
  std::string host;
  if (!address.empty() && address.front() == '[') {
    const size_t close = address.find(']');
    if (close == std::string::npos) return false;
    host = address.substr(1, close - 1);
    return host == "::1";
  }
  host = address.substr(0, address.rfind(':'));
  return host == "localhost" || host.rfind("127.", 0) == 0;
}

MonitorPublisher::MonitorPublisher(const LoadedScene& loaded, PublisherOptions options)
    : options_(std::move(options)) {
  if (!(options_.frame_rate_hz > 0) || !std::isfinite(options_.frame_rate_hz)) {
    throw BadInput("monitor: the frame rate must be a positive number of frames per second");
  }
  if (!options_.allow_remote && !is_local_endpoint(options_.endpoint)) {
    throw BadInput("monitor: " + options_.endpoint +
                   " is not a loopback or ipc endpoint; publishing a run to the network needs "
                   "--monitor-remote");
  }
  // Beyond loopback, anyone who reaches the port would read the run (and
  // could flood the socket): only viewers that know the key may connect.
  if (!is_local_endpoint(options_.endpoint) && options_.curve_secret_key.empty()) {
    throw BadInput("monitor: " + options_.endpoint +
                   " publishes beyond loopback, which needs CURVE: make a key pair with "
                   "cosim_monitor --keygen PREFIX, give the orchestrator --monitor-key "
                   "PREFIX.key and the viewers --server-key PREFIX.pub");
  }
  period_ = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options_.frame_rate_hz));

  const scene::Scene& scene = loaded.scene;
  int columns = 0;
  if (scene.has_fluid()) {
    if (scene.fluid().model() == scene::SHALLOW_WATER) {
      columns = scene.fluid().shallow_water_cells();
    } else {
      columns = derive_lattice_units(scene).nx;
    }
  }
  const int across = std::max(1, options_.field_samples_across);
  stride_ = std::max(1, (columns + across - 1) / across);

  latest_.set_scene(scene.name());
  latest_.set_domain_length(scene.domain().length());
  latest_.set_domain_height(scene.domain().height());
  latest_.set_h0(scene.has_fluid() ? scene.fluid().h0() : 0.0);
  latest_.set_has_fluid(scene.has_fluid());
  latest_.set_has_grains(scene.has_grains());

  try {
    socket_ = open_socket(options_.endpoint);
  } catch (const zmq::error_t& e) {
    throw BadInput("monitor: cannot publish on " + options_.endpoint + ": " + e.what());
  }
  bound_endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  sender_ = std::thread([this] { send_loop(); });
}

MonitorPublisher::~MonitorPublisher() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  sender_.join();
}

int MonitorPublisher::monitor_field_stride(int64_t step) {
  const auto now = std::chrono::steady_clock::now();
  // The last step is always shown, so that the final frame holds the end state.
  frame_due_ = step == 0 || now >= next_due_ || step == latest_.total_steps();
  if (!frame_due_) return 0;
  next_due_ = now + period_;
  return stride_;
}

void MonitorPublisher::observe(const StepObservation& o) {
  // Cheap scalars always, so that the final frame is current even if the run
  // fails between two frames.
  latest_.set_step(o.step);
  latest_.set_total_steps(o.total_steps);
  latest_.set_t(o.t);
  latest_.set_t_nondimensional(o.T);
  latest_.set_wall_seconds(o.wall_seconds);
  latest_.set_eta_seconds(o.step > 0 ? o.wall_seconds / static_cast<double>(o.step) *
                                           static_cast<double>(o.total_steps - o.step)
                                     : 0.0);
  latest_.set_fluid_compute_seconds(o.fluid_compute_seconds);
  latest_.set_grain_compute_seconds(o.grain_compute_seconds);
  latest_.set_other_seconds(
      std::max(0.0, o.wall_seconds - o.fluid_compute_seconds - o.grain_compute_seconds));
  if (o.fluid_diagnostics != nullptr) {
    const double initial = o.fluid_diagnostics->initial_mass();
    latest_.set_mass_drift(initial != 0 ? o.fluid_diagnostics->total_mass() / initial - 1 : 0.0);
    latest_.set_peak_mach(o.fluid_diagnostics->peak_mach());
  }
  if (o.grain_diagnostics != nullptr) {
    latest_.set_grain_kinetic_energy(o.grain_diagnostics->kinetic_energy());
  }
  if (!frame_due_) return;
  frame_due_ = false;

  // The rate over at least half a frame period: the forced frame of the last
  // step may come a few steps after the previous one.
  const double interval = o.wall_seconds - last_frame_wall_;
  if (interval >= 0.5 / options_.frame_rate_hz || o.step == last_frame_step_ + 1 ||
      latest_.steps_per_second() == 0) {
    latest_.set_steps_per_second(
        interval > 0 ? static_cast<double>(o.step - last_frame_step_) / interval : 0.0);
    last_frame_step_ = o.step;
    last_frame_wall_ = o.wall_seconds;
  }
  if (o.fluid != nullptr && o.fluid->has_monitor_field()) {
    *latest_.mutable_field() = o.fluid->monitor_field();
  } else {
    latest_.clear_field();
  }
  latest_.clear_grain_x();
  latest_.clear_grain_y();
  latest_.clear_grain_radius();
  if (o.grain != nullptr) {
    const auto& bodies = o.grain->bodies();
    latest_.mutable_grain_x()->Add(bodies.x().begin(), bodies.x().end());
    latest_.mutable_grain_y()->Add(bodies.y().begin(), bodies.y().end());
    latest_.mutable_grain_radius()->Add(bodies.radius().begin(), bodies.radius().end());
  }
  latest_.clear_probes();
  if (o.probes != nullptr) {
    for (const auto& probe : *o.probes) *latest_.add_probes() = probe;
  }
  hand_over(latest_);
}

void MonitorPublisher::finished(const std::string& status, const std::string& reason) {
  latest_.set_final(true);
  latest_.set_status(status);
  latest_.set_reason(reason);
  latest_.set_eta_seconds(0);
  hand_over(latest_);
}

void MonitorPublisher::hand_over(const wire::MonitorFrame& frame) {
  auto copy = std::make_unique<wire::MonitorFrame>(frame);
  copy->set_sequence(++frames_built_);
  {
    std::lock_guard lock(mutex_);
    // Latest frame wins: a frame the sender has not taken yet is replaced,
    // except the final one, which nothing may replace.
    if (mailbox_ && mailbox_->final()) return;
    mailbox_ = std::move(copy);
  }
  wake_.notify_one();
}

zmq::socket_t MonitorPublisher::open_socket(const std::string& endpoint) {
  // XPUB, not PUB: the same stream to SUB viewers, but the subscriptions
  // come up to this thread, which counts the distinct ones (see
  // read_subscriptions).
  zmq::socket_t socket(context_, zmq::socket_type::xpub);
  socket.set(zmq::sockopt::sndhwm, kSendHighWaterMark);
  // Subscriptions waiting in a connection's queue: libzmq adds a queue's
  // whole content to its subscription tree at once, so this bounds what one
  // reading can add.
  socket.set(zmq::sockopt::rcvhwm, kSubscriptionQueue);
  socket.set(zmq::sockopt::sndbuf, options_.socket_send_buffer_bytes);
  socket.set(zmq::sockopt::linger, static_cast<int>(options_.linger.count()));
  // Subscribers only send subscriptions: a few bytes. Set before bind, where
  // it takes effect.
  socket.set(zmq::sockopt::maxmsgsize, kMaxSubscriptionBytes);
  if (!options_.curve_secret_key.empty()) {
    socket.set(zmq::sockopt::curve_server, true);
    socket.set(zmq::sockopt::curve_secretkey, options_.curve_secret_key);
  }
  socket.bind(endpoint);
  return socket;
}

void MonitorPublisher::read_subscriptions() {
  // libzmq keeps every distinct subscription of a connected peer (about
  // 1.6 kB each) and passes each new one up once; viewers send one (the
  // empty topic). Past kMaxSubscriptions some peer is flooding: the socket
  // is closed, which frees them all, and bound again; viewers reconnect and
  // subscribe afresh on their own.
  zmq::message_t message;
  try {
    while (socket_.recv(message, zmq::recv_flags::dontwait)) {
      const auto* bytes = static_cast<const unsigned char*>(message.data());
      if (message.size() == 0) continue;
      if (bytes[0] == 1) {
        ++subscriptions_;
      } else if (bytes[0] == 0 && subscriptions_ > 0) {
        --subscriptions_;
      }
      if (subscriptions_ > kMaxSubscriptions) {
        reopen();
        return;
      }
    }
  } catch (const zmq::error_t&) {
    // EINTR: the next round reads on.
  }
}

void MonitorPublisher::reopen() {
  ++reopenings_;
  subscriptions_ = 0;
  socket_.set(zmq::sockopt::linger, 0);
  socket_.close();
  // libzmq closes the old listener from its I/O thread, a moment later: the
  // address is busy until then.
  const auto give_up = std::chrono::steady_clock::now() + kRebindPatience;
  for (;;) {
    try {
      socket_ = open_socket(bound_endpoint_);
      return;
    } catch (const zmq::error_t& e) {
      if (e.num() != EADDRINUSE || std::chrono::steady_clock::now() > give_up) {
        // Taken by another program meanwhile: the run goes on unwatched.
        std::fprintf(stderr, "monitor: stopped publishing after a subscription flood: %s: %s\n",
                     bound_endpoint_.c_str(), e.what());
        return;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void MonitorPublisher::send(const std::string& bytes) {
  if (!socket_) return;
  // PUB never blocks: a subscriber at its high-water mark loses the frame.
  try {
    if (socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait)) ++frames_sent_;
  } catch (const zmq::error_t&) {
    // A failed send loses one frame; the run goes on regardless.
  }
}

void MonitorPublisher::send_loop() {
  std::string bytes;
  for (;;) {
    std::unique_ptr<wire::MonitorFrame> frame;
    bool closing = false;
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, kSubscriptionCheck, [this] { return mailbox_ != nullptr || closing_; });
      frame = std::move(mailbox_);
      closing = closing_;
    }
    if (socket_) read_subscriptions();
    if (frame) {
      frame->SerializeToString(&bytes);
      send(bytes);
      // A viewer whose queue is full when the final frame comes would lose
      // it and never learn that the run ended: repeat it (same sequence) a
      // few times while its queue drains. The run is over by now.
      if (frame->final()) {
        for (int repeat = 0; repeat < kFinalFrameRepeats; ++repeat) {
          std::this_thread::sleep_for(kFinalFrameRepeatInterval);
          send(bytes);
        }
      }
    }
    if (closing) break;
  }
  socket_.close();
}

}  // namespace cosim::monitor
