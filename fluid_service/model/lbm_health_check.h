// The runtime instability detector of the LBM. The peak speed comes with
// every step (a NaN shows as inf); a full scan of the lattice runs when it
// trips and every runtime_scan_interval steps of the guard's table, since a
// negative density shows in no speed.
#pragma once

#include <string>

#include "free_surface_lbm.h"
#include "scene.pb.h"
#include "units.h"

namespace cosim::fluid {

// After a step: throws RunFailure naming the step, the cell and the quantity
// if the fluid is unhealthy (speed above the guard's runtime Mach limit,
// density not positive, anything not finite), ending with `fix`.
void check_lbm_health(const LbmEngine& engine, const LatticeUnits& units, const std::string& fix);

// What to change when the scene's fluid goes unstable: a scene already on
// TRT with the Smagorinsky model is told its constant and its Mach number,
// the levers that are left.
std::string instability_fix(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
