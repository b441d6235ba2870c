// Fast variant of test_lammps_collapse_long.cpp: the spl07 dry collapse to
// 0.1 s, mid-collapse, by LAMMPS against the DEM (reference). Measured: the
// front (column width plus run-out) -8.3 % (39.0 mm against 42.5 mm), the
// pile's height -6.5 %: LAMMPS's collapse runs slower at first, as its
// dashpot dissipates more per impact at this step (test_lammps_engine.cpp),
// and ends within 3.3 % (the long test). Within 10 %.
#include "lammps_collapse_support.h"

namespace cosim::grain {
namespace {

using lammps_collapse::run_collapse;

TEST(LammpsCollapse, Spl07DryMidCollapseIsCloseToTheDem) {
  const auto dem = run_collapse("dem", 0.1);
  const auto lammps = run_collapse("lammps", 0.1);
  const double width = 0.010;
  const double front_ratio = (width + lammps.runout) / (width + dem.runout);
  std::printf("lammps/dem - 1 at 0.1 s: front %+.3e, height %+.3e\n", front_ratio - 1,
              lammps.height / dem.height - 1);
  EXPECT_NEAR(front_ratio, 1.0, 0.10);
  EXPECT_NEAR(lammps.height / dem.height, 1.0, 0.10);
}

}  // namespace
}  // namespace cosim::grain
