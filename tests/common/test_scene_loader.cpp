// Scene loading: overrides by field path, error locations, the guard.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "scene_loader.h"
#include "scene_validation.h"
#include "stability_guard.h"

namespace {

constexpr const char* kScene = R"(name: "s"
domain { length: 0.2 height: 0.1 }
fluid {
  density: 1000
  kinematic_viscosity: 1e-6
  h0: 0.05
  water { x0: 0 x1: 0.05 y0: 0 y1: 0.05 }
  resolution { cells_per_reference: 20 }
  collision { op: TRT smagorinsky: true }
}
run { end { T: 1 } }
outputs { probes { name: "a" kind: TOTAL_MASS } probes { name: "b" kind: WATER_DEPTH x: 0.1 } }
)";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const cosim::BadInput& e) {
    return e.what();
  }
  return "";
}

TEST(SceneLoader, OverridesSetNestedScalarsEnumsAndListEntries) {
  auto loaded = cosim::parse_scene_text(
      kScene, "s.pbtxt",
      {"fluid.resolution.mach=0.05", "fluid.collision.op=BGK", "outputs.probes[1].x=0.15",
       "run.end.T=2.5", "name=renamed", "fluid.collision.smagorinsky=false"});
  EXPECT_DOUBLE_EQ(loaded.scene.fluid().resolution().mach(), 0.05);
  EXPECT_EQ(loaded.scene.fluid().collision().op(), cosim::scene::BGK);
  EXPECT_DOUBLE_EQ(loaded.scene.outputs().probes(1).x(), 0.15);
  EXPECT_DOUBLE_EQ(loaded.scene.run().end().t(), 2.5);
  EXPECT_EQ(loaded.scene.name(), "renamed");
  EXPECT_FALSE(loaded.scene.fluid().collision().smagorinsky());
}

TEST(SceneLoader, BadOverridesNameTheProblem) {
  cosim::scene::Scene scene;
  EXPECT_NE(error_of([&] { cosim::apply_override(scene, "fluid.nope=1"); }).find("'nope'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { cosim::apply_override(scene, "fluid.density"); }).find("path=value"),
            std::string::npos);
  EXPECT_NE(error_of([&] { cosim::apply_override(scene, "fluid=1"); }).find("is a message"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              cosim::apply_override(scene, "fluid.shallow_water_cells=1.5");
            }).find("an integer"),
            std::string::npos);
  EXPECT_NE(
      error_of([&] { cosim::apply_override(scene, "outputs.probes[1].x=1"); }).find("out of range"),
      std::string::npos);
}

// An index one past the end appends an entry (a gauge added to a scene for a
// parametric run); the next lines fill it in; two past the end is an error.
TEST(SceneLoader, OverrideOnePastTheEndAppendsAListEntry) {
  auto loaded = cosim::parse_scene_text(
      kScene, "s.pbtxt",
      {"outputs.probes[2].name=c", "outputs.probes[2].kind=WATER_DEPTH", "outputs.probes[2].x=0.18",
       "fluid.water[1].x0=0.15", "fluid.water[1].x1=0.2", "fluid.water[1].y1=0.01"});
  ASSERT_EQ(loaded.scene.outputs().probes_size(), 3);
  EXPECT_EQ(loaded.scene.outputs().probes(2).name(), "c");
  EXPECT_EQ(loaded.scene.outputs().probes(2).kind(), cosim::scene::WATER_DEPTH);
  EXPECT_DOUBLE_EQ(loaded.scene.outputs().probes(2).x(), 0.18);
  EXPECT_DOUBLE_EQ(loaded.scene.outputs().probes(1).x(), 0.1);
  ASSERT_EQ(loaded.scene.fluid().water_size(), 2);
  EXPECT_DOUBLE_EQ(loaded.scene.fluid().water(1).x1(), 0.2);
  cosim::scene::Scene scene;
  EXPECT_NE(error_of([&] {
              cosim::apply_override(scene, "outputs.probes[1].x=1");
            }).find("index 0 appends one"),
            std::string::npos);
  EXPECT_EQ(scene.outputs().probes_size(), 0);
}

TEST(SceneLoader, SemanticErrorsNameTheLineOfTheField) {
  auto loaded = cosim::parse_scene_text(kScene, "s.pbtxt", {"fluid.kinematic_viscosity=-1"});
  const std::string message = error_of([&] { cosim::validate_scene(loaded); });
  // The viscosity is written on line 5 of kScene.
  EXPECT_NE(message.find("s.pbtxt:5: fluid.kinematic_viscosity: must be positive"),
            std::string::npos)
      << message;
  EXPECT_EQ(loaded.locate("outputs.probes[1].x"), "s.pbtxt:12");
  EXPECT_EQ(loaded.locate("grains.engine"), "s.pbtxt");
}

TEST(SceneLoader, SyntaxErrorsGiveLineAndColumn) {
  const std::string message =
      error_of([&] { cosim::parse_scene_text("name: \"x\"\ndomain { length 1 }\n", "bad.pbtxt"); });
  EXPECT_NE(message.find("bad.pbtxt:2:17: syntax error"), std::string::npos) << message;
}

TEST(StabilityGuard, RefusesPlainBgkNearHalfButAcceptsTrtWithSmagorinsky) {
  auto ok = cosim::parse_scene_text(kScene, "s.pbtxt");
  EXPECT_TRUE(cosim::run_stability_guard(ok).errors.empty());
  auto bgk = cosim::parse_scene_text(
      kScene, "s.pbtxt", {"fluid.collision.op=BGK", "fluid.collision.smagorinsky=false"});
  const auto report = cosim::run_stability_guard(bgk);
  ASSERT_EQ(report.errors.size(), 1u);
  EXPECT_NE(report.errors[0].find("stable margin"), std::string::npos);
  EXPECT_NE(report.errors[0].find("Fix:"), std::string::npos);
}

TEST(StabilityGuard, MachAndHydrostaticThresholdsFollowTheTable) {
  const auto& t = cosim::kGuardThresholds;
  // Mach 0.2: between warning and error.
  auto warn = cosim::parse_scene_text(kScene, "s.pbtxt", {"fluid.resolution.mach=0.2"});
  auto report = cosim::run_stability_guard(warn);
  EXPECT_TRUE(report.errors.empty());
  EXPECT_FALSE(report.warnings.empty());
  // Hydrostatic variation is Ma^2/4 on the dry-front speed: 0.35^2/4 = 3.06% > 3%.
  auto refuse = cosim::parse_scene_text(kScene, "s.pbtxt", {"fluid.resolution.mach=0.35"});
  report = cosim::run_stability_guard(refuse);
  EXPECT_EQ(report.errors.size(), 2u);
  EXPECT_GT(0.35, t.mach_error);
}

TEST(StabilityGuard, DemCriticalStepMatchesTheLinearSpringDashpotFormula) {
  // omega = sqrt(k/m); undamped: 2/omega.
  EXPECT_NEAR(cosim::dem_critical_time_step(100.0, 1.0, 0.0), 0.2, 1e-15);
  // alpha = 0.5: 2/omega*(sqrt(1.25) - 0.5).
  EXPECT_NEAR(cosim::dem_critical_time_step(100.0, 1.0, 0.5), 0.2 * (std::sqrt(1.25) - 0.5), 1e-15);
}

}  // namespace
