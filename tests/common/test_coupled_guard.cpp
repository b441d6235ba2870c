// The stability guard's coupled refusal (docs/stability.md,
// "Coupled map"): the force held over the DEM sub-steps (coupling.force HOLD)
// with grains lighter than 2.5 times the fluid, or than 5 times under 4.5
// cells of hydraulic radius, where the coupled map (docs/figures/stability_coupled.csv) blows up.
// The refusal names the field and the stable alternative; the map's stable
// settings pass. Every unstable point of the committed map is refused.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "scene_loader.h"
#include "stability_guard.h"

namespace {

std::vector<std::string> coupled_refusals(double density, const std::string& force, int cells,
                                          int substeps = 20) {
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt";
  // Parsed only: load_scene would throw on the refusal this test looks for.
  const auto loaded = cosim::parse_scene(
      scene, {"grains.grain_file=two_grains.csv", "domain.length=0.012", "fluid.water[0].x1=0.012",
              "fluid.resolution.cells_per_reference=" + std::to_string(cells),
              "coupling.hydraulic_radius_factor=0.75", "run.end.seconds=0.03",
              "grains.material.density=" + std::to_string(density),
              "coupling.substeps=" + std::to_string(substeps), "coupling.force=" + force});
  const auto report = cosim::run_stability_guard(loaded);
  std::vector<std::string> found;
  for (const auto& e : report.errors)
    if (e.find("coupling.force") != std::string::npos) found.push_back(e);
  return found;
}

TEST(CoupledGuard, RefusesHeldForceOnLightSmallGrains) {
  // Map points 1010 and 2500 kg/m^3 with HOLD at 8 cells per diameter
  // (3 cells of hydraulic radius): unstable.
  for (const double density : {1010.0, 2500.0}) {
    const auto found = coupled_refusals(density, "HOLD", 8);
    ASSERT_EQ(found.size(), 1u) << density;
    EXPECT_NE(found[0].find("AVERAGE_TWO_STEPS"), std::string::npos) << found[0];
    EXPECT_NE(found[0].find("settling_grain.pbtxt:"), std::string::npos) << found[0];
  }
  // 1200 kg/m^3 with HOLD blew up at 16 cells per diameter as well (6 cells
  // of hydraulic radius, a one-off run beside the map): below a ratio of 2.5
  // the refusal does not depend on the resolution.
  EXPECT_EQ(coupled_refusals(1200, "HOLD", 16).size(), 1u);
}

TEST(CoupledGuard, LeavesTheMapsStableSettingsAlone) {
  // Stable in the map: 5000 kg/m^3 with HOLD; AVERAGE_TWO_STEPS at 1010.
  EXPECT_TRUE(coupled_refusals(5000, "HOLD", 8).empty());
  EXPECT_TRUE(coupled_refusals(1010, "AVERAGE_TWO_STEPS", 8).empty());
  // 12 cells per diameter, 4.5 cells of hydraulic radius: HOLD ran stable
  // at 2500 kg/m^3 (docs/stability.md).
  EXPECT_TRUE(coupled_refusals(2500, "HOLD", 12).empty());
}

TEST(CoupledGuard, RefusesEveryUnstablePointOfTheCommittedMap) {
  // docs/figures/stability_coupled.csv (scripts/coupled_stability_map.py):
  // two discs at 8 cells per diameter and kappa 0.75, as coupled_refusals builds them.
  std::ifstream in(std::string(COSIM_SOURCE_DIR) + "/docs/figures/stability_coupled.csv");
  ASSERT_TRUE(in) << "docs/figures/stability_coupled.csv";
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line.rfind("density,ratio,substeps,force,exit,class", 0), 0u) << line;
  int unstable = 0, stable_passed = 0;
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string density, ratio, substeps, force, exit_code, verdict;
    std::getline(fields, density, ',');
    std::getline(fields, ratio, ',');
    std::getline(fields, substeps, ',');
    std::getline(fields, force, ',');
    std::getline(fields, exit_code, ',');
    std::getline(fields, verdict, ',');
    const std::string what = density + " kg/m^3, " + substeps + " sub-steps, " + force;
    const auto refused = coupled_refusals(std::stod(density), force, 8, std::stoi(substeps));
    if (verdict == "unstable") {
      ++unstable;
      ASSERT_EQ(refused.size(), 1u) << what << " is unstable in the map but passes the guard";
      EXPECT_NE(refused[0].find("Fix: coupling.force AVERAGE_TWO_STEPS"), std::string::npos)
          << refused[0];
    } else if (verdict == "stable" && refused.empty()) {
      ++stable_passed;
    }
  }
  std::printf("coupled map: %d unstable points, all refused; %d stable points pass\n", unstable,
              stable_passed);
  EXPECT_EQ(unstable, 27);       // the committed map's count; a new map must be checked again
  EXPECT_GE(stable_passed, 30);  // every AVERAGE_TWO_STEPS point
}

}  // namespace
