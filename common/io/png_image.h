// An RGB8 raster for snapshots, with a few filled primitives, written as PNG
// through libpng (atomically), and a perceptual colour map.
//
// Pixel (0, 0) is the top-left corner; x grows right, y grows down. Drawing
// outside the raster is clipped, never an error. Shape coordinates are in
// pixels, with pixel (i, j) covering [i, i+1) x [j, j+1); a pixel is painted
// when its centre lies inside the shape.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cosim::io {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class RgbImage {
 public:
  // Throws std::invalid_argument unless both sizes are positive.
  RgbImage(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const;                              // throws std::out_of_range outside
  const std::vector<uint8_t>& data() const { return data_; }  // row-major RGB

  void fill(Rgb colour);
  void set_pixel(int x, int y, Rgb colour);  // clipped
  // Pixels x0 <= x < x1, y0 <= y < y1 (corners in any order).
  void fill_rect(int x0, int y0, int x1, int y1, Rgb colour);
  void fill_circle(double cx, double cy, double radius, Rgb colour);
  // A segment of the given width (pixels) with round ends.
  void draw_line(double x0, double y0, double x1, double y1, double width, Rgb colour);

  bool write_png(const std::string& path, std::string* error = nullptr) const;

 private:
  int width_, height_;
  std::vector<uint8_t> data_;
};

// Viridis-like perceptual ramp: piecewise-linear through nine anchor colours
// of matplotlib's viridis (van der Walt & Smith, 2015) at t = 0, 1/8, ..., 1.
// t is clamped to [0, 1]; NaN maps to the low end.
Rgb viridis(double t);
// value mapped linearly from [low, high] onto viridis.
Rgb viridis(double value, double low, double high);

}  // namespace cosim::io
