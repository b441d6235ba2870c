#include "monitor_sample.h"

#include <algorithm>
#include <cmath>

namespace cosim::fluid {

void downsample_cells(const std::vector<double>& fill, const std::vector<uint8_t>& type_codes,
                      int nx, int ny, double dx, int stride, MonitorSample& out) {
  stride = std::max(stride, 1);
  out.nx = (nx + stride - 1) / stride;
  out.ny = (ny + stride - 1) / stride;
  out.dx = dx * stride;
  const size_t samples = static_cast<size_t>(out.nx) * static_cast<size_t>(out.ny);
  out.fill.assign(samples, 0);
  out.type.assign(samples, 0);
  constexpr uint8_t kInterface = 1, kFluid = 2, kObstacle = 3, kGrain = 4;
  for (int j = 0; j < out.ny; ++j) {
    for (int i = 0; i < out.nx; ++i) {
      double fill_sum = 0;
      int cells = 0, fluid = 0, gas = 0;
      bool obstacle = false, grain = false;
      for (int y = j * stride; y < std::min(ny, (j + 1) * stride); ++y) {
        for (int x = i * stride; x < std::min(nx, (i + 1) * stride); ++x) {
          const size_t k =
              static_cast<size_t>(y) * static_cast<size_t>(nx) + static_cast<size_t>(x);
          fill_sum += std::clamp(fill[k], 0.0, 1.0);
          ++cells;
          fluid += type_codes[k] == kFluid;
          gas += type_codes[k] == 0;
          obstacle = obstacle || type_codes[k] == kObstacle;
          grain = grain || type_codes[k] == kGrain;
        }
      }
      const size_t s =
          static_cast<size_t>(j) * static_cast<size_t>(out.nx) + static_cast<size_t>(i);
      out.fill[s] = static_cast<uint8_t>(std::lround(255.0 * fill_sum / cells));
      out.type[s] = grain            ? kGrain
                    : obstacle       ? kObstacle
                    : fluid == cells ? kFluid
                    : gas == cells   ? 0
                                     : kInterface;
    }
  }
}

void sample_lbm_fields(const LbmEngine& engine, const LatticeUnits& units, int stride,
                       MonitorSample& out) {
  const std::vector<CellType> types = engine.type_field();
  std::vector<uint8_t> codes(types.size());
  for (size_t k = 0; k < types.size(); ++k) codes[k] = static_cast<uint8_t>(types[k]);
  downsample_cells(engine.fill_field(), codes, units.nx, units.ny, units.dx, stride, out);
}

void sample_shallow_water_fields(const ShallowWater1D& solver, double domain_height, int stride,
                                 MonitorSample& out) {
  stride = std::max(stride, 1);
  const int n = solver.cells();
  const auto& h = solver.depth();
  out.nx = (n + stride - 1) / stride;
  out.dx = solver.dx() * stride;
  const double max_depth = *std::max_element(h.begin(), h.end());
  out.ny = std::max(1, static_cast<int>(std::ceil(std::max(domain_height, max_depth) / out.dx)));
  const size_t samples = static_cast<size_t>(out.nx) * static_cast<size_t>(out.ny);
  out.fill.assign(samples, 0);
  out.type.assign(samples, 0);
  for (int i = 0; i < out.nx; ++i) {
    double depth = 0;
    int cells = 0;
    for (int c = i * stride; c < std::min(n, (i + 1) * stride); ++c, ++cells) depth += h[c];
    depth /= std::max(cells, 1);
    for (int j = 0; j < out.ny; ++j) {
      const double fill = std::clamp(depth / out.dx - j, 0.0, 1.0);
      const size_t s =
          static_cast<size_t>(j) * static_cast<size_t>(out.nx) + static_cast<size_t>(i);
      out.fill[s] = static_cast<uint8_t>(std::lround(255.0 * fill));
      out.type[s] = fill >= 1.0 ? 2 : fill > 0.0 ? 1 : 0;  // fluid, interface, gas
    }
  }
}

}  // namespace cosim::fluid
