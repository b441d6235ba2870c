#include "lbm_snapshot_png.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "io/png_image.h"

namespace cosim::fluid {

bool write_lbm_snapshot_png(const LbmEngine& engine, const LatticeUnits& units,
                            const std::string& path) {
  const int nx = units.nx, ny = units.ny;
  // At least 1 pixel per cell, and at most about 1600 pixels across.
  const int scale = std::clamp(1600 / std::max(nx, 1), 1, 8);
  io::RgbImage image(nx * scale, ny * scale, {236, 242, 248});
  const std::vector<double> fill = engine.fill_field();
  const std::vector<CellType> types = engine.type_field();
  const io::Rgb water{38, 104, 178};
  const io::Rgb sky{236, 242, 248};
  const io::Rgb surface{10, 40, 90};
  const io::Rgb obstacle{110, 110, 110};
  const io::Rgb grain{150, 105, 60};
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t k = static_cast<size_t>(y) * nx + x;
      io::Rgb colour = sky;
      switch (types[k]) {
        case CellType::kFluid:
          colour = water;
          break;
        case CellType::kInterface: {
          // Blend towards the water colour by the fill fraction, over a dark
          // outline so that the free surface reads as a line.
          const double t = std::clamp(fill[k], 0.0, 1.0);
          auto mix = [t](uint8_t a, uint8_t b) {
            return static_cast<uint8_t>(std::lround(a + t * (b - a)));
          };
          colour = {mix(surface.r, water.r), mix(surface.g, water.g), mix(surface.b, water.b)};
          break;
        }
        case CellType::kObstacle:
          colour = obstacle;
          break;
        case CellType::kGrain:
          colour = grain;
          break;
        default:
          break;
      }
      const int py = (ny - 1 - y) * scale;
      image.fill_rect(x * scale, py, (x + 1) * scale, py + scale, colour);
    }
  }
  return image.write_png(path);
}

}  // namespace cosim::fluid
