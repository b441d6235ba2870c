// The fluid side of the grain coupling (grain_coupling.h, hydraulic_radius.h)
// against closed forms: the submerged area of a disc against a numerical
// integral of its chords, the missing buoyancy of a fully submerged grain
// against rho_f g pi r^2 (1 - kappa^2), the default kappa against the fluid
// gap it must leave, and the lattice-to-SI loads and their two-step average
// against the engine's own lattice loads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "free_surface_lbm.h"
#include "grain_coupling.h"
#include "hydraulic_radius.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

// Area of the disc below `surface`, by the midpoint rule over the chords.
double chord_integral_fraction(double centre_y, double radius, double surface) {
  const int n = 200000;
  const double h = 2 * radius / n;
  double area = 0;
  for (int i = 0; i < n; ++i) {
    const double y = centre_y - radius + (i + 0.5) * h;
    if (y > surface) break;
    const double z = y - centre_y;
    area += 2 * std::sqrt(std::max(0.0, radius * radius - z * z)) * h;
  }
  return area / (std::numbers::pi * radius * radius);
}

TEST(GrainCoupling, SubmergedFractionMatchesTheChordIntegral) {
  const double r = 0.003, y = 0.05;
  EXPECT_DOUBLE_EQ(submerged_fraction(y, r, y + 2 * r), 1.0);
  EXPECT_DOUBLE_EQ(submerged_fraction(y, r, y - 2 * r), 0.0);
  EXPECT_NEAR(submerged_fraction(y, r, y), 0.5, 1e-15);
  for (const double depth : {0.1, 0.25, 0.5, 0.8, 1.3, 1.7, 1.95}) {
    const double surface = y - r + depth * r;
    // The surface lies on a chord boundary, so the rule's error (from the
    // square-root ends of the disc) stays below 1e-8 at 2e5 chords.
    EXPECT_NEAR(submerged_fraction(y, r, surface), chord_integral_fraction(y, r, surface), 1e-8)
        << "depth " << depth << " r";
  }
}

TEST(GrainCoupling, MissingBuoyancyOfASubmergedGrainIsTheUncoveredDisc) {
  const double rho = 1000, g = 9.81, r = 0.004;
  for (const double kappa : {0.5, 0.7, 0.9, 1.0}) {
    const double expected = rho * g * std::numbers::pi * r * r * (1 - kappa * kappa);
    EXPECT_NEAR(missing_buoyancy(rho, g, kappa, 0.1, r, 0.2), expected, 1e-14 * rho * g * r * r)
        << "kappa " << kappa;
    // Half submerged: half of it; dry: none.
    EXPECT_NEAR(missing_buoyancy(rho, g, kappa, 0.1, r, 0.1), 0.5 * expected,
                1e-14 * rho * g * r * r);
    EXPECT_EQ(missing_buoyancy(rho, g, kappa, 0.1, r, 0.05), 0.0);
  }
}

TEST(GrainCoupling, DefaultHydraulicRadiusLeavesTheMinimumFluidGap) {
  const double dx = 0.001;
  for (const double radius_cells : {3.0, 5.0, 8.0, 20.0}) {
    const double r = radius_cells * dx;
    const double kappa = default_hydraulic_radius_factor(r, dx, true);
    EXPECT_NEAR(kappa, 1 - kMinFluidGapCells / (2 * radius_cells), 1e-15);
    EXPECT_NEAR(fluid_gap_cells(r, kappa, dx), kMinFluidGapCells, 1e-12);
    // A single grain has no pore to keep open.
    EXPECT_EQ(default_hydraulic_radius_factor(r, dx, false), 1.0);
  }
  // Never above 1, whatever the lattice.
  EXPECT_EQ(default_hydraulic_radius_factor(0.01, 0.0, true), 1.0);
}

LatticeUnits test_units() {
  LatticeUnits u;
  u.dx = 2e-3;
  u.dt = 5e-4;
  u.rho_reference = 1000;
  u.gravity = 9.81;
  return u;
}

TEST(GrainCoupling, LatticeDiscsAreTheGrainsInCellsWithTheHydraulicRadius) {
  const LatticeUnits u = test_units();
  FluidGrainCoupling grains;
  grains.configure({0.75, true, false});
  const SolidBody body{0.05, 0.03, 0.2, -0.1, 3.0, 0.004};
  EXPECT_TRUE(grains.move({body}, u));
  const GrainDisc& d = grains.discs().at(0);
  EXPECT_DOUBLE_EQ(d.x, 25.0);
  EXPECT_DOUBLE_EQ(d.y, 15.0);
  EXPECT_DOUBLE_EQ(d.vx, 0.2 * 5e-4 / 2e-3);
  EXPECT_DOUBLE_EQ(d.vy, -0.1 * 5e-4 / 2e-3);
  EXPECT_DOUBLE_EQ(d.omega, 3.0 * 5e-4);
  EXPECT_DOUBLE_EQ(d.radius, 0.75 * 2.0);
  ASSERT_EQ(grains.loads().size(), 1u);
  EXPECT_EQ(grains.loads()[0].fy, 0.0);
  EXPECT_FALSE(grains.move({body}, u));
  EXPECT_THROW(grains.move({body, body}, u), std::invalid_argument);
}

// A disc of 4 true cells held fully submerged in a still tank: the SI loads
// are the engine's lattice loads times rho dx^3/dt^2 (torque times dx more),
// plus rho g pi r^2 (1 - kappa^2) upwards, and with AVERAGE_TWO_STEPS the
// mean of this step's and the previous step's.
TEST(GrainCoupling, LoadsAreTheEnginesInSiWithBuoyancyAndTheTwoStepAverage) {
  const LatticeUnits u = test_units();
  const double kappa = 0.75;
  const double force_scale = u.rho_reference * std::pow(u.dx, 3) / (u.dt * u.dt);
  const double buoyancy =
      u.rho_reference * u.gravity * std::numbers::pi * std::pow(4 * u.dx, 2) * (1 - kappa * kappa);
  for (const bool average : {false, true}) {
    auto engine = lbm_test::still_tank(24, 36, 32, 0.8, CollisionKind::kTrt);
    FluidGrainCoupling grains;
    grains.configure({kappa, true, average});
    // Centre 12 cells deep, off the grid, moving so that the loads change.
    const SolidBody body{12.3 * u.dx, 20.4 * u.dx, 0.02, 0.01, 0.0, 4 * u.dx};
    ASSERT_TRUE(grains.move({body}, u));
    engine->set_grains(grains.discs(), true);
    BodyLoad previous{};
    double largest_change = 0;  // between two steps' raw loads: the average must matter
    for (int step = 1; step <= 4; ++step) {
      engine->step();
      grains.collect_loads(*engine, u);
      const GrainLoad& lattice = engine->grain_loads().at(0);
      const BodyLoad raw{lattice.fx * force_scale, lattice.fy * force_scale + buoyancy,
                         lattice.torque * force_scale * u.dx};
      const BodyLoad expected =
          average && step > 1 ? BodyLoad{0.5 * (raw.fx + previous.fx), 0.5 * (raw.fy + previous.fy),
                                         0.5 * (raw.torque + previous.torque)}
                              : raw;
      const BodyLoad& got = grains.loads().at(0);
      const double tolerance = 1e-12 * (std::abs(raw.fy) + buoyancy);
      EXPECT_NEAR(got.fx, expected.fx, tolerance) << "step " << step;
      EXPECT_NEAR(got.fy, expected.fy, tolerance) << "step " << step;
      EXPECT_NEAR(got.torque, expected.torque, tolerance * u.dx) << "step " << step;
      if (step > 1) largest_change = std::max(largest_change, std::abs(raw.fy - previous.fy));
      previous = raw;
    }
    EXPECT_GT(largest_change, 1e-6 * buoyancy);
  }
}

}  // namespace
}  // namespace cosim::fluid
