#include "io/png_axes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "io/png_text.h"

namespace cosim::io {
namespace {

constexpr Rgb kInk{20, 20, 20};
constexpr Rgb kPaper{255, 255, 255};

struct LengthUnit {
  const char* name;
  double per_metre;
};

// Millimetres for pictures under 5 cm, centimetres under 2 m, else metres:
// tick numbers then stay between about 0.1 and 1000.
LengthUnit unit_for(double extent_m) {
  if (extent_m < 0.05) return {"mm", 1000.0};
  if (extent_m < 2.0) return {"cm", 100.0};
  return {"m", 1.0};
}

// The smallest of 1, 2, 5 times a power of ten at or above `raw`.
double round_step_up(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw * (1 - 1e-9)) return m * power;
  }
  return 10.0 * power;
}

// The largest of 1, 2, 5 times a power of ten at or below `raw`.
double round_down(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {5.0, 2.0, 1.0}) {
    if (m * power <= raw * (1 + 1e-9)) return m * power;
  }
  return power;
}

std::string number(double value, double step) {
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 6);
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::vector<double> ticks(double extent, double step) {
  std::vector<double> values;
  for (int k = 0; k * step <= extent * (1 + 1e-9); ++k) values.push_back(k * step);
  return values;
}

struct Layout {
  int scale = 1;
  LengthUnit unit{};
  double x_step = 0, y_step = 0;
  int left = 0, top = 0, right = 0, bottom = 0;
};

Layout lay_out(const RgbImage& picture, const PictureAxes& axes) {
  if (!(axes.width_m > 0) || !(axes.height_m > 0))
    throw std::invalid_argument("frame_picture: the picture's extents must be positive");
  if (axes.colour_bar &&
      !(std::isfinite(axes.colour_bar->low) && std::isfinite(axes.colour_bar->high) &&
        axes.colour_bar->low < axes.colour_bar->high))
    throw std::invalid_argument("frame_picture: a colour bar needs finite low < high");
  Layout l;
  l.scale = picture.width() >= 800 ? 2 : 1;
  const int s = l.scale;
  l.unit = unit_for(std::max(axes.width_m, axes.height_m));
  const double width_u = axes.width_m * l.unit.per_metre;
  const double height_u = axes.height_m * l.unit.per_metre;
  // About one tick per 60 px (text scale 1) across; the same step up the
  // side when it gives at least three intervals there.
  const int across = std::clamp(picture.width() / (60 * s), 2, 20);
  l.x_step = round_step_up(width_u / across);
  l.y_step = height_u / l.x_step >= 3
                 ? l.x_step
                 : round_step_up(height_u / std::clamp(picture.height() / (25 * s), 2, 8));
  int label_width = 0;
  for (const double v : ticks(height_u, l.y_step))
    label_width = std::max(label_width, text_width(number(v, l.y_step), s));
  const int tick = 4 * s, gap = 3 * s, line = kGlyphCapHeight * s;
  l.left = 4 * s + line + 5 * s + label_width + gap + tick;
  l.top = 4 * s + line + 5 * s + line + 6 * s;
  l.bottom = tick + gap + line + 6 * s + line + 6 * s;
  const std::string last = number(ticks(width_u, l.x_step).back(), l.x_step);
  l.right = std::max(8 * s, text_width(last, s) / 2 + 2 * s);
  return l;
}

// "label  low [ramp] high" on the caption's second line, ending at right_x.
void draw_colour_bar(RgbImage& out, const ColourBar& bar, int right_x, int y, int s) {
  const int line = kGlyphCapHeight * s, ramp = 90 * s, gap = 4 * s;
  const double step = round_down((bar.high - bar.low) / 10);
  const std::string low = number(bar.low, step), high = number(bar.high, step);
  const int ramp_x = right_x - text_width(high, s) - gap - ramp;
  for (int x = 0; x < ramp; ++x) {
    const double t = (x + 0.5) / ramp;
    out.fill_rect(ramp_x + x, y, ramp_x + x + 1, y + line, viridis(t));
  }
  draw_text(out, ramp_x + ramp + gap, y, high, s, kInk);
  const int low_x = ramp_x - gap - text_width(low, s);
  draw_text(out, low_x, y, low, s, kInk);
  draw_text(out, low_x - 2 * gap - text_width(bar.label, s), y, bar.label, s, kInk);
}

}  // namespace

PictureOrigin framed_picture_origin(const RgbImage& picture, const PictureAxes& axes) {
  const Layout l = lay_out(picture, axes);
  return {l.left, l.top};
}

RgbImage frame_picture(const RgbImage& picture, const PictureAxes& axes) {
  const Layout l = lay_out(picture, axes);
  const int s = l.scale, w = picture.width(), h = picture.height();
  const int tick = 4 * s, gap = 3 * s, line = kGlyphCapHeight * s;
  RgbImage out(l.left + w + l.right, l.top + h + l.bottom, kPaper);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.set_pixel(l.left + x, l.top + y, picture.pixel(x, y));
  // The frame just outside the picture, so that no picture pixel is covered.
  out.fill_rect(l.left - 1, l.top - 1, l.left + w + 1, l.top, kInk);
  out.fill_rect(l.left - 1, l.top + h, l.left + w + 1, l.top + h + 1, kInk);
  out.fill_rect(l.left - 1, l.top - 1, l.left, l.top + h + 1, kInk);
  out.fill_rect(l.left + w, l.top - 1, l.left + w + 1, l.top + h + 1, kInk);

  const double width_u = axes.width_m * l.unit.per_metre;
  const double height_u = axes.height_m * l.unit.per_metre;
  const int tick_width = s;
  for (const double v : ticks(width_u, l.x_step)) {
    const int x = l.left + static_cast<int>(std::lround(v / width_u * w));
    out.fill_rect(x - tick_width / 2, l.top + h, x - tick_width / 2 + tick_width, l.top + h + tick,
                  kInk);
    const std::string label = number(v, l.x_step);
    draw_text(out, x - text_width(label, s) / 2, l.top + h + tick + gap, label, s, kInk);
  }
  for (const double v : ticks(height_u, l.y_step)) {
    const int y = l.top + h - static_cast<int>(std::lround(v / height_u * h));
    out.fill_rect(l.left - tick, y - tick_width / 2, l.left, y - tick_width / 2 + tick_width, kInk);
    const std::string label = number(v, l.y_step);
    draw_text(out, l.left - tick - gap - text_width(label, s), y - line / 2, label, s, kInk);
  }
  const std::string x_title = std::string("x (") + l.unit.name + ")";
  const std::string y_title = std::string("y (") + l.unit.name + ")";
  // At the left end, like the caption, so that a crop keeps it.
  draw_text(out, l.left, l.top + h + tick + gap + line + 6 * s, x_title, s, kInk);
  draw_text_upwards(out, 4 * s, l.top + (h + text_width(y_title, s)) / 2, y_title, s, kInk);

  draw_text(out, l.left, 4 * s, axes.caption, s, kInk);
  // The scale bar on the second line: a round length near a tenth of the
  // width, at most a third of it.
  const double metres_per_px_x = axes.width_m / w, metres_per_px_y = axes.height_m / h;
  if (std::abs(metres_per_px_x - metres_per_px_y) <= 0.01 * metres_per_px_x) {
    const double length_u = round_down(std::min(width_u / 10 * 1.5, width_u / 3));
    const int bar = static_cast<int>(std::lround(length_u / width_u * w));
    const int y = 4 * s + line + 5 * s;
    out.fill_rect(l.left, y + 2 * s, l.left + bar, y + 5 * s, kInk);
    out.fill_rect(l.left, y, l.left + s, y + line, kInk);
    out.fill_rect(l.left + bar - s, y, l.left + bar, y + line, kInk);
    draw_text(out, l.left + bar + 4 * s, y, number(length_u, length_u) + " " + l.unit.name, s,
              kInk);
  }
  if (axes.colour_bar) draw_colour_bar(out, *axes.colour_bar, l.left + w, 4 * s + line + 5 * s, s);
  return out;
}

std::string time_caption(double t_seconds, double reference_time) {
  char text[96];
  // Short runs last milliseconds: keep three significant digits below 1 s.
  const int decimals = std::abs(t_seconds) < 1 ? 4 : 3;
  if (reference_time > 0) {
    std::snprintf(text, sizeof text, "t = %.*f s   T = %.3f", decimals, t_seconds,
                  t_seconds / reference_time);
  } else {
    std::snprintf(text, sizeof text, "t = %.*f s", decimals, t_seconds);
  }
  return text;
}

}  // namespace cosim::io
