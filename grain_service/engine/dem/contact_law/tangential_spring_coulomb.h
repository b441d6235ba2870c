// Tangential sub-model with a spring (Cundall-Strack): the elongation xi
// accumulated while in contact pulls back with -k_t*xi, plus a viscous
// -beta*v_t, capped by Coulomb at mu*N; on slip the spring keeps only what the
// cap allows. xi is per-contact history.
#pragma once

#include <cmath>

namespace cosim::grain::dem {

struct SpringCoulombTangential {
  double k_t = 0;   // N/m per m, > 0
  double beta = 0;  // N s/m per m

  // v_t: sliding velocity, cap: mu*N (>= 0), h: the sub-step (0 for the
  // forces at the start, which must not stretch the spring).
  double force(double v_t, double cap, double h, double& xi) const {
    xi += v_t * h;
    double tangential = -k_t * xi - beta * v_t;
    if (std::abs(tangential) > cap) {
      tangential = std::copysign(cap, tangential);
      xi = -tangential / k_t;
    }
    return tangential;
  }
};

}  // namespace cosim::grain::dem
