#include "io/png_image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"

namespace cosim::io {

RgbImage::RgbImage(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("RgbImage: size must be positive");
  data_.resize(3 * static_cast<size_t>(width) * static_cast<size_t>(height));
  fill(background);
}

Rgb RgbImage::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    throw std::out_of_range("RgbImage::pixel outside the image");
  const size_t i =
      3 * (static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x));
  return {data_[i], data_[i + 1], data_[i + 2]};
}

void RgbImage::fill(Rgb colour) {
  for (size_t i = 0; i < data_.size(); i += 3) {
    data_[i] = colour.r;
    data_[i + 1] = colour.g;
    data_[i + 2] = colour.b;
  }
}

void RgbImage::set_pixel(int x, int y, Rgb colour) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const size_t i =
      3 * (static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x));
  data_[i] = colour.r;
  data_[i + 1] = colour.g;
  data_[i + 2] = colour.b;
}

void RgbImage::fill_rect(int x0, int y0, int x1, int y1, Rgb colour) {
  const int left = std::max(0, std::min(x0, x1));
  const int right = std::min(width_, std::max(x0, x1));
  const int top = std::max(0, std::min(y0, y1));
  const int bottom = std::min(height_, std::max(y0, y1));
  for (int y = top; y < bottom; ++y)
    for (int x = left; x < right; ++x) set_pixel(x, y, colour);
}

namespace {
// Pixel index range whose centres (i + 0.5) can lie in [low, high], clipped.
void pixel_range(double low, double high, int size, int& first, int& last) {
  first = std::max(0, static_cast<int>(std::floor(low - 0.5)));
  last = std::min(size - 1, static_cast<int>(std::ceil(high - 0.5)));
}
}  // namespace

void RgbImage::fill_circle(double cx, double cy, double radius, Rgb colour) {
  if (!(radius > 0)) return;
  int x_first, x_last, y_first, y_last;
  pixel_range(cx - radius, cx + radius, width_, x_first, x_last);
  pixel_range(cy - radius, cy + radius, height_, y_first, y_last);
  const double r2 = radius * radius;
  for (int y = y_first; y <= y_last; ++y) {
    const double dy = y + 0.5 - cy;
    for (int x = x_first; x <= x_last; ++x) {
      const double dx = x + 0.5 - cx;
      if (dx * dx + dy * dy <= r2) set_pixel(x, y, colour);
    }
  }
}

void RgbImage::draw_line(double x0, double y0, double x1, double y1, double width, Rgb colour) {
  const double half = 0.5 * std::max(width, 1.0);
  int x_first, x_last, y_first, y_last;
  pixel_range(std::min(x0, x1) - half, std::max(x0, x1) + half, width_, x_first, x_last);
  pixel_range(std::min(y0, y1) - half, std::max(y0, y1) + half, height_, y_first, y_last);
  const double ex = x1 - x0, ey = y1 - y0;
  const double length2 = ex * ex + ey * ey;
  // A pixel is on the line when its centre is within half the width of the
  // segment (a capsule), which gives round ends and joins.
  for (int y = y_first; y <= y_last; ++y) {
    for (int x = x_first; x <= x_last; ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double s = length2 > 0 ? std::clamp((px * ex + py * ey) / length2, 0.0, 1.0) : 0.0;
      const double dx = px - s * ex, dy = py - s * ey;
      if (dx * dx + dy * dy <= half * half) set_pixel(x, y, colour);
    }
  }
}

bool RgbImage::write_png(const std::string& path, std::string* error) const {
  // libpng's simplified API reports errors through the png_image struct
  // instead of longjmp, which does not mix with C++ objects.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width_);
  image.height = static_cast<png_uint_32>(height_);
  image.format = PNG_FORMAT_RGB;
  const png_int_32 row_stride = 3 * width_;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, data_.data(), row_stride, nullptr)) {
    if (error) *error = std::string("PNG encoding of ") + path + " failed: " + image.message;
    png_image_free(&image);
    return false;
  }
  std::string encoded(size, '\0');
  if (!png_image_write_to_memory(&image, encoded.data(), &size, 0, data_.data(), row_stride,
                                 nullptr)) {
    if (error) *error = std::string("PNG encoding of ") + path + " failed: " + image.message;
    png_image_free(&image);
    return false;
  }
  encoded.resize(size);
  return write_file_atomic(path, encoded, error);
}

Rgb viridis(double t) {
  // matplotlib viridis at t = k/8, k = 0..8.
  static constexpr Rgb kAnchors[9] = {{0x44, 0x01, 0x54}, {0x47, 0x2d, 0x7b}, {0x3b, 0x52, 0x8b},
                                      {0x2c, 0x72, 0x8e}, {0x21, 0x91, 0x8c}, {0x28, 0xae, 0x80},
                                      {0x5e, 0xc9, 0x62}, {0xad, 0xdc, 0x30}, {0xfd, 0xe7, 0x25}};
  if (!(t > 0)) return kAnchors[0];
  if (t >= 1) return kAnchors[8];
  const double position = t * 8.0;
  const int k = std::min(7, static_cast<int>(position));
  const double f = position - k;
  const Rgb a = kAnchors[k], b = kAnchors[k + 1];
  const auto mix = [f](uint8_t lo, uint8_t hi) {
    return static_cast<uint8_t>(std::lround(lo + f * (hi - lo)));
  };
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

Rgb viridis(double value, double low, double high) {
  if (!(high > low)) return viridis(0.0);
  return viridis((value - low) / (high - low));
}

}  // namespace cosim::io
