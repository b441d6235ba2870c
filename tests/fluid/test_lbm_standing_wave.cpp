// Standing gravity wave in a closed tank with free-slip walls and bed,
// first mode, k h = 1, at h = 50 cells.
#include <gtest/gtest.h>

#include <cstdio>

#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

void check_standing_wave(const std::string& op) {
  // g = 6e-5: 3 g h = 0.9% density variation over the depth (weak compressibility).
  // tau = 0.6 (>= 0.55), 6 periods.
  const lbm_test::StandingWaveResult r = lbm_test::run_standing_wave(op, 50, 6e-5, 0.6, 6.0);
  std::printf(
      "%s h=%g k=%.5f a=%.2f (ka=%.3f) tau=%.3f: period %.1f vs %.1f steps (%.3f%%), decay %.4e vs "
      "%.4e per step (%.2f%%), peak Mach %.4f, crossings %d, mass drift %.2e\n",
      op.c_str(), r.h, r.k, r.amplitude, r.k * r.amplitude, r.tau, r.period, r.period_theory,
      100 * (r.period / r.period_theory - 1), r.decay_rate, r.decay_rate_theory,
      100 * (r.decay_rate / r.decay_rate_theory - 1), r.peak_mach, r.crossings, r.mass_drift);
  // The case: small amplitude, low Mach, at least five periods.
  EXPECT_LE(r.k * r.amplitude, 0.05);
  EXPECT_GE(r.amplitude, 2.0);
  EXPECT_LE(r.peak_mach, 0.05);
  EXPECT_GE(r.crossings, 10);  // at least 5 periods measured
  // Linear theory, omega^2 = g k tanh(k h) (Lamb 1932, art. 228): measured
  // +0.41% at h = 50 cells (both operators); within 1%.
  EXPECT_NEAR(r.period / r.period_theory, 1.0, 0.01);
  // Viscous decay of the amplitude, 2 nu k^2 (Lamb 1932, art. 348): measured
  // -9.8% (BGK) and -10.0% (TRT); within 15%.
  EXPECT_NEAR(r.decay_rate / r.decay_rate_theory, 1.0, 0.15);
}

TEST(LbmStandingWave, BgkPeriodAndDecayAtDepth50) {
  check_standing_wave("BGK");
}
TEST(LbmStandingWave, TrtPeriodAndDecayAtDepth50) {
  check_standing_wave("TRT");
}

}  // namespace
}  // namespace cosim::fluid
