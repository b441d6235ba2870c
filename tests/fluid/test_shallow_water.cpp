// The 1D shallow-water solver against exact dam-break solutions (Ritter 1892
// for a dry bed, Stoker 1957 for a wet bed; formulas in
// shallow_water_exact.h), the well-balanced property of the hydrostatic
// reconstruction (Audusse et al. 2004), and conservation of volume.
//
// Set-up of the dam breaks: g = 9.81 m/s^2, h_l = 1 m, a 100 m channel with
// walls, the dam at x = 40 m, 4000 cells (dx = 2.5 cm), the fixed step of the
// model, dt = 0.4 dx/(2 sqrt(g h_l)). Every measurement is taken before any
// wave reaches a wall.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "shallow_water.h"
#include "shallow_water_exact.h"

using cosim::fluid::DamBreakSolution;
using cosim::fluid::ShallowWater1D;

namespace {

constexpr double kG = 9.81;
constexpr double kHLeft = 1.0;
constexpr double kLength = 100.0;
constexpr double kDam = 40.0;
constexpr int kCells = 4000;

struct DamBreakRun {
  ShallowWater1D solver{kCells, kLength, kG};
  double dt = 0;
  int64_t steps = 0;
  double max_cfl = 0;

  explicit DamBreakRun(double h_right,
                       ShallowWater1D::Scheme scheme = ShallowWater1D::Scheme::kMusclSspRk2) {
    std::vector<double> h(kCells), u(kCells, 0.0);
    for (int i = 0; i < kCells; ++i) h[i] = solver.cell_centre(i) < kDam ? kHLeft : h_right;
    solver.set_state(h, u);
    solver.set_scheme(scheme);
    dt = 0.4 * solver.dx() / (2 * std::sqrt(kG * kHLeft));
  }
  double time() const { return static_cast<double>(steps) * dt; }
  void run_until(double t) {
    while (time() < t) {
      max_cfl = std::max(max_cfl, solver.step(dt));
      ++steps;
    }
  }
  // Linear interpolation of the depth between cell centres.
  double depth_at(double x) const {
    const double p = x / solver.dx() - 0.5;
    const int i = static_cast<int>(std::floor(p));
    const double f = p - i;
    return (1 - f) * solver.depth()[i] + f * solver.depth()[i + 1];
  }
  double velocity_at(double x) const {
    const auto u = solver.velocity();
    const double p = x / solver.dx() - 0.5;
    const int i = static_cast<int>(std::floor(p));
    const double f = p - i;
    return (1 - f) * u[i] + f * u[i + 1];
  }
  // Largest x where the depth falls through level, scanning from the right.
  double last_crossing(double level) const {
    const auto& h = solver.depth();
    for (int i = kCells - 1; i > 0; --i)
      if (h[i - 1] >= level && h[i] < level)
        return solver.cell_centre(i - 1) + (h[i - 1] - level) / (h[i - 1] - h[i]) * solver.dx();
    return 0;
  }
};

// Tip of the Ritter fan extrapolated from the fan itself: there sqrt(g h) =
// (2 c0 - (x - x_dam)/t)/3 is linear in x and vanishes at the tip. Least
// squares over the cells with low <= h/h_l <= high.
double extrapolated_tip(const ShallowWater1D& solver, double low, double high) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < solver.cells(); ++i) {
    const double h = solver.depth()[i];
    const double x = solver.cell_centre(i);
    if (x <= kDam || h < low * kHLeft || h > high * kHLeft) continue;
    const double y = std::sqrt(h);
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / n;
  return -intercept / slope;
}

}  // namespace

// Ritter (1892): h = 4/9 h_l and u = 2/3 c0 at the dam site, front speed
// 2 c0, c0 = sqrt(g h_l). Each tolerance is about 2.7 times the error
// measured at 4000 cells (quoted beside it).
TEST(ShallowWaterRitter, DamSiteStateAndFrontSpeed) {
  const double c0 = std::sqrt(kG * kHLeft);
  DamBreakRun run(0.0);
  run.run_until(4.0);
  const double t1 = run.time();
  const double contour1 = run.last_crossing(1e-3 * kHLeft);
  const double tip1 = extrapolated_tip(run.solver, 0.01, 0.25);
  const double toe1 = run.last_crossing(1e-6 * kHLeft);
  run.run_until(8.0);  // front at 40 + 50 m, rarefaction head at 40 - 25 m: no wall reached
  const double t2 = run.time();

  const double h_dam = run.depth_at(kDam);
  const double u_dam = run.velocity_at(kDam);
  std::printf("Ritter at t = %.4g s: h(dam)/h_l = %.6f (4/9 = %.6f), u(dam)/c0 = %.6f (2/3)\n", t2,
              h_dam / kHLeft, 4.0 / 9.0, u_dam / c0);
  EXPECT_NEAR(h_dam / kHLeft, 4.0 / 9.0, 4e-4 * 4.0 / 9.0);  // measured +1.5e-4
  EXPECT_NEAR(u_dam / c0, 2.0 / 3.0, 4e-4 * 2.0 / 3.0);      // measured -1.5e-4

  // The front speed the fan carries: its extrapolated tip moves at 2 c0.
  const double tip2 = extrapolated_tip(run.solver, 0.01, 0.25);
  const double tip_speed = (tip2 - tip1) / (t2 - t1);
  const double tip_speed_from_dam = (tip2 - kDam) / t2;
  std::printf("Ritter fan tip speed / 2c0 = %.6f (between t1 and t2), %.6f (from the dam)\n",
              tip_speed / (2 * c0), tip_speed_from_dam / (2 * c0));
  EXPECT_NEAR(tip_speed / (2 * c0), 1.0, 4e-5);             // measured -1.4e-5
  EXPECT_NEAR(tip_speed_from_dam / (2 * c0), 1.0, 1.5e-3);  // measured -5.1e-4

  // The thin front itself, where h = 1e-3 h_l (the model's FRONT_POSITION
  // threshold): exact speed (2 - 3 sqrt(1e-3)) c0 = 1.905 c0. Measured
  // -1.1e-4; within 3e-4.
  const double contour2 = run.last_crossing(1e-3 * kHLeft);
  const double contour_speed = (contour2 - contour1) / (t2 - t1);
  const double contour_exact = (2 - 3 * std::sqrt(1e-3)) * c0;
  std::printf("Ritter h = 1e-3 h_l contour speed / exact = %.6f\n", contour_speed / contour_exact);
  EXPECT_NEAR(contour_speed / contour_exact, 1.0, 3e-4);

  // The front itself, the last wet cells (h = 1e-6 h_l, where the exact
  // profile is 0.15% of 2 c0 t behind the tip): its speed between t1 and t2
  // is 2 c0 within 1% (measured -0.55%). Measured from the dam it is 1.5%
  // short, because the front takes a few cells to form; bounded at 3%.
  const double toe2 = run.last_crossing(1e-6 * kHLeft);
  const double toe_speed = (toe2 - toe1) / (t2 - t1);
  const double toe_speed_from_dam = (toe2 - kDam) / t2;
  std::printf(
      "Ritter h = 1e-6 h_l front speed / 2c0 = %.6f (between t1 and t2), %.6f (from the "
      "dam)\n",
      toe_speed / (2 * c0), toe_speed_from_dam / (2 * c0));
  EXPECT_NEAR(toe_speed / (2 * c0), 1.0, 0.01);
  EXPECT_GT(toe_speed_from_dam / (2 * c0), 0.97);
  EXPECT_LT(toe_speed_from_dam / (2 * c0), 1.0);
  EXPECT_LE(run.max_cfl, 0.4 + 1e-12);  // the dry-front speed bounds every wave
  EXPECT_GE(*std::min_element(run.solver.depth().begin(), run.solver.depth().end()), 0.0);
}

// Stoker (1957): plateau depth h_m and bore speed S at h_r/h_l = 0.1 and
// 0.5; the plateau is averaged over the middle half of its exact extent, the
// bore is where h crosses (h_m + h_r)/2. Measured: plateau +3.2e-7 and
// +5.2e-8, bore speed from the dam +5.7e-6 and +9.1e-5, between t1 and t2
// -1.5e-4 and +2.5e-5; tolerances 1e-6 (plateau) and 4e-4 (bore).
class ShallowWaterStoker : public ::testing::TestWithParam<double> {};

TEST_P(ShallowWaterStoker, PlateauDepthAndBoreSpeed) {
  const double ratio = GetParam();
  const double h_right = ratio * kHLeft;
  const DamBreakSolution exact(kHLeft, h_right, kG, kDam);
  DamBreakRun run(h_right);
  run.run_until(3.0);
  const double t1 = run.time();
  const double level = 0.5 * (exact.plateau_depth() + h_right);
  const double bore1 = run.last_crossing(level);
  run.run_until(6.0);  // bore at about 40 + 19 m, head at 40 - 19 m
  const double t2 = run.time();
  const double bore2 = run.last_crossing(level);

  const double plateau_start = kDam + exact.rarefaction_tail_speed() * t2;
  const double plateau_end = kDam + exact.bore_speed() * t2;
  double sum = 0;
  int count = 0;
  for (int i = 0; i < kCells; ++i) {
    const double x = run.solver.cell_centre(i);
    if (x > plateau_start + 0.25 * (plateau_end - plateau_start) &&
        x < plateau_end - 0.25 * (plateau_end - plateau_start)) {
      sum += run.solver.depth()[i];
      ++count;
    }
  }
  ASSERT_GT(count, 100);
  const double plateau = sum / count;
  const double bore_speed = (bore2 - kDam) / t2;
  const double bore_speed_between = (bore2 - bore1) / (t2 - t1);
  std::printf(
      "Stoker h_r/h_l = %.2g: h_m/h_l = %.6f (exact %.6f), S/c0 = %.6f from the dam, "
      "%.6f between t1 and t2 (exact %.6f)\n",
      ratio, plateau / kHLeft, exact.plateau_depth() / kHLeft, bore_speed / std::sqrt(kG * kHLeft),
      bore_speed_between / std::sqrt(kG * kHLeft), exact.bore_speed() / std::sqrt(kG * kHLeft));
  std::printf("Stoker h_r/h_l = %.2g: relative errors plateau %.2e, bore speed %.2e, %.2e\n", ratio,
              plateau / exact.plateau_depth() - 1, bore_speed / exact.bore_speed() - 1,
              bore_speed_between / exact.bore_speed() - 1);
  EXPECT_NEAR(plateau / exact.plateau_depth(), 1.0, 1e-6);
  EXPECT_NEAR(bore_speed / exact.bore_speed(), 1.0, 4e-4);
  EXPECT_NEAR(bore_speed_between / exact.bore_speed(), 1.0, 4e-4);
}

INSTANTIATE_TEST_SUITE_P(DepthRatios, ShallowWaterStoker, ::testing::Values(0.1, 0.5));

// The exact solution itself: Stoker's plateau and bore satisfy the
// Rankine-Hugoniot relations (mass and momentum across the bore) and the
// Riemann invariant u + 2c = 2 c_l across the rarefaction, to 1e-12
// relative; Ritter's fan gives 4/9 and 2/3 at the dam.
TEST(DamBreakSolution, SatisfiesJumpConditionsAndInvariants) {
  for (const double ratio : {0.01, 0.1, 0.5, 0.9}) {
    const double hr = ratio * kHLeft;
    const DamBreakSolution s(kHLeft, hr, kG);
    const double hm = s.plateau_depth(), um = s.plateau_velocity(), S = s.bore_speed();
    EXPECT_GT(hm, hr);
    EXPECT_LT(hm, kHLeft);
    EXPECT_NEAR(S * (hm - hr), hm * um, 1e-12 * hm * um) << ratio;
    const double momentum_jump = hm * um * um + 0.5 * kG * (hm * hm - hr * hr);
    EXPECT_NEAR(S * hm * um, momentum_jump, 1e-12 * momentum_jump) << ratio;
    EXPECT_NEAR(um + 2 * std::sqrt(kG * hm), 2 * std::sqrt(kG * kHLeft), 1e-12) << ratio;
    // The profile: plateau values between the fan tail and the bore.
    const double t = 1.0;
    const double x_mid = 0.5 * (s.rarefaction_tail_speed() + S) * t;
    EXPECT_DOUBLE_EQ(s.depth(x_mid, t), hm);
    EXPECT_DOUBLE_EQ(s.velocity(x_mid, t), um);
    EXPECT_DOUBLE_EQ(s.depth(1.01 * S * t, t), hr);
    EXPECT_DOUBLE_EQ(s.depth(-1.01 * std::sqrt(kG * kHLeft) * t, t), kHLeft);
  }
  const DamBreakSolution ritter(kHLeft, 0.0, kG, 5.0);
  const double c0 = std::sqrt(kG * kHLeft);
  EXPECT_TRUE(ritter.dry_bed());
  EXPECT_NEAR(ritter.depth(5.0, 2.0), 4.0 / 9.0 * kHLeft, 1e-15);
  EXPECT_NEAR(ritter.velocity(5.0, 2.0), 2.0 / 3.0 * c0, 1e-14);
  EXPECT_DOUBLE_EQ(ritter.front_speed(), 2 * c0);
  EXPECT_EQ(ritter.depth(5.0 + 2.01 * c0 * 2.0, 2.0), 0.0);
  EXPECT_THROW(DamBreakSolution(1.0, 1.0, kG), std::invalid_argument);
}

namespace {

// Lake at rest at surface eta over a Gaussian bump of height bump_height,
// reflective walls; returns the largest |hu| and |h + z - eta| after steps.
std::pair<double, double> lake_at_rest(double eta, double bump_height,
                                       ShallowWater1D::Scheme scheme, int steps) {
  const int n = 400;
  ShallowWater1D solver(n, 10.0, kG);
  std::vector<double> z(n), h(n), u(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double x = solver.cell_centre(i);
    z[i] = bump_height * std::exp(-(x - 5.0) * (x - 5.0));
    h[i] = std::max(0.0, eta - z[i]);
  }
  solver.set_bed(z);
  solver.set_state(h, u);
  solver.set_scheme(scheme);
  const double dt = solver.max_stable_dt(0.4);
  for (int s = 0; s < steps; ++s) solver.step(dt);
  double max_discharge = 0, max_surface_error = 0;
  for (int i = 0; i < n; ++i) {
    max_discharge = std::max(max_discharge, std::abs(solver.discharge()[i]));
    // Dry cells keep their bed as surface: compare only wet ones.
    if (h[i] > 0)
      max_surface_error = std::max(max_surface_error, std::abs(solver.depth()[i] + z[i] - eta));
    else
      EXPECT_EQ(solver.depth()[i], 0.0) << "dry cell " << i << " got water";
  }
  return {max_discharge, max_surface_error};
}

}  // namespace

// Audusse et al. (2004): the hydrostatic reconstruction keeps a lake at rest
// exactly at rest in exact arithmetic; in double, to round-off. Tolerance:
// 1e-13 (m^2/s for hu, m for the surface), about 500 ulps of the 1 m depth
// (measured 5.8e-15 at worst: round-off, which another compiler's
// contraction of multiply-adds moves).
TEST(ShallowWaterWellBalanced, LakeAtRestOverASubmergedBumpStaysAtRest) {
  for (const auto scheme :
       {ShallowWater1D::Scheme::kMusclSspRk2, ShallowWater1D::Scheme::kFirstOrder}) {
    const auto [discharge, surface] = lake_at_rest(1.0, 0.5, scheme, 2000);
    std::printf("lake at rest, submerged bump: max |hu| = %.3e, max surface error = %.3e\n",
                discharge, surface);
    EXPECT_LT(discharge, 1e-13);
    EXPECT_LT(surface, 1e-13);
  }
}

TEST(ShallowWaterWellBalanced, LakeAtRestAroundAnEmergedIslandStaysAtRest) {
  // The bump (0.8 m) pierces the surface (0.5 m): dry cells on the island,
  // shorelines on both flanks.
  for (const auto scheme :
       {ShallowWater1D::Scheme::kMusclSspRk2, ShallowWater1D::Scheme::kFirstOrder}) {
    const auto [discharge, surface] = lake_at_rest(0.5, 0.8, scheme, 2000);
    std::printf("lake at rest, emerged island: max |hu| = %.3e, max surface error = %.3e\n",
                discharge, surface);
    EXPECT_LT(discharge, 1e-13);
    EXPECT_LT(surface, 1e-13);
  }
}

// Conservation: with walls no volume enters or leaves, so the total volume
// stays to round-off (tolerance 1e-13 relative over 20,000 steps; measured
// -7.4e-16) through a dam break over a bump, wetting and drying and wall
// reflections.
TEST(ShallowWaterConservation, VolumeIsConservedWithWalls) {
  const int n = 500;
  ShallowWater1D solver(n, 10.0, kG);
  std::vector<double> z(n), h(n), u(n, 0.0);
  for (int i = 0; i < n; ++i) {
    const double x = solver.cell_centre(i);
    z[i] = 0.3 * std::exp(-4 * (x - 6.0) * (x - 6.0));
    h[i] = x < 3.0 ? 1.0 - z[i] : 0.0;
  }
  solver.set_bed(z);
  solver.set_state(h, u);
  const double initial = solver.total_volume();
  const double dt = 0.4 * solver.dx() / (2 * std::sqrt(kG * 1.0));
  double max_cfl = 0;
  for (int s = 0; s < 20000; ++s) max_cfl = std::max(max_cfl, solver.step(dt));
  const double drift = (solver.total_volume() - initial) / initial;
  std::printf("volume drift after 20000 steps (t = %.3g s): %.3e, max CFL %.3f\n", 20000 * dt,
              drift, max_cfl);
  EXPECT_LT(std::abs(drift), 1e-13);
  EXPECT_TRUE(solver.finite());
  // The water has spread over the whole tank by now.
  EXPECT_GT(solver.depth()[n - 1], 0.01);
}

// Transmissive ends let the Stoker bore leave without reflection: after it
// has passed the right end, the depth there is the plateau h_m (1%;
// measured -0.98%: the end cells still hold the bore's smeared tail).
TEST(ShallowWaterBoundaries, TransmissiveEndPassesTheBore) {
  const int n = 1000;
  const double length = 20.0, dam = 10.0, hr = 0.5;
  ShallowWater1D solver(n, length, kG);
  solver.set_boundaries(ShallowWater1D::Boundary::kTransmissive,
                        ShallowWater1D::Boundary::kTransmissive);
  std::vector<double> h(n), u(n, 0.0);
  for (int i = 0; i < n; ++i) h[i] = solver.cell_centre(i) < dam ? 1.0 : hr;
  solver.set_state(h, u);
  const DamBreakSolution exact(1.0, hr, kG, dam);
  const double dt = 0.4 * solver.dx() / (2 * std::sqrt(kG));
  // The bore (2.96 m/s) leaves at t = 3.4 s; the fan head (3.13 m/s) leaves
  // on the left at 3.2 s; the fan tail (0.4 m/s) is still near the dam.
  const double t_end = 5.0;
  for (int s = 0; s * dt < t_end; ++s) solver.step(dt);
  std::printf("transmissive end: depth / h_m - 1 = %.2e (last cell), %.2e (20 cells in)\n",
              solver.depth()[n - 1] / exact.plateau_depth() - 1,
              solver.depth()[n - 20] / exact.plateau_depth() - 1);
  EXPECT_NEAR(solver.depth()[n - 1] / exact.plateau_depth(), 1.0, 0.01);
  EXPECT_NEAR(solver.depth()[n - 20] / exact.plateau_depth(), 1.0, 0.01);
}

// Periodic ends: a uniform stream stays uniform (to round-off) and keeps its
// volume and momentum.
TEST(ShallowWaterBoundaries, PeriodicUniformStreamStaysUniform) {
  const int n = 200;
  ShallowWater1D solver(n, 5.0, kG);
  solver.set_boundaries(ShallowWater1D::Boundary::kPeriodic, ShallowWater1D::Boundary::kPeriodic);
  std::vector<double> h(n, 0.3), u(n, 0.7);
  solver.set_state(h, u);
  const double dt = solver.max_stable_dt(0.4);
  for (int s = 0; s < 1000; ++s) solver.step(dt);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(solver.depth()[i], 0.3, 1e-14);
    EXPECT_NEAR(solver.discharge()[i], 0.21, 1e-14);
  }
  EXPECT_THROW(
      solver.set_boundaries(ShallowWater1D::Boundary::kPeriodic, ShallowWater1D::Boundary::kWall),
      std::invalid_argument);
}

// The dry-front CFL bound: max_stable_dt uses the dry-front speed u + 2c at
// a wet/dry face, so a dam break at that dt stays within the CFL number.
TEST(ShallowWaterStep, StableStepAccountsForTheDryFront) {
  ShallowWater1D solver(100, 1.0, kG);
  std::vector<double> h(100, 0.0), u(100, 0.0);
  for (int i = 0; i < 50; ++i) h[i] = 0.1;
  solver.set_state(h, u);
  EXPECT_NEAR(solver.max_wave_speed(), 2 * std::sqrt(kG * 0.1), 1e-12);
  EXPECT_NEAR(solver.max_stable_dt(0.5), 0.5 * solver.dx() / (2 * std::sqrt(kG * 0.1)), 1e-15);
  EXPECT_THROW(solver.step(0.0), std::invalid_argument);
  EXPECT_THROW(solver.set_state(std::vector<double>(100, -1.0), u), std::invalid_argument);
  EXPECT_THROW(ShallowWater1D(1, 1.0, kG), std::invalid_argument);
}
