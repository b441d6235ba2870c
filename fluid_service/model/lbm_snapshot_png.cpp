#include "lbm_snapshot_png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/png_axes.h"
#include "io/png_image.h"

namespace cosim::fluid {

bool write_lbm_snapshot_png(const LbmEngine& engine, const LatticeUnits& units,
                            const std::vector<GrainDisc>& grains, double hydraulic_radius_factor,
                            const std::string& path) {
  const int nx = units.nx, ny = units.ny;
  // At least 1 pixel per cell, and at most about 1600 pixels across.
  const int scale = std::clamp(1600 / std::max(nx, 1), 1, 8);
  const io::Rgb sky{236, 242, 248};
  io::RgbImage image(nx * scale, ny * scale, sky);
  const std::vector<double> fill = engine.fill_field();
  const std::vector<CellType> types = engine.type_field();
  const io::Rgb water{38, 104, 178};
  const io::Rgb surface{10, 40, 90};
  const io::Rgb obstacle{110, 110, 110};
  const io::Rgb sand{214, 166, 92};
  const io::Rgb sand_outline{110, 72, 30};
  auto mix = [](io::Rgb a, io::Rgb b, double t) {
    auto channel = [t](uint8_t x, uint8_t y) {
      return static_cast<uint8_t>(std::lround(x + t * (static_cast<double>(y) - x)));
    };
    return io::Rgb{channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
  };
  for (int x = 0; x < nx; ++x) {
    // Top down, so that a grain cell knows whether water lies over it: the
    // discs drawn afterwards show the grains, and the cells the fluid marks
    // as grain show what surrounds them rather than a texture of cells.
    bool under_water = false;
    for (int y = ny - 1; y >= 0; --y) {
      const size_t k = static_cast<size_t>(y) * static_cast<size_t>(nx) + static_cast<size_t>(x);
      io::Rgb colour = sky;
      switch (types[k]) {
        case CellType::kFluid:
          colour = water;
          under_water = true;
          break;
        case CellType::kInterface:
          // Blend towards the water colour by the fill fraction, over a dark
          // outline so that the free surface reads as a line.
          colour = mix(surface, water, std::clamp(fill[k], 0.0, 1.0));
          under_water = fill[k] > 0;
          break;
        case CellType::kObstacle:
          colour = obstacle;
          break;
        case CellType::kGrain:
          colour = under_water ? water : sky;
          break;
        default:
          under_water = false;
          break;
      }
      const int py = (ny - 1 - y) * scale;
      image.fill_rect(x * scale, py, (x + 1) * scale, py + scale, colour);
    }
  }
  const double radius_factor = hydraulic_radius_factor > 0 ? hydraulic_radius_factor : 1.0;
  for (const GrainDisc& grain : grains) {
    const double cx = grain.x * scale, cy = (ny - grain.y) * scale;
    const double r = grain.radius / radius_factor * scale;
    image.fill_circle(cx, cy, std::max(r, 1.0), sand_outline);
    if (r > 2) image.fill_circle(cx, cy, r - 1.0, sand);
  }
  const double t = static_cast<double>(engine.step_count()) * units.dt;
  const double reference_time =
      units.h0 > 0 && units.gravity > 0 ? std::sqrt(units.h0 / units.gravity) : 0.0;
  const io::PictureAxes axes{
      units.metres(nx), units.metres(ny), io::time_caption(t, reference_time), {}};
  return io::frame_picture(image, axes).write_png(path);
}

}  // namespace cosim::fluid
