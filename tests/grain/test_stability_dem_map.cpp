// The DEM stability map, reduced: small steps give the linear
// spring-dashpot's restitution e = exp(-pi alpha / sqrt(1 - alpha^2))
// (no clamping) within 1%, and steps past the critical step blow up. The
// map's verdicts are pinned by test_stability_dem_map_regression.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../../bench/stability_map_dem.h"

namespace cosim::stability_map {
namespace {

TEST(StabilityDemMap, SmallStepsGiveTheTheoreticalRestitution) {
  for (const double e : {0.1, 0.5, 0.9}) {
    const DemPoint p = dem_point(0.01, e);
    std::printf("e %.2f: measured %.6f (relative error %.2e)\n", e, p.measured_restitution,
                p.measured_restitution / e - 1);
    EXPECT_EQ(p.verdict, "stable");
    // 1%: the separation is detected one step late at most (1% of the critical step).
    EXPECT_NEAR(p.measured_restitution, e, 0.01 * e) << "e " << e;
    // A damped column only loses energy.
    EXPECT_LT(p.pile_energy_ratio, 1.0);
  }
}

// Reference: the central-difference (velocity Verlet) integration of a
// damped linear spring is stable only below 2/omega (sqrt(1 + alpha^2) -
// alpha) (Belytschko, Liu & Moran 2000, section 6.2). At 1.1 times that step
// the verdict is unstable whatever the restitution.
TEST(StabilityDemMap, StepsPastTheCriticalStepBlowUp) {
  for (const double e : {0.1, 0.5, 0.9}) EXPECT_EQ(dem_point(1.1, e).verdict, "unstable");
}

}  // namespace
}  // namespace cosim::stability_map
