#include "slab_plan_from_scene.h"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "scene_setup.h"

namespace cosim::fluid {

decomposition::SlabPlan slab_plan_from_scene(const scene::Scene& scene, int ranks,
                                             double bytes_per_cell) {
  if (!scene.has_fluid() || scene.fluid().model() == scene::SHALLOW_WATER)
    throw std::invalid_argument("only a lattice Boltzmann fluid is decomposed over ranks");
  const LatticeUnits units = fluid_units_from_scene(scene);
  const LbmConfig config = lbm_config_from_scene(scene, units);
  const std::vector<double> fill = initial_fill_from_scene(scene, units);
  std::vector<int64_t> liquid(static_cast<size_t>(units.nx), 0);
  for (int y = 0; y < units.ny; ++y)
    for (int x = 0; x < units.nx; ++x)
      if (fill[static_cast<size_t>(y) * units.nx + x] > 0) ++liquid[static_cast<size_t>(x)];
  const int real_bytes = lbm_precision_from_scene(scene) == StoragePrecision::kFloat ? 4 : 8;
  return decomposition::plan_slabs(liquid, units.ny, ranks, config.left == BoundaryKind::kPeriodic,
                                   bytes_per_cell, real_bytes);
}

}  // namespace cosim::fluid
