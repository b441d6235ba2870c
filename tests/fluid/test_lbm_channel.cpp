// Walls and periodic edges without a free surface, in lattice units: a
// body-force-driven periodic channel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "free_surface_lbm.h"

namespace cosim::fluid {
namespace {

LbmConfig channel(CollisionKind op, BoundaryKind walls, double tau, double magic) {
  LbmConfig c;
  c.nx = 4;
  c.ny = 16;
  c.tau = tau;
  c.collision = op;
  c.trt_magic = magic;
  c.left = c.right = BoundaryKind::kPeriodic;
  c.bottom = c.top = walls;
  c.body_force_x = 1e-6;
  c.threads = 1;
  return c;
}

// Largest relative error against the plane Poiseuille profile with the
// walls half-way between the last cell and the ghost layer:
// u(y) = a/(2 nu) y (H - y), y = j + 1/2, H = ny.
double poiseuille_error(CollisionKind op, double tau, double magic) {
  const LbmConfig c = channel(op, BoundaryKind::kNoSlip, tau, magic);
  auto engine = make_lbm_engine(c, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, 0.0, 0.0);
  const double nu = (tau - 0.5) / 3.0;
  // Diffusion time H^2/nu is 2,560 steps at tau = 0.8: 40,000 steps is steady to 1e-10.
  for (int s = 0; s < 40000; ++s) engine->step();
  const double u_max = c.body_force_x / (2 * nu) * (c.ny / 2.0) * (c.ny / 2.0);
  double worst = 0;
  for (int y = 0; y < c.ny; ++y) {
    const double yy = y + 0.5;
    const double exact = c.body_force_x / (2 * nu) * yy * (c.ny - yy);
    worst = std::max(worst, std::fabs(engine->cell(1, y).ux - exact) / u_max);
  }
  return worst;
}

TEST(LbmChannel, TrtWithMagicThreeSixteenthsIsExactForPoiseuille) {
  // Ginzburg (2008): Lambda = 3/16 puts the bounce-back wall exactly half-way
  // for any tau, so the parabola is reproduced to round-off.
  const double error = poiseuille_error(CollisionKind::kTrt, 0.8, 3.0 / 16.0);
  std::printf("TRT Lambda=3/16 tau=0.8: max relative error %.2e\n", error);
  // Round-off of 40,000 steps (measured 2.4e-14): 1e-13 leaves room for
  // another compiler's contraction of multiply-adds.
  EXPECT_LT(error, 1e-13);
}

TEST(LbmChannel, BgkPoiseuilleHasTheKnownWallSlip) {
  // BGK with bounce-back (He, Zou, Luo & Dembo 1997): the wall sits exactly
  // half-way only at tau = 1/2 + sqrt(3/16) = 0.933; elsewhere a tau-dependent
  // slip of order (tau - 1/2)^2/H^2 remains (2.03e-3 of the peak measured at
  // tau = 0.8, H = 16). Within 5e-3 (2.5 times that), and not exact.
  const double error = poiseuille_error(CollisionKind::kBgk, 0.8, 0.25);
  std::printf("BGK tau=0.8: max relative error %.2e\n", error);
  EXPECT_LT(error, 5e-3);
  EXPECT_GT(error, 1e-6);  // and it is not exact, unlike TRT 3/16
}

TEST(LbmChannel, FreeSlipWallsDoNotBrakeTheFlow) {
  // Specular walls exert no shear: the body force accelerates the whole
  // channel uniformly, u = a t (Guo forcing gives the half-step velocity
  // exactly): measured 2.2e-18 from a t = 5e-4, round-off; 1e-16 leaves room
  // for another compiler's rounding.
  const LbmConfig c = channel(CollisionKind::kTrt, BoundaryKind::kFreeSlip, 0.7, 0.25);
  auto engine = make_lbm_engine(c, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, 0.0, 0.0);
  const int steps = 500;
  for (int s = 0; s < steps; ++s) engine->step();
  double worst = 0;
  for (int y = 0; y < c.ny; ++y)
    worst = std::max(worst, std::fabs(engine->cell(2, y).ux - c.body_force_x * (steps - 0.5)));
  std::printf("free slip: largest |u - a t| %.2e (a t = %.2e)\n", worst,
              c.body_force_x * (steps - 0.5));
  for (int y = 0; y < c.ny; ++y)
    EXPECT_NEAR(engine->cell(2, y).ux, c.body_force_x * (steps - 0.5), 1e-16) << "y = " << y;
}

TEST(LbmChannel, InletAndOutletCarryAUniformStream) {
  // Free-slip walls, velocity inlet U on the left, outlet at the reference
  // density on the right: the steady state is the uniform stream u = U,
  // rho = 1 (exact solution of the Navier-Stokes equations for these walls).
  LbmConfig c = channel(CollisionKind::kTrt, BoundaryKind::kFreeSlip, 0.8, 0.25);
  c.nx = 64;
  c.ny = 8;
  c.body_force_x = 0;
  c.left = BoundaryKind::kVelocityInlet;
  c.right = BoundaryKind::kPressureOutlet;
  c.inlet_velocity = 0.02;
  auto engine = make_lbm_engine(c, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, 0.0, 0.0);
  const double mass0 = engine->total_mass();
  for (int s = 0; s < 40000; ++s) engine->step();
  ASSERT_TRUE(engine->finite());
  for (const int x : {0, 32, 63}) {
    const CellState cell = engine->cell(x, 4);
    std::printf("x = %d: ux/U - 1 = %.2e, uy/U = %.2e, rho - 1 = %.2e\n", x,
                cell.ux / c.inlet_velocity - 1, cell.uy / c.inlet_velocity, cell.density - 1);
    // The start-up leaves a slow oscillation of the whole stream (period about
    // 4,000 steps, amplitude halving every 2,000); after 40,000 steps what is
    // left of it is measured -3.2e-7 U at worst in the velocity and 9.2e-9 in
    // the density (tolerances 1e-6 U and 3e-8); uy is round-off (6.5e-17 U;
    // 1e-14 U).
    EXPECT_NEAR(cell.ux / c.inlet_velocity, 1.0, 1e-6) << "x = " << x;
    EXPECT_NEAR(cell.uy, 0.0, 1e-14 * c.inlet_velocity) << "x = " << x;
    EXPECT_NEAR(cell.density, 1.0, 3e-8) << "x = " << x;
  }
  // Mass accounting: the change of mass is what crossed the open boundaries,
  // to round-off (measured 9e-16; 1e-12 is the requirement).
  std::printf("mass balance: %.2e\n",
              (engine->total_mass() - mass0 - engine->boundary_inflow()) / mass0);
  EXPECT_NEAR((engine->total_mass() - mass0 - engine->boundary_inflow()) / mass0, 0.0, 1e-12);
}

}  // namespace
}  // namespace cosim::fluid
