// The monitoring publisher: a RunObserver that turns the run's progress into
// MonitorFrame messages (proto/cosim.proto) and publishes them on a ZeroMQ
// XPUB socket for the SUB clients in client/.
//
// Why it cannot slow the run: the orchestrator's thread only decides whether
// a frame is due (a clock read) and, a few times a second, copies a small
// down-sampled field into a one-slot mailbox, replacing any frame not yet
// sent. A background thread serialises and sends without blocking; the
// socket has a small high-water mark and drops frames for a subscriber that
// does not read. All it receives are subscriptions, which that thread counts
// and drops (bounding what a flood of them can make libzmq hold), so no
// client can change the run through it.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "cosim.pb.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace cosim::monitor {

inline constexpr const char* kDefaultMonitorEndpoint = "tcp://127.0.0.1:5570";
inline constexpr double kDefaultFrameRateHz = 5;
// Frames queued per subscriber before ZeroMQ drops newer ones for it.
inline constexpr int kSendHighWaterMark = 4;
// Subscribers send subscriptions, a few bytes (CURVE handshakes a few
// hundred): larger messages drop the connection.
inline constexpr int64_t kMaxSubscriptionBytes = 4096;
// Distinct subscriptions held before the socket is closed and bound afresh
// (a viewer sends one); the queue of subscriptions per connection (one: each
// reading of the socket takes a queue's whole content into libzmq's tree,
// and a queue of 64 let a flood put tens of MB there before it was seen);
// how often the sender thread reads them.
inline constexpr int64_t kMaxSubscriptions = 256;
inline constexpr int kSubscriptionQueue = 1;
inline constexpr std::chrono::milliseconds kSubscriptionCheck{20};
inline constexpr std::chrono::milliseconds kRebindPatience{2000};
// The final frame is sent this many more times, this far apart (see send_loop).
inline constexpr int kFinalFrameRepeats = 3;
inline constexpr std::chrono::milliseconds kFinalFrameRepeatInterval{100};

struct PublisherOptions {
  std::string endpoint = kDefaultMonitorEndpoint;
  double frame_rate_hz = kDefaultFrameRateHz;
  // Binding to anything but loopback (or ipc://) publishes the run to the
  // network: it has to be asked for, and needs a CURVE key.
  bool allow_remote = false;
  // The field is down-sampled to at most this many samples across.
  int field_samples_across = 240;
  // Kernel send buffer of each tcp connection: small, so that a slow viewer
  // is not handed megabytes of stale frames before ZeroMQ starts dropping.
  int socket_send_buffer_bytes = 128 * 1024;
  // Non-empty: the Z85 CURVE secret key of the publisher. Frames are then
  // encrypted, and only viewers that know the matching public key connect.
  std::string curve_secret_key;
  // How long closing waits for the final frame to leave (a subscriber that
  // does not read can hold it for this long at most).
  std::chrono::milliseconds linger{250};
};

// The scene's monitoring block, then the command line's endpoint if given.
PublisherOptions publisher_options(const scene::Scene& scene, const std::string& endpoint_override,
                                   bool allow_remote);

// The Z85 secret key in FILE (the first 40 characters of its first line, as
// `cosim_monitor --keygen` writes it); throws BadInput if it is not one.
std::string read_curve_secret_key(const std::string& file);

// The Z85 public key of a Z85 secret key (empty if it is not one), for
// viewers' --server-key.
std::string curve_public_key(const std::string& secret_key);

// True for ipc://, inproc:// and tcp:// on 127.0.0.0/8, localhost or [::1].
bool is_local_endpoint(const std::string& endpoint);

class MonitorPublisher final : public RunObserver {
 public:
  // Binds at once; throws BadInput if the endpoint is refused or taken.
  MonitorPublisher(const LoadedScene& loaded, PublisherOptions options);
  // Sends the frame still in the mailbox (the final one), then closes.
  ~MonitorPublisher() override;
  MonitorPublisher(const MonitorPublisher&) = delete;
  MonitorPublisher& operator=(const MonitorPublisher&) = delete;

  int monitor_field_stride(int64_t step) override;
  double frame_period_seconds() const override {
    return std::chrono::duration<double>(period_).count();
  }
  void observe(const StepObservation& observation) override;
  void finished(const std::string& status, const std::string& reason) override;

  // The endpoint as bound (a tcp port given as * resolved).
  const std::string& endpoint() const { return bound_endpoint_; }
  uint64_t frames_built() const { return frames_built_; }
  uint64_t frames_sent() const { return frames_sent_.load(); }
  // Times a subscription flood made the publisher close and bind again.
  uint64_t reopenings() const { return reopenings_.load(); }

 private:
  void hand_over(const wire::MonitorFrame& frame);
  void send_loop();
  void send(const std::string& bytes);
  zmq::socket_t open_socket(const std::string& endpoint);
  void read_subscriptions();
  void reopen();

  PublisherOptions options_;
  std::chrono::steady_clock::duration period_;
  int stride_ = 1;
  wire::MonitorFrame latest_;  // the orchestrator thread's copy of the last frame built
  bool frame_due_ = false;
  std::chrono::steady_clock::time_point next_due_{};
  int64_t last_frame_step_ = 0;
  double last_frame_wall_ = 0;
  uint64_t frames_built_ = 0;

  zmq::context_t context_{1};
  zmq::socket_t socket_;
  std::string bound_endpoint_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::unique_ptr<wire::MonitorFrame> mailbox_;  // guarded by mutex_
  bool closing_ = false;                         // guarded by mutex_
  std::atomic<uint64_t> frames_sent_{0};
  int64_t subscriptions_ = 0;  // distinct ones held by the socket; the sender thread's
  std::atomic<uint64_t> reopenings_{0};
  std::thread sender_;
};

}  // namespace cosim::monitor
