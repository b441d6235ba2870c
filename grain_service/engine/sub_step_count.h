// How many engine sub-steps a coupling step takes, for either grain engine:
// the scene adapter, the grain service and the stability guard all call this.
#pragma once

#include <algorithm>
#include <cmath>

namespace cosim::grain {

// Dry scenes have no fluid step to follow: the grain service advances in
// frames of this many sub-steps (unless coupling.substeps says otherwise).
inline constexpr int kDryFrameSubsteps = 100;

// fixed_substeps (coupling.substeps) if positive, else enough sub-steps of at
// most `step` seconds to cover coupling_dt (1 without a step).
inline int substep_count(double coupling_dt, double step, int fixed_substeps) {
  if (fixed_substeps > 0) return fixed_substeps;
  if (!(step > 0)) return 1;
  return std::max(1, static_cast<int>(std::ceil(coupling_dt / step * (1.0 - 1e-12))));
}

}  // namespace cosim::grain
