// Tangential sub-model without a spring: a viscous force -beta*v_t, capped by
// Coulomb at mu*N (regularised Coulomb: it goes to zero with the sliding
// speed instead of flipping sign).
#pragma once

#include <algorithm>
#include <cmath>

namespace cosim::grain::dem {

struct ViscousCoulombTangential {
  double beta = 0;  // N s/m per m

  // v_t: sliding velocity, cap: mu*N (>= 0). Returns the tangential force along t.
  double force(double v_t, double cap) const {
    return -std::copysign(std::min(beta * std::abs(v_t), cap), v_t);
  }
};

}  // namespace cosim::grain::dem
