// The receiving end of the monitoring stream, shared by the clients: a SUB
// socket on the orchestrator's PUB endpoint, and what every client derives
// from a frame (water depth per column, a side-view picture).
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "cosim.pb.h"
#include "io/png_image.h"

namespace cosim::client {

inline constexpr const char* kDefaultEndpoint = "tcp://127.0.0.1:5570";
inline constexpr int64_t kMaxFrameBytes = int64_t{64} << 20;

class FrameSubscriber {
 public:
  // Connecting never fails for want of a publisher: ZeroMQ reconnects until
  // one appears, so a client may start before the run or join it mid-way.
  // A non-empty server_public_key (Z85) makes the connection CURVE-encrypted,
  // with a fresh key pair for this viewer: for runs published with a key.
  explicit FrameSubscriber(const std::string& endpoint, const std::string& server_public_key = "");
  // The next frame, or nothing if none arrives within timeout. A message
  // that does not decode is skipped (counted in undecodable()).
  std::optional<wire::MonitorFrame> receive(std::chrono::milliseconds timeout);
  // Like receive(), then skips to the newest frame already queued (a final
  // frame is never skipped): for viewers slower than the stream.
  std::optional<wire::MonitorFrame> receive_latest(std::chrono::milliseconds timeout);
  int64_t undecodable() const { return undecodable_; }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
  int64_t undecodable_ = 0;
};

// The publisher's public key from --server-key: the key itself (40 Z85
// characters) or a file holding it on its first line. Throws
// std::runtime_error if neither.
std::string read_server_key(const std::string& key_or_file);

// Writes a new CURVE key pair: PREFIX.key (secret, for the orchestrator's
// --monitor-key, readable by the owner only) and PREFIX.pub (public, for
// viewers' --server-key). Throws std::runtime_error on failure.
void write_key_pair(const std::string& prefix);

// Height of the water surface above the bottom of the field in each column
// (m): the fill fractions of its samples times the sample size, where grain
// and obstacle samples under water (the nearest non-solid sample above them
// holds liquid) count as full, so that a submerged grain raises the surface
// instead of leaving a hole in it. Empty when the frame has no field.
std::vector<double> column_surface_heights(const wire::MonitorFrame& frame);

// Per field sample (row-major, x fastest): 1 where a grain or obstacle
// sample lies under water in the sense above, else 0. Empty without a field.
std::vector<uint8_t> submerged_solids(const wire::MonitorFrame& frame);

// Side view of a frame, width pixels across (rounded to even sizes, as video
// encoders want): sky, water shaded by fill fraction (grain samples as the
// water or sky around them), obstacles grey, the free surface as a dark line,
// grains as sand-coloured discs with outlines, and a dashed red ruler at the
// initial depth h0.
io::RgbImage render_frame(const wire::MonitorFrame& frame, int width);

// render_frame inside axes in metres (mm, cm or m), with the time above it
// and a scale bar, as the snapshots have (io/png_axes.h); padded to even
// sizes. Every frame of one run gets the same size.
io::RgbImage render_frame_with_axes(const wire::MonitorFrame& frame, int width);

// "12.3 s", "4 min 05 s", "1 h 02 min".
std::string format_seconds(double seconds);

}  // namespace cosim::client
