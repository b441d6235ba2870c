// LAMMPS's tsuji damping expressed as the DEM's damping ratio: pure and
// dependency-free, so that the scene validation and the engine judge a
// scene's alpha by one rule.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace cosim::grain::lammps {

// Tsuji's polynomial, as LAMMPS evaluates it for "damping tsuji": the dashpot
// is a(e)*sqrt(m_eff*k_n) for the "damp" value e.
inline double tsuji_coefficient(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

// The largest DEM damping ratio the tsuji model can express: a(0)/2.
inline double max_mappable_alpha() {
  return 0.5 * tsuji_coefficient(0.0);
}
// The smallest non-zero one: a(1)/2 (alpha = 0 maps to no dashpot).
inline double min_mappable_alpha() {
  return 0.5 * tsuji_coefficient(1.0);
}
inline bool alpha_mappable(double alpha) {
  return alpha == 0.0 || (alpha >= min_mappable_alpha() && alpha <= max_mappable_alpha());
}

// The "damp" value e with a(e) = 2*alpha (a decreases monotonically on [0, 1]
// from 1.2728 to 3e-4), so that LAMMPS's dashpot is the DEM's
// 2*alpha*sqrt(m_eff*k_n). Throws std::invalid_argument outside the range.
inline double tsuji_damp_for_alpha(double alpha) {
  const double target = 2.0 * alpha;
  if (!(target <= tsuji_coefficient(0.0)) || !(target >= tsuji_coefficient(1.0))) {
    throw std::invalid_argument("lammps: contact.alpha = " + std::to_string(alpha) +
                                " has no tsuji damping; the LAMMPS engine maps alpha in [" +
                                std::to_string(0.5 * tsuji_coefficient(1.0)) + ", " +
                                std::to_string(max_mappable_alpha()) + "] (or 0)");
  }
  double lo = 0.0, hi = 1.0;  // a(lo) >= target >= a(hi)
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_coefficient(mid) >= target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace cosim::grain::lammps
