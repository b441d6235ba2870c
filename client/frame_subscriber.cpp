#include "frame_subscriber.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "io/png_axes.h"

namespace cosim::client {

FrameSubscriber::FrameSubscriber(const std::string& endpoint, const std::string& server_public_key)
    : socket_(context_, zmq::socket_type::sub) {
  if (!server_public_key.empty()) {
    char public_key[41], secret_key[41];
    if (zmq_curve_keypair(public_key, secret_key) != 0) {
      throw std::runtime_error("this libzmq has no CURVE support");
    }
    socket_.set(zmq::sockopt::curve_serverkey, server_public_key);
    socket_.set(zmq::sockopt::curve_publickey, std::string(public_key, 40));
    socket_.set(zmq::sockopt::curve_secretkey, std::string(secret_key, 40));
  }
  // Only the newest frame matters to a viewer that fell behind.
  socket_.set(zmq::sockopt::rcvhwm, 4);
  // A frame is at most a few megabytes (a down-sampled field, the grains):
  // a publisher announcing more is dropped before its bytes are buffered.
  socket_.set(zmq::sockopt::maxmsgsize, kMaxFrameBytes);
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::subscribe, "");
  socket_.connect(endpoint);
}

std::optional<wire::MonitorFrame> FrameSubscriber::receive(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  zmq::message_t message;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, 1, std::max(left, std::chrono::milliseconds(0)));
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      return std::nullopt;  // a signal: let the caller decide whether to stop
    }
    if ((items[0].revents & ZMQ_POLLIN) == 0) return std::nullopt;
    if (!socket_.recv(message, zmq::recv_flags::dontwait)) continue;
    wire::MonitorFrame frame;
    if (frame.ParseFromArray(message.data(), static_cast<int>(message.size()))) return frame;
    ++undecodable_;
  }
}

namespace {

bool is_z85_key(const std::string& text) {
  uint8_t decoded[32];
  return text.size() == 40 && zmq_z85_decode(decoded, text.c_str()) != nullptr;
}

}  // namespace

std::string read_server_key(const std::string& key_or_file) {
  if (is_z85_key(key_or_file)) return key_or_file;
  std::ifstream in(key_or_file);
  std::string key;
  if (!in || !std::getline(in, key)) {
    throw std::runtime_error("--server-key: " + key_or_file +
                             " is neither a Z85 key nor a readable file");
  }
  key = key.substr(0, key.find_last_not_of(" \t\r") + 1);
  if (!is_z85_key(key)) {
    throw std::runtime_error("--server-key: " + key_or_file + " does not hold a Z85 public key");
  }
  return key;
}

void write_key_pair(const std::string& prefix) {
  char public_key[41], secret_key[41];
  if (zmq_curve_keypair(public_key, secret_key) != 0) {
    throw std::runtime_error("this libzmq has no CURVE support");
  }
  const std::string secret_path = prefix + ".key", public_path = prefix + ".pub";
  // Created owner-only from the start: the secret never sits in a readable file.
  const int fd = ::open(secret_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const std::string line = std::string(secret_key, 40) + "\n";
  const bool written =
      fd >= 0 && ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  if (fd >= 0) ::close(fd);
  if (!written) throw std::runtime_error("cannot write " + secret_path);
  std::ofstream pub(public_path, std::ios::trunc);
  pub << public_key << '\n';
  if (!pub) throw std::runtime_error("cannot write " + public_path);
}

std::optional<wire::MonitorFrame> FrameSubscriber::receive_latest(
    std::chrono::milliseconds timeout) {
  auto frame = receive(timeout);
  while (frame && !frame->final()) {
    auto newer = receive(std::chrono::milliseconds(0));
    if (!newer) break;
    frame = std::move(newer);
  }
  return frame;
}

namespace {

constexpr uint8_t kInterfaceCode = 1, kFluidCode = 2, kObstacleCode = 3, kGrainCode = 4;

bool field_is_whole(const wire::MonitorFrame& frame) {
  if (!frame.has_field()) return false;
  const auto& field = frame.field();
  const size_t samples =
      static_cast<size_t>(std::max(field.nx(), 0)) * static_cast<size_t>(std::max(field.ny(), 0));
  return samples > 0 && field.fill().size() == samples && field.type().size() == samples;
}

}  // namespace

std::vector<uint8_t> submerged_solids(const wire::MonitorFrame& frame) {
  std::vector<uint8_t> submerged;
  if (!field_is_whole(frame)) return submerged;
  const auto& field = frame.field();
  const size_t nx = static_cast<size_t>(field.nx()), ny = static_cast<size_t>(field.ny());
  submerged.assign(nx * ny, 0);
  for (size_t i = 0; i < nx; ++i) {
    // Top down: a solid sample is under water when the nearest non-solid
    // sample above it holds liquid, which carries down through a pile.
    bool covered = false;
    for (size_t j = ny; j-- > 0;) {
      const size_t k = j * nx + i;
      const auto type = static_cast<uint8_t>(field.type()[k]);
      if (type == kGrainCode || type == kObstacleCode) {
        submerged[k] = covered ? 1 : 0;
      } else {
        covered = (type == kInterfaceCode || type == kFluidCode) &&
                  static_cast<uint8_t>(field.fill()[k]) > 0;
      }
    }
  }
  return submerged;
}

std::vector<double> column_surface_heights(const wire::MonitorFrame& frame) {
  std::vector<double> heights;
  if (!field_is_whole(frame)) return heights;
  const auto& field = frame.field();
  const size_t nx = static_cast<size_t>(field.nx()), ny = static_cast<size_t>(field.ny());
  const std::vector<uint8_t> submerged = submerged_solids(frame);
  heights.assign(nx, 0.0);
  for (size_t j = 0; j < ny; ++j) {
    for (size_t i = 0; i < nx; ++i) {
      const size_t k = j * nx + i;
      const double fill = submerged[k] != 0 ? 1.0 : static_cast<uint8_t>(field.fill()[k]) / 255.0;
      heights[i] += fill * field.dx();
    }
  }
  return heights;
}

namespace {

constexpr io::Rgb kSky{246, 248, 252};
constexpr io::Rgb kWater{46, 112, 186};
constexpr io::Rgb kSurface{12, 36, 84};
constexpr io::Rgb kObstacle{120, 120, 120};
constexpr io::Rgb kSand{214, 166, 92};
constexpr io::Rgb kSandOutline{110, 72, 30};
constexpr io::Rgb kRuler{200, 60, 60};

io::Rgb mix(io::Rgb a, io::Rgb b, double t) {
  auto channel = [t](uint8_t x, uint8_t y) {
    return static_cast<uint8_t>(std::lround(x + t * (static_cast<double>(y) - x)));
  };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

int even(int n) {
  return std::max(16, n + (n % 2));
}

}  // namespace

io::RgbImage render_frame(const wire::MonitorFrame& frame, int width) {
  const double length = frame.domain_length() > 0 ? frame.domain_length() : 1.0;
  const double height_m = frame.domain_height() > 0 ? frame.domain_height() : 0.5 * length;
  width = even(width);
  const int height = even(static_cast<int>(std::lround(width * height_m / length)));
  const double pixels_per_metre = width / length;
  io::RgbImage image(width, height, kSky);
  auto to_px_y = [&](double y) { return height - y * pixels_per_metre; };

  if (frame.has_field()) {
    const auto& field = frame.field();
    const int nx = field.nx(), ny = field.ny();
    const size_t samples =
        static_cast<size_t>(std::max(nx, 0)) * static_cast<size_t>(std::max(ny, 0));
    if (nx > 0 && ny > 0 && field.fill().size() == samples && field.type().size() == samples) {
      const std::vector<uint8_t> submerged = submerged_solids(frame);
      const double sample_px = field.dx() * pixels_per_metre;
      for (int py = 0; py < height; ++py) {
        const int j = static_cast<int>((height - 1 - py + 0.5) / sample_px);
        if (j < 0 || j >= ny) continue;
        for (int px = 0; px < width; ++px) {
          const int i = static_cast<int>((px + 0.5) / sample_px);
          if (i < 0 || i >= nx) continue;
          const size_t k =
              static_cast<size_t>(j) * static_cast<size_t>(nx) + static_cast<size_t>(i);
          const double fill = static_cast<uint8_t>(field.fill()[k]) / 255.0;
          switch (static_cast<uint8_t>(field.type()[k])) {
            case 1:
              image.set_pixel(px, py, mix(kSky, kWater, fill));
              break;
            case 2:
              image.set_pixel(px, py, kWater);
              break;
            case 3:
              image.set_pixel(px, py, kObstacle);
              break;
            case 4:
              // The disc drawn below shows the grain; around it, the
              // sample shows what surrounds the grain.
              image.set_pixel(px, py, submerged[k] != 0 ? kWater : mix(kSky, kWater, fill));
              break;
            default:
              break;
          }
        }
      }
      // The free surface at the surface height of each column, a line of 2 px.
      const std::vector<double> heights = column_surface_heights(frame);
      for (size_t i = 1; i < heights.size(); ++i) {
        if (heights[i - 1] <= 0 && heights[i] <= 0) continue;
        const double x0 = (static_cast<double>(i) - 0.5) * sample_px;
        const double x1 = (static_cast<double>(i) + 0.5) * sample_px;
        image.draw_line(x0, to_px_y(heights[i - 1]), x1, to_px_y(heights[i]), 2.0, kSurface);
      }
    }
  }
  const int grains =
      std::min({frame.grain_x_size(), frame.grain_y_size(), frame.grain_radius_size()});
  for (int g = 0; g < grains; ++g) {
    const double cx = frame.grain_x(g) * pixels_per_metre;
    const double cy = to_px_y(frame.grain_y(g));
    const double r = frame.grain_radius(g) * pixels_per_metre;
    image.fill_circle(cx, cy, std::max(r, 1.0), kSandOutline);
    if (r > 2) image.fill_circle(cx, cy, r - 1.0, kSand);
  }
  if (frame.h0() > 0) {
    const double y = to_px_y(frame.h0());
    for (int x = 0; x < width; x += 12) image.draw_line(x, y, x + 6, y, 1.0, kRuler);
  }
  return image;
}

io::RgbImage render_frame_with_axes(const wire::MonitorFrame& frame, int width) {
  const io::RgbImage picture = render_frame(frame, width);
  const double length = frame.domain_length() > 0 ? frame.domain_length() : 1.0;
  const double metres_per_px = length / picture.width();
  const double reference_time =
      frame.t_nondimensional() > 0 ? frame.t() / frame.t_nondimensional() : 0.0;
  const io::PictureAxes axes{
      length, metres_per_px * picture.height(), io::time_caption(frame.t(), reference_time), {}};
  const io::RgbImage framed = io::frame_picture(picture, axes);
  io::RgbImage out(even(framed.width()), even(framed.height()));
  for (int y = 0; y < framed.height(); ++y)
    for (int x = 0; x < framed.width(); ++x) out.set_pixel(x, y, framed.pixel(x, y));
  return out;
}

std::string format_seconds(double seconds) {
  char text[64];
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else if (seconds < 3600) {
    const int s = static_cast<int>(seconds);
    std::snprintf(text, sizeof text, "%d min %02d s", s / 60, s % 60);
  } else {
    const int m = static_cast<int>(seconds / 60);
    std::snprintf(text, sizeof text, "%d h %02d min", m / 60, m % 60);
  }
  return text;
}

}  // namespace cosim::client
