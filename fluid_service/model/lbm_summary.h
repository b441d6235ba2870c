// The LBM's facts for summary.json: lattice, operator, units, speed, mass
// conservation and, with grains, the coupling's settings.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "free_surface_lbm.h"
#include "grain_coupling.h"
#include "units.h"

namespace cosim::fluid {

// initial_lattice_mass: the lattice mass once the grains were placed (the
// mass drift is counted from it); wall_seconds: the compute time so far.
std::vector<std::pair<std::string, std::string>> lbm_summary_facts(
    const LbmEngine& engine, const LatticeUnits& units, double initial_lattice_mass,
    double wall_seconds, const FluidGrainCoupling& grains);

}  // namespace cosim::fluid
