// Wet-bed dam break against the 1D shallow-water model at 40 cells per h_l
// (long variant, ctest label "long"): same case and
// criteria as test_lbm_wet_dam_break.cpp at twice the resolution.
#include <gtest/gtest.h>

#include "test_lbm_wet_dam_break.h"

namespace cosim::fluid {
namespace {

// nu = 1e-4 m^2/s as in the fast variant (tau = 0.507 at this resolution).
TEST(LbmWetDamBreakLong, TrtMatchesShallowWaterAt40CellsPerDepth) {
  lbm_test::compare_with_shallow_water("TRT", 40, 1e-4);
}
TEST(LbmWetDamBreakLong, BgkMatchesShallowWaterAt40CellsPerDepth) {
  lbm_test::compare_with_shallow_water("BGK", 40, 1e-4);
}

}  // namespace
}  // namespace cosim::fluid
