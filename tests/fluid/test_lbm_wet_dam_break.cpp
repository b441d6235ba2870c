// 2D free-surface LBM against the 1D shallow-water model (the paper's
// first validation): a long wet-bed dam break on a
// free-slip bed, h_r/h_l = 0.5, length 48 h_l, 20 cells per h_l, dam 20 h_l
// from the left wall. At T = 5, 10 and 15 (before any reflection) the mean
// plateau depth between the rarefaction and the bore is within 2% of the
// shallow-water value and the bore position within 3%. The 2D bore is
// undular, so both are means (defined once, for both models, in
// test_lbm_wet_dam_break.h): the plateau is averaged over the span between
// Stoker's rarefaction tail and bore less 1 h_l at each end, and the bore
// position is that of the step of the 1D plateau's height holding the same
// volume above h_r right of the rarefaction tail.
#include <gtest/gtest.h>

#include "test_lbm_wet_dam_break.h"

namespace cosim::fluid {
namespace {

// nu = 1e-4 m^2/s (tau = 0.5035, Re = sqrt(g h_l) h_l/nu = 990). The
// shallow-water comparison does not depend on the viscosity at this Reynolds
// number (inviscid reference, free-slip bed); water's is below.
TEST(LbmWetDamBreak, TrtMatchesShallowWater) {
  lbm_test::compare_with_shallow_water("TRT", 20, 1e-4);
}
TEST(LbmWetDamBreak, BgkMatchesShallowWater) {
  lbm_test::compare_with_shallow_water("BGK", 20, 1e-4);
}

// Water, nu = 1e-6 m^2/s (tau = 0.500035). With Lambda = 1/4 alone TRT's
// odd relaxation time is tau- = 7,143: the odd moments the free surface
// disturbs every step barely relax and pile up as surface noise. The peak
// Mach number over all steps then reached 0.40 by T = 10 and 0.54 by T = 15
// (the scene's design is 0.1 on 0.99 m/s; unbounded, such runs went unstable
// near T = 13). With tau- bounded at 1.5 it stays at 0.139; the bound below,
// 0.15, is the design's 0.1 plus 50% for the bore's crests. The plateau
// holds to 2% (measured -0.50%, -0.02%, +0.01% at T = 5, 10, 15); the
// bore's volume measure is only reported (-2.3%, -1.9%, -1.8%): the rougher
// surface moves the 2D column heights by 1-2% of h_r, and the volume follows.
TEST(LbmWetDamBreak, TrtAtWaterViscosityWithBoundedOddRelaxationStaysQuiet) {
  const double peak_mach =
      lbm_test::compare_with_shallow_water("TRT", 20, 1e-6, "trt_max_tau_minus: 1.5", false);
  EXPECT_LT(peak_mach, 0.15);
}

}  // namespace
}  // namespace cosim::fluid
