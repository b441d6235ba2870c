// Rolling resistance and rough beds: a dry column of discs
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

#include "collapse_rest_support.h"

namespace cosim::grain {
namespace {

using collapse_rest::collapse;
using collapse_rest::CollapseResult;
using collapse_rest::expect_rest;
using collapse_rest::kRestRatio;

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
