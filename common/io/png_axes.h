// Axes around a picture of a 2D domain, for snapshots a reader can measure:
// x and y in mm, cm or m with ticks and numbers, axis titles, a caption line
// (the time stamp) and a scale bar, drawn with the bitmap font of png_text.h.
// The caption, the scale bar and the x axis title sit at the left, so that a
// figure that keeps only the left part of a snapshot keeps them too.
#pragma once

#include <optional>
#include <string>

#include "io/png_image.h"

namespace cosim::io {

// What the picture's colours mean, when they map a quantity through viridis
// (png_image.h): a ramp from `low` to `high` with its label and unit.
struct ColourBar {
  std::string label;  // e.g. "|u| (m/s)"
  double low = 0, high = 1;
};

struct PictureAxes {
  // The picture spans [0, width_m] x [0, height_m], y up, with its bottom
  // row at y = 0.
  double width_m = 0;
  double height_m = 0;
  std::string caption;                  // printed above the picture, e.g. the time
  std::optional<ColourBar> colour_bar;  // drawn above the picture's right end
};

// The picture inside a white frame with the axes. The scale bar is drawn
// only when both axes have the same metres per pixel (1 % tolerance).
// Throws std::invalid_argument unless both extents are positive, and unless
// a colour bar's range is finite with low < high.
RgbImage frame_picture(const RgbImage& picture, const PictureAxes& axes);

// Where frame_picture puts the picture: its top-left pixel in the framed
// image (the same for any picture of that size and those axes).
struct PictureOrigin {
  int x = 0, y = 0;
};
PictureOrigin framed_picture_origin(const RgbImage& picture, const PictureAxes& axes);

// "t = 0.2500 s   T = 1.230", T = t / reference_time; without T when
// reference_time <= 0 (no water depth to scale by).
std::string time_caption(double t_seconds, double reference_time);

}  // namespace cosim::io
