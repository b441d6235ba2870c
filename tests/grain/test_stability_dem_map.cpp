// The DEM stability map (issue 9), reduced: the committed map
// (docs/figures/stability_dem.csv, scripts/stability_maps.py) is what the
// map code computes today at the points recomputed here, small steps give the
// linear spring-dashpot's restitution e = exp(-pi alpha / sqrt(1 - alpha^2))
// (GUIDE section 3, no clamping) within 1%, and steps past the critical step
// blow up.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "../../bench/stability_map_dem.h"

namespace cosim::stability_map {
namespace {

std::string committed_verdict(double fraction, double e) {
  std::ifstream in(std::string(COSIM_SOURCE_DIR) + "/docs/figures/stability_dem.csv");
  EXPECT_TRUE(in.good());
  std::string line;
  std::getline(in, line);  // dt_fraction,restitution,alpha,verdict,...
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string f, r, a, verdict;
    std::getline(ls, f, ',');
    std::getline(ls, r, ',');
    std::getline(ls, a, ',');
    std::getline(ls, verdict, ',');
    if (std::fabs(std::stod(f) - fraction) < 1e-9 && std::fabs(std::stod(r) - e) < 1e-9)
      return verdict;
  }
  return "missing";
}

TEST(StabilityDemMap, SmallStepsGiveTheTheoreticalRestitution) {
  for (const double e : {0.1, 0.5, 0.9}) {
    const DemPoint p = dem_point(0.01, e);
    EXPECT_EQ(p.verdict, "stable");
    // 1%: the separation is detected one step late at most (1% of the critical step).
    EXPECT_NEAR(p.measured_restitution, e, 0.01 * e) << "e " << e;
    // A damped column only loses energy.
    EXPECT_LT(p.pile_energy_ratio, 1.0);
  }
}

TEST(StabilityDemMap, PointsMatchTheCommittedMap) {
  const double points[][2] = {{0.1, 0.5}, {0.3, 0.3}, {0.5, 0.1}, {0.9, 0.9}, {1.3, 0.5}};
  for (const auto& [fraction, e] : points) {
    const DemPoint p = dem_point(fraction, e);
    std::printf("dt/dt_crit %.2f e %.2f: %s, measured e %.4g, column energy ratio %.3g %s\n",
                fraction, e, p.verdict.c_str(), p.measured_restitution, p.pile_energy_ratio,
                p.reason.c_str());
    EXPECT_EQ(committed_verdict(fraction, e), p.verdict) << fraction << " " << e;
  }
  // Past the critical step nothing survives.
  for (const double e : {0.1, 0.5, 0.9}) EXPECT_EQ(dem_point(1.1, e).verdict, "unstable");
}

}  // namespace
}  // namespace cosim::stability_map
