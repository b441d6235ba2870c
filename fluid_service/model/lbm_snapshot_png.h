// A PNG picture of the LBM: water, free surface, obstacles, grains as discs
// and the time, one block of pixels per cell, bed at the bottom, framed by
// axes in physical units with a scale bar (io/png_axes.h).
#pragma once

#include <string>
#include <vector>

#include "free_surface_lbm.h"
#include "units.h"

namespace cosim::fluid {

// `grains` in lattice units as the engine sees them; their radii are
// hydraulic_radius_factor times the grains' own, which the picture shows.
// False on I/O error.
bool write_lbm_snapshot_png(const LbmEngine& engine, const LatticeUnits& units,
                            const std::vector<GrainDisc>& grains, double hydraulic_radius_factor,
                            const std::string& path);

}  // namespace cosim::fluid
