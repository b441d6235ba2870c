// Closures of the links that end inside a grain. Pull streaming: the
// population arriving at liquid cell c along c_i comes from the grain node
// c - c_i; it is what c sent towards the grain (f_out, along c_o = -c_i)
// reflected, plus Ladd's wall-velocity term 6 w_i rho_0 c_i.u_w (rho_0 = 1;
// the ledger absorbs the mass it makes). The simple scheme puts the wall
// half-way along the link. The interpolated one (Bouzidi et al. 2001,
// linear) puts it where the link crosses the circle, at q = |x_f - x_w| / |c_i|:
//   q < 1/2:  f_i = 2q f_o(x_f) + (1 - 2q) f_o(x_f + c_i) + 6 w_i c_i.u_w
//   q >= 1/2: f_i = [f_o(x_f) + (2q - 1) f_i(x_f) + 6 w_i c_i.u_w] / (2q)
// (post-collision values of buffer cur, stored as deviations from the rest
// weights).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"
#include "particle_coupling/momentum_exchange.h"

namespace cosim::fluid {

// Fraction q of link i from the centre of cell c (at (cx, cy)) to where it
// meets disc d: the smallest t in (0, 1] with |x_f + t c_o - X| = R, kept
// above 1e-3; 1/2 where the link misses the circle. This and the helpers
// below are always inlined into grain_link, so that its products are
// contracted (FMA) as in one function whatever the size heuristics decide.
template <typename Real>
[[gnu::always_inline]] inline double link_wall_fraction(const Lattice<Real>& lattice,
                                                        const GrainDisc& d, int i, double cx,
                                                        double cy) {
  using namespace d2q9;
  const int o = kOpposite[i];
  double q = 0.5;
  double px = cx - d.x, py = cy - d.y;
  if (lattice.periodic_x) px -= lattice.nx * std::round(px / lattice.nx);
  if (lattice.periodic_y) py -= lattice.ny * std::round(py / lattice.ny);
  const double ex = kCx[o], ey = kCy[o];
  const double a = ex * ex + ey * ey;
  const double half_b = ex * px + ey * py;
  const double cc = px * px + py * py - d.radius * d.radius;
  const double disc = half_b * half_b - a * cc;
  if (disc >= 0) q = std::clamp((-half_b - std::sqrt(disc)) / a, 1e-3, 1.0);
  return q;
}

// Ladd's wall-velocity term of link i for the wall velocity at w.
[[gnu::always_inline]] inline double wall_velocity_term(int i, const SurfacePoint& w) {
  using namespace d2q9;
  return 6.0 * kWeight[i] * (kCx[i] * w.ux + kCy[i] * w.uy);
}

// The link along direction i arriving at liquid cell c from grain node
// `source`; f_out is what c sends towards the grain. Returns the shifted
// distribution arriving at c, adds the mass the wall term made to wall_mass
// and the momentum the link hands the grain (momentum_exchange.h) to links.
// One function for closure and exchange: the compiler then contracts the
// arithmetic (FMA) as it always has, which fixes the last bits of the loads.
template <typename Real>
double grain_link(const Lattice<Real>& lattice, const std::vector<GrainDisc>& grains,
                  GrainBoundaryScheme scheme, size_t c, int i, size_t source, double f_out,
                  double& wall_mass, std::vector<GrainLinkLoad>& links) {
  using namespace d2q9;
  const int32_t g = lattice.owner[source];
  const int o = kOpposite[i];
  const double cx = lattice.cell_x(c) + 0.5, cy = lattice.cell_y(c) + 0.5;
  double q = 0.5;
  if (scheme == GrainBoundaryScheme::kInterpolatedBounceBack)
    q = link_wall_fraction(lattice, grains[static_cast<size_t>(g)], i, cx, cy);
  const SurfacePoint w =
      grain_surface(lattice, grains[static_cast<size_t>(g)], cx - q * kCx[i], cy - q * kCy[i]);
  const double wall_term = wall_velocity_term(i, w);
  double f_in = f_out + wall_term;
  if (scheme == GrainBoundaryScheme::kInterpolatedBounceBack && q != 0.5) {
    const int b = lattice.cur;
    if (q < 0.5) {
      // Needs the next node away from the wall to be liquid; else simple.
      const size_t behind = c + lattice.offset[i];
      if (is_liquid(lattice.node[behind]))
        f_in = 2.0 * q * f_out + (1.0 - 2.0 * q) * lattice.load_shifted(b, o, behind) + wall_term;
    } else {
      f_in = (f_out + (2.0 * q - 1.0) * lattice.load_shifted(b, i, c) + wall_term) / (2.0 * q);
    }
  }
  wall_mass += f_in - f_out;
  links.push_back(link_momentum(g, i, f_out, f_in, w));
  return f_in;
}

}  // namespace cosim::fluid
