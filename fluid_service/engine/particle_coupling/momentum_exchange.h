// Momentum exchange on grain links (Wen et al. 2014): the link hands the
// grain (c_o - u_w) f_o - (c_i - u_w) f_i, Ladd's momentum exchange plus a
// correction that makes the force Galilean invariant. Stored values are
// deviations from the rest weights, which removes the uniform atmospheric
// pressure rho_A c_s^2 (its link sum vanishes around a closed body anyway):
// a grain cut by the free surface then feels gauge pressure.
#pragma once

#include <cstdint>

#include "lattice/d2q9.h"
#include "particle_coupling/grain_coupling.h"

namespace cosim::fluid {

// One link closed by a grain: the momentum it gave the grain this step, and
// the torque about the grain's centre.
struct GrainLinkLoad {
  int32_t grain;
  double fx, fy, torque;
};

// Link i arriving at the cell with f_in, having left it with f_out; wall is
// the wall point with its velocity (grain_link, link_closure.h).
[[gnu::always_inline]] inline GrainLinkLoad link_momentum(int32_t grain, int i, double f_out,
                                                          double f_in, const SurfacePoint& wall) {
  using namespace d2q9;
  const double fx = -kCx[i] * (f_out + f_in) - wall.ux * (f_out - f_in);
  const double fy = -kCy[i] * (f_out + f_in) - wall.uy * (f_out - f_in);
  return {grain, fx, fy, wall.rx * fy - wall.ry * fx};
}

}  // namespace cosim::fluid
