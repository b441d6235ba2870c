// Rolling sub-model, constant torque (Ai, Chen, Rotter & Ooi 2011, model A):
// M = -mu_r*R*N*sign(omega_rel), regularised: |M| is capped at
// I_r*|omega_rel|/(8h), the torque that would stop the pair's relative
// rotation in eight sub-steps (1/I_r = 1/I_i + 1/I_j), so that M goes to zero
// linearly below omega_c = 8*h*mu_r*R*N/I_r instead of flipping sign every
// step. h -> 0 recovers the sign function.
#pragma once

#include <algorithm>
#include <cmath>

namespace cosim::grain::dem {

struct ConstantRollingResistance {
  static constexpr double kStopSteps = 8.0;

  // limit: mu_r*R*max(N, 0); inverse_inertia: 1/I_r (0 when neither body
  // rotates). Returns the torque on the first body.
  static double torque(double limit, double omega_rel, double inverse_inertia, double h) {
    if (omega_rel == 0.0) return 0.0;
    double magnitude = limit;
    if (h > 0 && inverse_inertia > 0) {
      magnitude = std::min(limit, std::abs(omega_rel) / (kStopSteps * h * inverse_inertia));
    }
    return -std::copysign(magnitude, omega_rel);
  }
};

}  // namespace cosim::grain::dem
