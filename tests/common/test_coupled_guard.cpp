// The stability guard's coupled warning (issue 9, docs/stability.md,
// "Coupled map"): the force held over the DEM sub-steps (coupling.force HOLD)
// with grains lighter than 2.5 times the fluid, or than 5 times under 4.5
// cells of hydraulic radius, where the coupled map (docs/figures/stability_coupled.csv) blows up
// at every runnable sub-step count. The warning names the field and the
// stable alternative; the map's stable settings get no such warning.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scene_loader.h"
#include "stability_guard.h"

namespace {

std::vector<std::string> coupled_warnings(double density, const std::string& force, int cells) {
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt";
  const auto loaded = cosim::load_scene(
      scene, {"grains.grain_file=two_grains.csv", "domain.length=0.012", "fluid.water[0].x1=0.012",
              "fluid.resolution.cells_per_reference=" + std::to_string(cells),
              "coupling.hydraulic_radius_factor=0.75", "run.end.seconds=0.03",
              "grains.material.density=" + std::to_string(density), "coupling.substeps=20",
              "coupling.force=" + force});
  const auto report = cosim::run_stability_guard(loaded);
  EXPECT_TRUE(report.errors.empty()) << report.errors.front();
  std::vector<std::string> found;
  for (const auto& w : report.warnings)
    if (w.find("coupling.force") != std::string::npos) found.push_back(w);
  return found;
}

TEST(CoupledGuard, WarnsAboutHeldForceOnLightSmallGrains) {
  // Map points 1010 and 2500 kg/m^3 with HOLD at 8 cells per diameter
  // (3 cells of hydraulic radius): unstable.
  for (const double density : {1010.0, 2500.0}) {
    const auto found = coupled_warnings(density, "HOLD", 8);
    ASSERT_EQ(found.size(), 1u) << density;
    EXPECT_NE(found[0].find("AVERAGE_TWO_STEPS"), std::string::npos) << found[0];
    EXPECT_NE(found[0].find("settling_grain.pbtxt:"), std::string::npos) << found[0];
  }
  // 1200 kg/m^3 with HOLD blew up at 16 cells per diameter as well (6 cells
  // of hydraulic radius, a one-off run beside the map): below a ratio of 2.5
  // the warning does not depend on the resolution.
  EXPECT_EQ(coupled_warnings(1200, "HOLD", 16).size(), 1u);
}

TEST(CoupledGuard, LeavesTheMapsStableSettingsAlone) {
  // Stable in the map: 5000 kg/m^3 with HOLD; AVERAGE_TWO_STEPS at 1010.
  EXPECT_TRUE(coupled_warnings(5000, "HOLD", 8).empty());
  EXPECT_TRUE(coupled_warnings(1010, "AVERAGE_TWO_STEPS", 8).empty());
  // 12 cells per diameter, 4.5 cells of hydraulic radius: HOLD ran stable
  // at 2500 kg/m^3 (docs/stability.md).
  EXPECT_TRUE(coupled_warnings(2500, "HOLD", 12).empty());
}

}  // namespace
