// Angle of repose against rolling resistance: a heap of
// discs poured from a point onto a rough bed (grain_service/experiments/repose.h)
// stands at an angle that increases monotonically with mu_r.
//
// Reference: the trend, not a value. 2D disc heaps without rolling
// resistance stand at about 20 degrees, and rolling resistance raises the
// angle (e.g. Zhou et al. 1999, Ai et al. 2011, for 3D spheres). The mean of
// two seeds per value (250 grains each) is used; the fit is checked too
// (rms residual under one mean diameter, both flanks fitted).
// Measured with the EPSD model: 20.3, 23.7 and 33.1 degrees for
// mu_r = 0, 0.1 and 0.3 (docs/grains.md has the chart, with 600 grains).
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "repose.h"

namespace cosim::grain {
namespace {

double mean_angle(double mu_r) {
  HeapSettings settings;
  settings.grains = 250;
  settings.contact.mu_r = mu_r;
  settings.contact.rolling_model = RollingModel::kEpsd;
  double sum = 0;
  for (uint64_t seed : {1u, 2u}) {
    settings.seed = seed;
    const HeapResult r = pour_heap(settings);
    std::printf(
        "mu_r=%g seed=%d: angle %.2f deg, fit rms %.2e m over %d bins, peak %.2e m, "
        "max speed %.2e m/s, lost %d\n",
        mu_r, static_cast<int>(seed), r.angle_deg, r.fit_rms, r.fit_bins, r.peak_height,
        r.max_speed, r.lost);
    EXPECT_GT(r.fit_bins, 10);
    EXPECT_LT(r.fit_rms, 1e-3);  // one mean diameter
    EXPECT_EQ(r.lost, 0);
    sum += r.angle_deg;
  }
  return sum / 2;
}

TEST(Repose, AngleIncreasesWithRollingResistance) {
  const std::vector<double> mu_r = {0.0, 0.1, 0.3};
  std::vector<double> angle;
  for (double m : mu_r) angle.push_back(mean_angle(m));
  for (std::size_t k = 0; k < mu_r.size(); ++k) {
    std::printf("mu_r=%g: mean repose angle %.2f deg\n", mu_r[k], angle[k]);
  }
  for (std::size_t k = 1; k < mu_r.size(); ++k) EXPECT_GT(angle[k], angle[k - 1]);
  // Discs without rolling resistance: a low angle, 20 +- 5 degrees (measured
  // 20.3). The band is that wide because the reference is an approximate
  // value, not a measurement of this friction and size spread; the trend
  // above is the validation.
  EXPECT_GT(angle[0], 15.0);
  EXPECT_LT(angle[0], 25.0);
}

}  // namespace
}  // namespace cosim::grain
