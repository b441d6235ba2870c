// The dry collapse of the spl07 sample by the LAMMPS engine against the
// custom DEM's with the same contact parameters (the reference): run-out
// and deposit height within 5 %, the front's settling time within 10 %, at
// 1 s (about 18 sqrt(H/g)).
#include "lammps_collapse_support.h"

namespace cosim::grain {
namespace {

using lammps_collapse::run_collapse;

TEST(LammpsCollapse, Spl07DryDepositMatchesTheDem) {
  const auto dem = run_collapse("dem", 1.0);
  const auto lammps = run_collapse("lammps", 1.0);
  std::printf("lammps/dem - 1: run-out %+.3e, height %+.3e, settling time %+.3e\n",
              lammps.runout / dem.runout - 1, lammps.height / dem.height - 1,
              lammps.settling_time / dem.settling_time - 1);
  EXPECT_NEAR(lammps.runout / dem.runout, 1.0, 0.05);
  EXPECT_NEAR(lammps.height / dem.height, 1.0, 0.05);
  EXPECT_NEAR(lammps.settling_time / dem.settling_time, 1.0, 0.10);
}

}  // namespace
}  // namespace cosim::grain
