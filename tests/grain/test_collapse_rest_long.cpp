// The collapse-to-rest test of test_collapse_rest.cpp (criterion and
// reference there: every grain's KE below 1e-6 m_i g d_i at 10 sqrt(H/g)) on
// the dry_collapse scene's columns: L = 10 mm (about 110 and 450 grains at
// a = 1 and 4) and its k_n = 5e5 N/m per m, with k_t = 1e5 (label long).
#include <gtest/gtest.h>

#include "collapse_rest_support.h"

namespace cosim::grain {
namespace {

using collapse_rest::expect_rest;

TEST(CollapseRestLong, DemFlatFloorWithRollingResistanceComesToRest) {
  for (double aspect : {1.0, 4.0}) {
    expect_rest({.engine = "dem",
                 .aspect = aspect,
                 .mu_r = 0.2,
                 .epsd = true,
                 .width = 0.010,
                 .k_n = 5e5,
                 .k_t = 1e5});
  }
}

TEST(CollapseRestLong, DemRoughBedWithoutRollingResistanceComesToRest) {
  for (double aspect : {1.0, 4.0}) {
    expect_rest({.engine = "dem",
                 .aspect = aspect,
                 .mu_r = 0,
                 .rough_bed = true,
                 .width = 0.010,
                 .k_n = 5e5,
                 .k_t = 1e5});
  }
}

}  // namespace
}  // namespace cosim::grain
