// The free-surface LBM as a FluidModel: builds the engine from a scene,
// converts its outputs to SI units, evaluates probes and writes fields.
#pragma once

#include <memory>
#include <vector>

#include "fluid_model.h"
#include "free_surface_lbm.h"

namespace cosim::fluid {

// Engine configuration of an LBM scene (lattice size, operator, walls, gravity).
LbmConfig lbm_config_from_scene(const scene::Scene& scene, const LatticeUnits& units);
// Initial fill fraction of every cell (x fastest, y up): the area of the cell
// covered by the scene's water boxes, clipped to 1.
std::vector<double> initial_fill_from_scene(const scene::Scene& scene, const LatticeUnits& units);

// Free-surface elevation above the bed of one column, in cells
// (column_height_function of free_surface_lbm.h).
double column_surface_height(const std::vector<double>& fill, const std::vector<CellType>& types,
                             int nx, int ny, int column);

std::unique_ptr<FluidModel> make_lbm_model(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
