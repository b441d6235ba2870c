// Atmospheric reconstruction (Koerner et al. 2005): the distribution that
// would arrive at an interface cell from a gas neighbour is rebuilt as
// feq_i + feq_opp - f_opp at the surface pressure.
#pragma once

#include <algorithm>

#include "lattice/d2q9.h"

namespace cosim::fluid {

struct AtmosphereParameters {
  double density = 1.0;  // rho_A at a flat, full top row
  double gravity = 0;    // lattice units, points -y
};

// The shifted distribution i arriving at an interface cell of fill eps,
// velocity (ux, uy) and vertical normal component normal_y, which sends
// f_out (shifted) back along the link.
inline double atmospheric(const AtmosphereParameters& atmosphere, int i, double ux, double uy,
                          double eps, double normal_y, double f_out) {
  using namespace d2q9;
  // The atmospheric pressure holds at the surface. The rebuilt distribution
  // imposes its density half-way along the link, half a cell above the
  // centre, while the surface sits at eps - 1/2 above the centre along the
  // normal: the link point lies (1 - eps) n_y above the surface and sees
  // rho_A (1 - 3 g (1 - eps) n_y) (hydrostatics, c_s^2 = 1/3). Without this
  // the imposed pressure jumps by 3 g each time the surface crosses a cell,
  // which for small waves is as large as the wave's own pressure signal
  // and damps it; a full top row (eps = 1) imposes rho_A exactly.
  const double rho_a =
      atmosphere.density *
      (1.0 - 3.0 * atmosphere.gravity * (1.0 - std::clamp(eps, 0.0, 1.0)) * normal_y);
  const int o = kOpposite[i];
  return (equilibrium(i, rho_a, ux, uy) - kWeight[i]) +
         (equilibrium(o, rho_a, ux, uy) - kWeight[o]) - f_out;
}

}  // namespace cosim::fluid
