// The scene's probes on the LBM, in SI units, and its surface profile.
#pragma once

#include <utility>
#include <vector>

#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "scene.pb.h"
#include "units.h"

namespace cosim::fluid {

// Free-surface elevation above the bed of one column, in cells
// (column_height_function of free_surface_lbm.h).
double column_surface_height(const std::vector<double>& fill, const std::vector<CellType>& types,
                             int nx, int ny, int column);

// FluidModel::evaluate_probes for the LBM: FRONT_POSITION (right edge of the
// furthest bottom cell at least half full; <name>_Z over reference_length),
// WATER_DEPTH (<name>_H over h0), TOTAL_MASS, MAX_VELOCITY (<name>_mach).
void evaluate_lbm_probes(const LbmEngine& engine, const LatticeUnits& units,
                         const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                         std::vector<ProbeColumn>& out);

// (x, h) in metres of every column's centre and surface elevation.
std::vector<std::pair<double, double>> lbm_surface_profile(const LbmEngine& engine,
                                                           const LatticeUnits& units);

}  // namespace cosim::fluid
