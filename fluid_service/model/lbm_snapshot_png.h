// A PNG picture of the LBM: water, free surface, obstacles and grains, one
// block of pixels per cell, bed at the bottom.
#pragma once

#include <string>

#include "free_surface_lbm.h"
#include "units.h"

namespace cosim::fluid {

// False on I/O error.
bool write_lbm_snapshot_png(const LbmEngine& engine, const LatticeUnits& units,
                            const std::string& path);

}  // namespace cosim::fluid
