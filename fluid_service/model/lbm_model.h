// The free-surface LBM as a FluidModel: the engine built from a scene
// (scene_setup.h), coupled to grains (grain_coupling.h), with its probes,
// outputs, monitor samples, summary facts, runtime detector and checkpoints,
// one file each.
#pragma once

#include <memory>

#include "fluid_model.h"

namespace cosim::fluid {

std::unique_ptr<FluidModel> make_lbm_model(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
