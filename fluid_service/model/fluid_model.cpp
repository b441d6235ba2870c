#include "fluid_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lbm_model.h"
#include "shallow_water_model.h"

namespace cosim::fluid {

void FluidModel::set_grain_coupling(const GrainCoupling& /*coupling*/) {
  throw std::logic_error(description() + " cannot carry grains");
}
void FluidModel::set_bodies(const std::vector<SolidBody>& /*bodies*/) {
  throw std::logic_error(description() + " cannot carry grains");
}
void FluidModel::body_loads(std::vector<BodyLoad>& out) const {
  out.clear();
}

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

std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene, const LatticeUnits& units) {
  if (scene.fluid().model() == scene::SHALLOW_WATER) return make_shallow_water_model(scene, units);
  return make_lbm_model(scene, units);
}

}  // namespace cosim::fluid
