#include "fluid_model.h"

#include <stdexcept>

#include "lbm_model.h"
#if __has_include("shallow_water_model.h")
#include "shallow_water_model.h"
#define COSIM_HAVE_SHALLOW_WATER 1
#endif

namespace cosim::fluid {

std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene, const LatticeUnits& units) {
  if (scene.fluid().model() == scene::SHALLOW_WATER) {
#ifdef COSIM_HAVE_SHALLOW_WATER
    return make_shallow_water_model(scene, units);
#else
    throw std::runtime_error("fluid.model SHALLOW_WATER: the shallow-water model is not built");
#endif
  }
  return make_lbm_model(scene, units);
}

}  // namespace cosim::fluid
