// A tank at rest, initialised hydrostatically, stays at rest: after 10,000
// steps the peak speed is at most 1e-7 sqrt(g h),
// at the lattice gravity, depth and tau of the dam-break scene. The tank is
// scenes/tank_at_rest.pbtxt (h0 = 0.057 m at 60 cells, Mach 0.1 on
// 2 sqrt(g h0), water: the lattice of scenes/dam_break.pbtxt), run with each
// operator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_model.h"
#include "scene_loader.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

void expect_tank_stays_at_rest(scene::CollisionOperator op) {
  scene::Scene scene =
      cosim::parse_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/tank_at_rest.pbtxt", {}).scene;
  scene.mutable_fluid()->mutable_collision()->set_op(op);
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  for (int s = 0; s < 10000; ++s) model->step();
  const FluidDiagnostics d = model->diagnostics();
  const double sqrt_gh = std::sqrt(units.gravity * units.h0);
  std::printf("%s: %dx%d, tau=%.6f g_lattice=%.4g, peak u/sqrt(gh)=%.3e, mass drift=%.3e\n",
              model->description().c_str(), units.nx, units.ny, units.tau, units.g_lattice,
              d.peak_velocity / sqrt_gh, (d.total_mass - d.initial_mass) / d.initial_mass);
  ASSERT_TRUE(d.finite);
  // Reference: hydrostatic equilibrium, u = 0. The requirement is 1e-3
  // sqrt(g h) after 10,000 steps; the initialisation leaves far less
  // (measured 2.9e-9 with BGK, 3.5e-9 with TRT). That residue is round-off,
  // which the kernel's host-specific vectorisation (-march=native) moves from
  // one CPU to another, so the bound is 1e-7 rather than three times it.
  EXPECT_LE(d.peak_velocity, 1e-7 * sqrt_gh);
}

TEST(LbmRest, BgkTankStaysAtRest) {
  expect_tank_stays_at_rest(scene::BGK);
}
TEST(LbmRest, TrtTankStaysAtRest) {
  expect_tank_stays_at_rest(scene::TRT);
}

}  // namespace
}  // namespace cosim::fluid
