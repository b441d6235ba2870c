// Rolling resistance and rough beds (issue 10, test 2): a dry column of discs
// collapses and comes fully to rest within 10 sqrt(H/g), at aspect ratios
// a = H/L of 1 and 4, on a flat floor with mu_r > 0 and on a rough bed with
// mu_r = 0.
//
// "At rest": every grain's kinetic energy (translation plus rotation) below
// 1e-6 m_i g d_i, i.e. a grain moving at under sqrt(2e-6 g d) = 0.14 mm/s
// (d = 1 mm), about 1/1000 of the front's speed sqrt(g H) at H = 20 mm.
// Checked at every 0.01 sqrt(H/g) output point from 10 sqrt(H/g) back: the
// test asserts the state at 10 sqrt(H/g) and prints when rest was reached.
//
// Without either remedy (flat floor, mu_r = 0) the same column is not at
// rest at 10 sqrt(H/g): discs keep rolling away (asserted too, so that the
// test tells the remedies from a column that would stop anyway).
//
// Box2D is not asserted here: with its constant-model torque (mu_r = 0.2,
// flat floor) a few grains still move at 10 sqrt(H/g) (largest KE/(m g d)
// 1.5e-2 at a = 1, 6.5e-5 at a = 4); on the rough bed with mu_r = 0 the a = 4
// column is at rest from 5.2 sqrt(H/g), the a = 1 one not (1.1e-4). Without
// either remedy: 4.4 (docs/grains.md).
//
// Small columns (L = 6 mm: 39 and 155 grains) keep it fast; the contact law
// is that of scenes/dry_collapse.pbtxt with a softer k_n (1e5 N/m per m) and
// a tangential spring (k_t = 2e4), without which regularised Coulomb friction
// creeps and nothing is ever at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "grain_scene.h"
#include "scene_loader.h"

namespace cosim::grain {
namespace {

struct CollapseCase {
  std::string engine = "dem";
  double aspect = 1;
  double mu_r = 0;
  bool rough_bed = false;
  bool epsd = false;
};

struct CollapseResult {
  double worst_energy_ratio = 0;  // max_i KE_i/(m_i g d_i) at 10 sqrt(H/g)
  double rest_time_T = -1;        // first output time from which all stay at rest, sqrt(H/g)
  double runout_over_width = 0;
  int grains = 0;
};

constexpr double kWidth = 0.006;  // m
constexpr double kGravity = 9.81;
constexpr double kDensity = 2500;
constexpr double kRestRatio = 1e-6;

std::string collapse_scene(const CollapseCase& c) {
  const double height = c.aspect * kWidth;
  char text[2048];
  std::snprintf(text, sizeof text, R"(
name: "collapse_rest"
domain { length: 0.15 height: 0.05 gravity: 9.81 }
grains {
  engine: "%s"
  material { density: 2500 }
  contact { k_n: 1.0e5 alpha: 0.3 beta: 1.0 mu: 0.5 mu_wall: 0.5 k_t: 2.0e4 mu_r: %g
            rolling_model: %s }
  sample { beta_a: 2 beta_b: 2 d_min: 0.8e-3 d_max: 1.2e-3 column_width: %g
           column_height: %g count: 0 seed: 11 x0: 0 }
  dem { max_dt_fraction: 0.1 }
  gate_x: %g
  %s
}
run { end { seconds: 1 } }
)",
                c.engine.c_str(), c.mu_r, c.epsd ? "EPSD" : "CONSTANT", kWidth, height, kWidth,
                c.rough_bed ? "rough_bed { seed: 3 }" : "");
  return text;
}

CollapseResult collapse(const CollapseCase& c) {
  const LoadedScene loaded = parse_scene_text(collapse_scene(c), "collapse_rest.pbtxt");
  GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
  release_gate(setup);
  GrainEngine& engine = *setup.engine;
  const double time_scale = std::sqrt(setup.column_height / kGravity);
  const double interval = 0.01 * time_scale;
  const int substeps = setup.substeps_for(interval);
  CollapseResult result;
  result.grains = static_cast<int>(engine.body_count());
  BodyStates s;
  for (int k = 1; k <= 1000; ++k) {
    engine.advance(interval, substeps);
    engine.read_states(s);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double r = s.radius[i];
      const double m = kDensity * std::numbers::pi * r * r;
      const double energy = 0.5 * m * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) +
                            0.25 * m * r * r * s.omega[i] * s.omega[i];
      worst = std::max(worst, energy / (m * kGravity * 2 * r));
    }
    if (worst >= kRestRatio) {
      result.rest_time_T = -1;
    } else if (result.rest_time_T < 0) {
      result.rest_time_T = 0.01 * k;
    }
    result.worst_energy_ratio = worst;
  }
  const DepositAnalysis deposit = analyse_deposit(s, setup.column_width, 0.05 * setup.mean_radius);
  result.runout_over_width = deposit.runout / setup.column_width;
  std::printf(
      "%s a=%g mu_r=%g%s %s: %d grains, max KE/(m g d) at 10 sqrt(H/g) %.3e, at rest from "
      "%.2f sqrt(H/g), run-out/L %.2f\n",
      c.engine.c_str(), c.aspect, c.mu_r, c.epsd ? " EPSD" : "",
      c.rough_bed ? "rough bed" : "flat floor", result.grains, result.worst_energy_ratio,
      result.rest_time_T, result.runout_over_width);
  return result;
}

void expect_rest(const CollapseCase& c) {
  const CollapseResult r = collapse(c);
  EXPECT_LT(r.worst_energy_ratio, kRestRatio);
  EXPECT_GT(r.rest_time_T, 0);
}

// EPSD, mu_r = 0.2 (measured: at rest from 5.8 (a = 1) and 6.2 (a = 4)
// sqrt(H/g), largest KE/(m g d) at the end 1e-14 and 5e-12; mu_r = 0.15 to
// 0.4 also pass). The constant model is not tested here: its regularisation
// needs a rolling velocity to carry a torque, so a grain held by rolling
// resistance creeps at about 8 h mu_r R N/I_r (0.1 to 1 mm/s, above the
// threshold: measured 7.6e-5 m g d at a = 1, mu_r = 0.3).
TEST(CollapseRest, DemFlatFloorWithRollingResistanceComesToRest) {
  expect_rest({.engine = "dem", .aspect = 1, .mu_r = 0.2, .epsd = true});
  expect_rest({.engine = "dem", .aspect = 4, .mu_r = 0.2, .epsd = true});
}

// Measured: at rest from 9.6 (a = 1) and 8.1 (a = 4) sqrt(H/g).
TEST(CollapseRest, DemRoughBedWithoutRollingResistanceComesToRest) {
  expect_rest({.engine = "dem", .aspect = 1, .mu_r = 0, .rough_bed = true});
  expect_rest({.engine = "dem", .aspect = 4, .mu_r = 0, .rough_bed = true});
}

TEST(CollapseRest, DemFlatFloorWithoutRollingResistanceIsStillMoving) {
  const CollapseResult r = collapse({.engine = "dem", .aspect = 4, .mu_r = 0});
  EXPECT_GT(r.worst_energy_ratio, kRestRatio);
}

}  // namespace
}  // namespace cosim::grain
