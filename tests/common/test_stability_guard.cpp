// The stability guard against the stability maps:
// every configuration the committed maps (docs/figures/stability_*.csv,
// written by scripts/stability_maps.py) show unstable is refused, and each
// refusal names the parameter and a stable alternative ("Fix: ...").
// The maps themselves are recomputed at a few points by
// tests/fluid/test_stability_maps.cpp and tests/grain/test_stability_dem_map.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scene_loader.h"
#include "stability_guard.h"
#include "units.h"

namespace cosim {
namespace {

using Row = std::map<std::string, std::string>;

std::vector<Row> read_csv(const std::string& name) {
  std::ifstream in(std::string(COSIM_SOURCE_DIR) + "/docs/figures/" + name);
  EXPECT_TRUE(in.good()) << name;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    Row row;
    size_t i = 0;
    for (std::string cell; std::getline(ls, cell, ',') && i < header.size(); ++i)
      row[header[i]] = cell;
    rows.push_back(row);
  }
  return rows;
}

// scenes/dam_break.pbtxt at the map point's operator, Mach number and tau
// (through the viscosity: tau - 1/2 = 3 nu dt/dx^2).
LoadedScene scene_at(const std::string& op, double tau, double mach) {
  const bool smagorinsky = op.find("Smagorinsky") != std::string::npos;
  const std::string base = op.substr(0, 3);
  const std::string path = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";
  std::vector<std::string> overrides = {
      "fluid.resolution.cells_per_reference=32", "fluid.resolution.mach=" + std::to_string(mach),
      "fluid.collision.op=" + base,
      std::string("fluid.collision.smagorinsky=") + (smagorinsky ? "true" : "false")};
  LoadedScene loaded = parse_scene(path, overrides);
  const LatticeUnits units = derive_lattice_units(loaded.scene);
  char nu[64];
  std::snprintf(nu, sizeof nu, "%.17g", (tau - 0.5) / 3.0 * units.dx * units.dx / units.dt);
  overrides.push_back(std::string("fluid.kinematic_viscosity=") + nu);
  loaded = parse_scene(path, overrides);
  EXPECT_NEAR(derive_lattice_units(loaded.scene).tau, tau, 1e-9 * tau);
  return loaded;
}

void expect_refused_with_fix(const GuardReport& report, const std::string& what) {
  ASSERT_FALSE(report.errors.empty()) << what << " passes the guard";
  for (const std::string& e : report.errors) {
    // "file:line: field.path: message ... Fix: ..."
    EXPECT_TRUE(e.find(": fluid.") != std::string::npos ||
                e.find(": grains.") != std::string::npos ||
                e.find(": coupling.") != std::string::npos)
        << e;
    EXPECT_NE(e.find("Fix:"), std::string::npos) << e;
  }
}

void expect_fluid_map_refused(const std::string& file) {
  const std::vector<Row> rows = read_csv(file);
  ASSERT_GT(rows.size(), 100u) << file;
  int unstable = 0, stable_passed = 0;
  for (const Row& r : rows) {
    const double tau = std::stod(r.at("tau")), mach = std::stod(r.at("mach"));
    const LoadedScene loaded = scene_at(r.at("operator"), tau, mach);
    const GuardReport report = run_stability_guard(loaded);
    const std::string what = file + ": " + r.at("operator") + " tau " + r.at("tau") + " Mach " +
                             r.at("mach") + " (" + r.at("verdict") + ")";
    if (r.at("verdict") == "unstable") {
      ++unstable;
      expect_refused_with_fix(report, what);
    } else if (report.errors.empty()) {
      ++stable_passed;
    }
  }
  std::printf("%s: %d unstable points, all refused; %d of %zu finite points pass\n", file.c_str(),
              unstable, stable_passed, rows.size() - unstable);
  EXPECT_GT(unstable, 0);
  // The guard is not a blanket refusal: it lets a good share of the working points through.
  EXPECT_GT(stable_passed, 30);
}

TEST(StabilityGuardMaps, RefusesEveryUnstableShearWavePoint) {
  expect_fluid_map_refused("stability_shear_wave.csv");
}
TEST(StabilityGuardMaps, RefusesEveryUnstableDamBreakPoint32) {
  expect_fluid_map_refused("stability_dam_break_32.csv");
}
TEST(StabilityGuardMaps, RefusesEveryUnstableDamBreakPoint64) {
  expect_fluid_map_refused("stability_dam_break_64.csv");
}

TEST(StabilityGuardMaps, RefusesEveryUnstableDemPoint) {
  // The dry collapse: for a dry scene the DEM step is max_dt_fraction times
  // the critical step, the map's abscissa.
  const std::vector<Row> rows = read_csv("stability_dem.csv");
  ASSERT_GT(rows.size(), 50u);
  int unstable = 0;
  for (const Row& r : rows) {
    const LoadedScene loaded =
        parse_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt",
                    {"grains.dem.max_dt_fraction=" + r.at("dt_fraction")});
    const DerivedParameters d = derive_parameters(loaded);
    // The run's step sits a relative 1e-9 under the limit (dem::run_step).
    EXPECT_NEAR(d.dem_dt / d.dem_critical_dt / std::stod(r.at("dt_fraction")), 1.0, 2e-9);
    const GuardReport report = run_stability_guard(loaded);
    if (r.at("verdict") == "unstable") {
      ++unstable;
      expect_refused_with_fix(report, "DEM dt fraction " + r.at("dt_fraction"));
      bool names_field = false;
      for (const auto& e : report.errors)
        names_field |= e.find("grains.dem.max_dt_fraction") != std::string::npos;
      EXPECT_TRUE(names_field);
    } else if (r.at("verdict") == "stable") {
      EXPECT_TRUE(report.errors.empty() ||
                  std::stod(r.at("dt_fraction")) > kGuardThresholds.dem_dt_fraction_error)
          << report.errors.front();
    }
  }
  EXPECT_GT(unstable, 0);
}

TEST(StabilityGuardMaps, TauRefusalOffersAlternativesThatPass) {
  // Plain TRT at tau - 1/2 = 0.008, Mach 0.1: refused (the dam-break maps
  // blow up at 3e-3 from Mach 0.3). The message proposes a Mach number, a
  // resolution, a viscosity and the subgrid model; each alone must pass.
  const LoadedScene loaded = scene_at("TRT", 0.508, 0.1);
  const GuardReport report = run_stability_guard(loaded);
  ASSERT_EQ(report.errors.size(), 1u);
  const std::string& e = report.errors.front();
  EXPECT_NE(e.find("fluid.kinematic_viscosity"), std::string::npos) << e;
  auto value_after = [&](const std::string& key) {
    const size_t at = e.find(key);
    EXPECT_NE(at, std::string::npos) << key << " in " << e;
    if (at == std::string::npos) return std::string("0");
    const size_t begin = at + key.size();
    const size_t end = e.find_first_of(" ,", begin);
    return e.substr(begin, end - begin);
  };
  const std::vector<std::string> fixes = {
      "fluid.resolution.mach=" + value_after("raise fluid.resolution.mach to "),
      "fluid.resolution.cells_per_reference=" +
          value_after("fluid.resolution.cells_per_reference >= "),
      "fluid.kinematic_viscosity=" + value_after("raise fluid.kinematic_viscosity to "),
      "fluid.collision.smagorinsky=true"};
  for (const std::string& fix : fixes) {
    std::vector<std::string> overrides = loaded.overrides;
    overrides.push_back(fix);
    const GuardReport fixed = run_stability_guard(
        parse_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt", overrides));
    EXPECT_TRUE(fixed.errors.empty()) << fix << ": " << fixed.errors.front();
  }
}

TEST(StabilityGuardMaps, WarnsWhenTheWaterRunsFasterThanTheTimeStepAssumes) {
  // The scene of tests/cli/stability_detector.sh: h0 a quarter of the water
  // column. It passes (the guard sizes dt on h0) but is warned about: the
  // front may reach Mach 0.25 sqrt(4) = 0.5.
  const std::string path = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";
  const LoadedScene loaded = parse_scene(path, {"fluid.h0=0.01425", "fluid.resolution.mach=0.25",
                                                "fluid.resolution.cells_per_reference=10"});
  const GuardReport report = run_stability_guard(loaded);
  EXPECT_TRUE(report.errors.empty());
  bool warned = false;
  for (const auto& w : report.warnings)
    warned |=
        w.find("fluid.h0") != std::string::npos && w.find("up to Mach 0.5") != std::string::npos;
  EXPECT_TRUE(warned);
  // The scene as written (h0 = the water depth) is not warned about.
  for (const auto& w : run_stability_guard(parse_scene(path, {})).warnings)
    EXPECT_EQ(w.find("fluid.h0"), std::string::npos) << w;
}

}  // namespace
}  // namespace cosim
