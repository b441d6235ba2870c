// A tank at rest, initialised hydrostatically, stays at rest (issue 3,
// validation 5): after 10,000 steps the peak speed is at most 1e-3 sqrt(g h),
// at the lattice gravity, depth and tau of the dam-break test scene.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_model.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

void expect_tank_stays_at_rest(const std::string& op) {
  // Same lattice as the dam break (40 cells per h0 = 0.1 m, Mach 0.1), in a
  // tank 0.1 m wide, water h0 deep over the whole width.
  std::string text = lbm_test::dam_break_scene_text(op, 40, "DOUBLE", 0.1, 0.15);
  scene::Scene scene = lbm_test::parse_scene(text);
  scene.mutable_fluid()->mutable_water(0)->set_x1(0.1);
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  for (int s = 0; s < 10000; ++s) model->step();
  const FluidDiagnostics d = model->diagnostics();
  const double sqrt_gh = std::sqrt(units.gravity * units.h0);
  ::testing::Test::RecordProperty("peak_velocity_over_sqrt_gh",
                                  std::to_string(d.peak_velocity / sqrt_gh));
  std::printf("%s: tau=%.6f g_lattice=%.4g peak u/sqrt(gh)=%.3e drift=%.3e\n", op.c_str(),
              units.tau, units.g_lattice, d.peak_velocity / sqrt_gh,
              (d.total_mass - d.initial_mass) / d.initial_mass);
  ASSERT_TRUE(d.finite);
  // Issue 3 validation 5: at most 1e-3 sqrt(g h) after 10,000 steps.
  EXPECT_LE(d.peak_velocity, 1e-3 * sqrt_gh);
}

TEST(LbmRest, BgkTankStaysAtRest) {
  expect_tank_stays_at_rest("BGK");
}
TEST(LbmRest, TrtTankStaysAtRest) {
  expect_tank_stays_at_rest("TRT");
}

}  // namespace
}  // namespace cosim::fluid
