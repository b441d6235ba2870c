// Regenerates the paper's five samples (about a minute on one core) and
// checks that they come to rest at one packing fraction. Label "long": not in the default ctest
// run.
#include <gtest/gtest.h>

#include <algorithm>

#include "sample_generation.h"

namespace cosim::grain {
namespace {

// The five samples share one packing fraction within 0.01 (the paper's
// samples share one), that of random close packing, each at rest (mean kinetic energy per grain
// below 1e-8 m g d, the threshold of generate_sample); the same parameters as grain_make_samples.
TEST(PaperSamplesLong, FiveSamplesReachOnePackingFractionAtRest) {
  const int counts[] = {229, 275, 316, 360, 407};
  const CompactionSettings settings;
  std::vector<double> fractions;
  for (int k = 0; k < 5; ++k) {
    ColumnSpecification column;
    column.count = counts[k];
    column.width = 10e-3;
    column.distribution = {.a = 2, .b = 2, .d_min = 0.8e-3, .d_max = 1.2e-3};
    column.seed = 20070101 + static_cast<uint64_t>(k);
    const GrainSample sample = generate_sample(column, settings);
    std::printf("N=%d packing_fraction=%.4f kinetic_energy_ratio=%.3g hc=%.5f m\n", counts[k],
                sample.packing_fraction, sample.kinetic_energy_ratio, sample.height);
    EXPECT_LT(sample.kinetic_energy_ratio, settings.rest_energy_ratio);
    fractions.push_back(sample.packing_fraction);
  }
  const auto [lo, hi] = std::minmax_element(fractions.begin(), fractions.end());
  EXPECT_LT(*hi - *lo, 0.01);
  // Reference: random close packing of discs in 2D, 0.82 +- 0.02 (Berryman
  // 1983, Phys. Rev. A 28, 1053), the reference's own spread as tolerance.
  for (const double fraction : fractions) EXPECT_NEAR(fraction, 0.82, 0.02);
}

}  // namespace
}  // namespace cosim::grain
