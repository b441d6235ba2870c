// The SI adaptation of the fluid: from a validated scene to the values the
// engines take (lattice units, the LBM's configuration and initial fill, the
// shallow-water solver's cells, walls and depth) and to the grain coupling's
// settings.
#pragma once

#include <vector>

#include "free_surface_lbm.h"
#include "grain_coupling.h"
#include "scene.pb.h"
#include "scene_loader.h"
#include "shallow_water.h"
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

// The shallow-water solver of a SHALLOW_WATER scene: fluid.shallow_water_cells
// cells over domain.length, walls from domain.left/right (std::invalid_argument
// for a VELOCITY_INLET), the water boxes' tops as the initial depth, at rest.
ShallowWater1D shallow_water_from_scene(const scene::Scene& scene);
// fluid.h0 if set, else the deepest initial water (std::invalid_argument if dry).
double shallow_water_h0(const scene::Scene& scene, const ShallowWater1D& solver);
// The speed the fixed step assumes: fluid.resolution.peak_velocity if given,
// else 2 sqrt(g h0), the dry-bed front speed.
double shallow_water_peak_speed(const scene::Scene& scene, double gravity, double h0);

}  // namespace cosim::fluid
