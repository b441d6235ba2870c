// Link closures and momentum exchange of the particle coupling
// (particle_coupling/link_closure.h, momentum_exchange.h) on single links,
// against the formulas: Ladd's moving bounce-back f_i = f_o + 6 w_i c_i.u_w
// with the wall half-way, Bouzidi et al.'s (2001) linear interpolation on
// both sides of q = 1/2, and Wen et al.'s (2014) exchanged momentum
// (c_o - u_w) f_o - (c_i - u_w) f_i with its torque r x F.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"
#include "particle_coupling/link_closure.h"
#include "particle_coupling/momentum_exchange.h"

namespace cosim::fluid {
namespace {

constexpr int kPlusX = 1;  // d2q9 direction (1, 0)

GrainDisc disc(double radius) {
  GrainDisc d;
  d.x = 4.0;
  d.y = 4.0;
  d.vx = 0.01;
  d.vy = -0.02;
  d.omega = 0.003;
  d.radius = radius;
  return d;
}

// The wall velocity of d at (px, py): v + omega x r.
void wall_velocity(const GrainDisc& d, double px, double py, double& ux, double& uy) {
  ux = d.vx - d.omega * (py - d.y);
  uy = d.vy + d.omega * (px - d.x);
}

// Cell (6, 4), centre (6.5, 4.5); the link along +x arrives from grain
// node (5, 4).
struct OneLink {
  OneLink() : lattice(8, 8, false, false), c(lattice.index(6, 4)), source(lattice.index(5, 4)) {
    lattice.owner[source] = 0;
  }
  double close(const GrainDisc& d, GrainBoundaryScheme scheme, double f_out) {
    links.clear();
    wall_mass = 0;
    return grain_link(lattice, {d}, scheme, c, kPlusX, source, f_out, wall_mass, links);
  }
  Lattice<double> lattice;
  size_t c, source;
  double wall_mass = 0;
  std::vector<GrainLinkLoad> links;
};

// Wen et al.'s momentum for the +x link with the wall at (px, py).
void expect_wen_load(const OneLink& link, const GrainDisc& d, double px, double py, double f_out,
                     double f_in) {
  double ux, uy;
  wall_velocity(d, px, py, ux, uy);
  ASSERT_EQ(link.links.size(), 1u);
  const GrainLinkLoad& load = link.links[0];
  const double fx = (-1 - ux) * f_out - (1 - ux) * f_in;
  const double fy = (0 - uy) * f_out - (0 - uy) * f_in;
  EXPECT_EQ(load.grain, 0);
  EXPECT_NEAR(load.fx, fx, 1e-16);
  EXPECT_NEAR(load.fy, fy, 1e-16);
  EXPECT_NEAR(load.torque, (px - d.x) * fy - (py - d.y) * fx, 1e-16);
  // The wall term's mass goes to the ledger's counterpart.
  EXPECT_NEAR(link.wall_mass, f_in - f_out, 1e-17);
}

TEST(GrainLinkClosure, SimpleBounceBackAddsLaddsTermHalfWay) {
  OneLink link;
  const GrainDisc d = disc(1.8);
  const double f_out = 0.0123;
  const double f_in = link.close(d, GrainBoundaryScheme::kSimpleBounceBack, f_out);
  double ux, uy;
  wall_velocity(d, 6.0, 4.5, ux, uy);
  EXPECT_NEAR(f_in, f_out + 6.0 / 9.0 * ux, 1e-16);
  expect_wen_load(link, d, 6.0, 4.5, f_out, f_in);
}

TEST(GrainLinkClosure, InterpolatedBeyondHalfUsesTheCellsOwnIncomingPopulation) {
  OneLink link;
  const GrainDisc d = disc(1.8);
  // Crossing of the line y = 4.5 from x = 6.5 towards -x with the circle.
  const double q = 2.5 - std::sqrt(1.8 * 1.8 - 0.25);
  ASSERT_GT(q, 0.5);
  const double f_out = 0.0123, f_i_here = -0.0045;
  link.lattice.store_shifted(0, kPlusX, link.c, f_i_here);
  const double f_in = link.close(d, GrainBoundaryScheme::kInterpolatedBounceBack, f_out);
  double ux, uy;
  wall_velocity(d, 6.5 - q, 4.5, ux, uy);
  EXPECT_NEAR(f_in, (f_out + (2 * q - 1) * f_i_here + 6.0 / 9.0 * ux) / (2 * q), 1e-15);
  expect_wen_load(link, d, 6.5 - q, 4.5, f_out, f_in);
}

TEST(GrainLinkClosure, InterpolatedBelowHalfUsesTheNextCellOut) {
  OneLink link;
  const GrainDisc d = disc(2.2);
  const double q = 2.5 - std::sqrt(2.2 * 2.2 - 0.25);
  ASSERT_LT(q, 0.5);
  const size_t behind = link.lattice.index(7, 4);
  link.lattice.node[behind] = kNodeFluid;
  const double f_out = 0.0123, f_out_behind = 0.0077;
  link.lattice.store_shifted(0, d2q9::kOpposite[kPlusX], behind, f_out_behind);
  const double f_in = link.close(d, GrainBoundaryScheme::kInterpolatedBounceBack, f_out);
  double ux, uy;
  wall_velocity(d, 6.5 - q, 4.5, ux, uy);
  EXPECT_NEAR(f_in, 2 * q * f_out + (1 - 2 * q) * f_out_behind + 6.0 / 9.0 * ux, 1e-15);
  expect_wen_load(link, d, 6.5 - q, 4.5, f_out, f_in);

  // With gas behind the cell the closure falls back to the simple one at q.
  link.lattice.node[behind] = kNodeGas;
  const double simple = link.close(d, GrainBoundaryScheme::kInterpolatedBounceBack, f_out);
  EXPECT_NEAR(simple, f_out + 6.0 / 9.0 * ux, 1e-16);
}

TEST(GrainMomentumExchange, WenCorrectedMomentumAndTorque) {
  SurfacePoint wall{2.0, 0.5, 0.0085, -0.014};
  const double f_out = 0.0123, f_in = 0.0181;
  for (int i = 1; i < d2q9::kQ; ++i) {
    const GrainLinkLoad load = link_momentum(7, i, f_out, f_in, wall);
    const int o = d2q9::kOpposite[i];
    const double fx = (d2q9::kCx[o] - wall.ux) * f_out - (d2q9::kCx[i] - wall.ux) * f_in;
    const double fy = (d2q9::kCy[o] - wall.uy) * f_out - (d2q9::kCy[i] - wall.uy) * f_in;
    EXPECT_EQ(load.grain, 7);
    EXPECT_NEAR(load.fx, fx, 1e-16) << i;
    EXPECT_NEAR(load.fy, fy, 1e-16) << i;
    EXPECT_NEAR(load.torque, wall.rx * fy - wall.ry * fx, 1e-16) << i;
  }
}

}  // namespace
}  // namespace cosim::fluid
