// Standing gravity wave at h = 100 cells (the long variant, ctest label
// "long"): first mode, k h = 1, period within 1% of
// omega^2 = g k tanh(k h) and amplitude decay within 15% of 2 nu k^2.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

void check_standing_wave_at_depth_100(const std::string& op) {
  // g = 3e-5: 3 g h = 0.9% density variation over 100 cells. tau = 0.6, 5.5 periods.
  const lbm_test::StandingWaveResult r = lbm_test::run_standing_wave(op, 100, 3e-5, 0.6, 5.5);
  std::printf(
      "%s h=%g k=%.5f a=%.2f (ka=%.3f): period %.1f vs %.1f steps (%.3f%%), decay %.4e vs %.4e "
      "(%.2f%%), peak Mach %.4f, mass drift %.2e\n",
      op.c_str(), r.h, r.k, r.amplitude, r.k * r.amplitude, r.period, r.period_theory,
      100 * (r.period / r.period_theory - 1), r.decay_rate, r.decay_rate_theory,
      100 * (r.decay_rate / r.decay_rate_theory - 1), r.peak_mach, r.mass_drift);
  EXPECT_LE(r.k * r.amplitude, 0.05);
  EXPECT_GE(r.amplitude, 2.0);
  EXPECT_LE(r.peak_mach, 0.05);
  EXPECT_GE(r.crossings, 10);
  // Lamb (1932) art. 228: within 1% at h = 100 cells.
  EXPECT_NEAR(r.period / r.period_theory, 1.0, 0.01);
  // Lamb (1932) art. 348: 2 nu k^2, within 15%.
  EXPECT_NEAR(r.decay_rate / r.decay_rate_theory, 1.0, 0.15);
}

TEST(LbmStandingWaveLong, BgkPeriodAndDecayAtDepth100) {
  check_standing_wave_at_depth_100("BGK");
}
TEST(LbmStandingWaveLong, TrtPeriodAndDecayAtDepth100) {
  check_standing_wave_at_depth_100("TRT");
}

}  // namespace
}  // namespace cosim::fluid
