#include "fluid_model.h"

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

std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene, const LatticeUnits& units) {
  if (scene.fluid().model() == scene::SHALLOW_WATER) return make_shallow_water_model(scene, units);
  return make_lbm_model(scene, units);
}

}  // namespace cosim::fluid
