// The SI adaptation of the fluid: from a validated scene to the values the
// engines take (lattice units, the LBM's configuration, its initial fill)
// and to the grain coupling's settings.
#pragma once

#include <vector>

#include "free_surface_lbm.h"
#include "grain_coupling.h"
#include "scene.pb.h"
#include "scene_loader.h"
#include "units.h"

namespace cosim::fluid {

// The units the fluid models run on: the LBM lattice of an LBM scene (none
// for shallow water), with the scene's gravity, h0 and fluid density.
LatticeUnits fluid_units_from_scene(const scene::Scene& scene);

// The coupling of a scene with grains: kappa as the stability guard derives
// it (given, or hydraulic_radius.h's default), the buoyancy correction (on
// unless switched off) and the force averaging (all but HOLD).
GrainCoupling grain_coupling_from_scene(const LoadedScene& loaded);

// Engine configuration of an LBM scene (lattice size, operator, walls, gravity).
LbmConfig lbm_config_from_scene(const scene::Scene& scene, const LatticeUnits& units);
StoragePrecision lbm_precision_from_scene(const scene::Scene& scene);
// Initial fill fraction of every cell (x fastest, y up): the area of the cell
// covered by the scene's water boxes, clipped to 1.
std::vector<double> initial_fill_from_scene(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
