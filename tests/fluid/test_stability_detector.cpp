// The runtime detector, in process: a run stops
// within 100 steps of the first non-finite value, negative density or Mach
// number over 0.5, with a RunFailure naming the step, the cell (x, y) and the
// quantity. The unstable run is the dry dam break of scenes/dam_break.pbtxt
// at a point the stability map shows unstable (plain BGK, tau - 1/2 = 1e-3,
// Mach 0.6, 16 cells per h0); the guard would refuse it, but the engine and
// the fluid model do not consult the guard. The advice that ends the
// message names what the scene can still change.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "bad_input.h"
#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "scene_loader.h"
#include "scene_setup.h"
#include "stability_guard.h"
#include "units.h"

namespace cosim::fluid {
namespace {

// tau from the viscosity: nu = (tau - 1/2)/3 dx^2/dt.
scene::Scene unstable_scene(double margin, double mach, const std::string& op,
                            bool smagorinsky = false) {
  scene::Scene scene =
      cosim::parse_scene(
          std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt",
          {"fluid.resolution.cells_per_reference=16",
           "fluid.resolution.mach=" + std::to_string(mach), "fluid.collision.op=" + op,
           std::string("fluid.collision.smagorinsky=") + (smagorinsky ? "true" : "false")})
          .scene;
  const LatticeUnits units = derive_lattice_units(scene);
  const double nu = scene.fluid().kinematic_viscosity();
  const double nu_wanted = margin / 3.0 * units.dx * units.dx / units.dt;
  scene.mutable_fluid()->set_kinematic_viscosity(nu_wanted);
  EXPECT_NEAR(derive_lattice_units(scene).tau, 0.5 + margin, 1e-9) << nu;
  return scene;
}

// Independent of the detector: the first step at which any liquid cell of
// macroscopic_fields() is not finite, not positive in density, or faster
// than Mach 0.5 (c_s = 1/sqrt(3)). -1 if none within max_steps.
int64_t first_unhealthy_step(const scene::Scene& scene, int64_t max_steps) {
  const LatticeUnits units = derive_lattice_units(scene);
  auto engine = make_lbm_engine(lbm_config_from_scene(scene, units), StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});
  std::vector<double> rho, ux, uy;
  while (engine->step_count() < max_steps) {
    engine->step();
    engine->macroscopic_fields(rho, ux, uy);
    const std::vector<CellType> types = engine->type_field();
    for (size_t k = 0; k < rho.size(); ++k) {
      if (types[k] != CellType::kFluid && types[k] != CellType::kInterface) continue;
      const double mach = std::sqrt(3.0 * (ux[k] * ux[k] + uy[k] * uy[k]));
      if (!std::isfinite(rho[k]) || !(rho[k] > 0) || !(mach <= 0.5)) return engine->step_count();
    }
  }
  return -1;
}

void expect_stopped_within_100_steps(const scene::Scene& scene) {
  const LatticeUnits units = derive_lattice_units(scene);
  const int64_t max_steps = 5000;
  const int64_t first = first_unhealthy_step(scene, max_steps);
  ASSERT_GT(first, 0) << "the map point no longer blows up within " << max_steps << " steps";
  auto model = make_fluid_model(scene, units);
  std::string message;
  int64_t stopped_at = -1;
  try {
    while (model->step_count() < max_steps) model->step();
  } catch (const RunFailure& e) {
    message = e.what();
    stopped_at = model->step_count();
  }
  std::printf("first unhealthy step %lld, detector stopped at %lld: %s\n",
              static_cast<long long>(first), static_cast<long long>(stopped_at), message.c_str());
  ASSERT_FALSE(message.empty()) << "the run was not stopped";
  // Within 100 steps of the first bad value (and not before it).
  EXPECT_GE(stopped_at, first);
  EXPECT_LE(stopped_at, first + 100);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(message, m, std::regex("at step ([0-9]+)"))) << message;
  EXPECT_EQ(std::stoll(m[1]), stopped_at);
  EXPECT_TRUE(std::regex_search(message, std::regex("cell \\(x, y\\) = \\([0-9]+, [0-9]+\\)")))
      << message;
  EXPECT_TRUE(std::regex_search(message, std::regex("Mach number|density|velocity|mass")))
      << message;
}

TEST(StabilityDetector, StopsAnUnstableRunWithin100StepsAndNamesStepCellQuantity) {
  // Two unstable map points: one that first shows as a fast cell, one that
  // goes to a negative density within a few tens of steps.
  expect_stopped_within_100_steps(unstable_scene(1e-3, 0.6, "BGK"));
  expect_stopped_within_100_steps(unstable_scene(1e-4, 1.0, "BGK"));
}

std::string failure_of(const scene::Scene& scene, int64_t max_steps) {
  auto model = make_fluid_model(scene, derive_lattice_units(scene));
  try {
    while (model->step_count() < max_steps) model->step();
  } catch (const RunFailure& e) {
    return e.what();
  }
  return "";
}

TEST(StabilityDetector, AdviceNamesTheLeversTheSceneHasLeft) {
  // TRT + Smagorinsky at Mach 0.6 and tau - 1/2 = 1e-3, a point the map
  // shows unstable: the scene already has the subgrid model, so the advice
  // is its constant and the Mach number, with the values to try.
  const std::string subgrid = failure_of(unstable_scene(1e-3, 0.6, "TRT", true), 5000);
  ASSERT_FALSE(subgrid.empty()) << "the map point no longer blows up";
  EXPECT_NE(subgrid.find("Fix: raise fluid.collision.smagorinsky_constant from 0.1 to 0.2"),
            std::string::npos)
      << subgrid;
  EXPECT_NE(subgrid.find("lower fluid.resolution.mach from 0.6 to 0.3"), std::string::npos)
      << subgrid;
  // Plain BGK is told to switch the subgrid model on.
  const std::string bgk = failure_of(unstable_scene(1e-3, 0.6, "BGK"), 5000);
  ASSERT_FALSE(bgk.empty());
  EXPECT_NE(bgk.find("use TRT with fluid.collision.smagorinsky"), std::string::npos) << bgk;
}

TEST(StabilityDetector, FirstUnhealthyCellReportsTheOffendingCell) {
  const scene::Scene scene = unstable_scene(1e-3, 0.6, "BGK");
  const LatticeUnits units = derive_lattice_units(scene);
  auto engine = make_lbm_engine(lbm_config_from_scene(scene, units), StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});
  EXPECT_FALSE(engine->first_unhealthy_cell(0.5).found);  // at rest
  LbmEngine::HealthIssue issue;
  while (!issue.found && engine->step_count() < 5000) {
    engine->step();
    issue = engine->first_unhealthy_cell(0.5);
  }
  ASSERT_TRUE(issue.found);
  EXPECT_EQ(issue.step, engine->step_count());
  const CellState cell = engine->cell(issue.x, issue.y);
  EXPECT_TRUE(cell.type == CellType::kFluid || cell.type == CellType::kInterface);
  const double mach = std::sqrt(3.0 * (cell.ux * cell.ux + cell.uy * cell.uy));
  if (issue.quantity == "mach") {
    EXPECT_GT(issue.value, 0.5);
    EXPECT_DOUBLE_EQ(issue.value, mach);
  } else {
    EXPECT_TRUE(!std::isfinite(issue.value) || issue.value <= 0) << issue.quantity;
  }
  // A lower bar finds a cell at least as early; a huge one only non-finite
  // values and densities <= 0.
  EXPECT_TRUE(engine->first_unhealthy_cell(0.1).found);
}

TEST(StabilityDetector, FindsTheFirstNonFiniteOrNegativeDensity) {
  // Without the Mach bar the same kind of run goes on to blow up: the scan
  // then reports a density or velocity that is not finite or a density <= 0,
  // at the first step at which an independent scan of macroscopic_fields()
  // sees one.
  const scene::Scene scene = unstable_scene(1e-4, 1.0, "BGK");
  const LatticeUnits units = derive_lattice_units(scene);
  auto engine = make_lbm_engine(lbm_config_from_scene(scene, units), StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});
  std::vector<double> rho, ux, uy;
  LbmEngine::HealthIssue issue;
  bool independent = false;
  while (!issue.found && engine->step_count() < 20000) {
    engine->step();
    issue = engine->first_unhealthy_cell(HUGE_VAL);
    engine->macroscopic_fields(rho, ux, uy);
    const std::vector<CellType> types = engine->type_field();
    independent = false;
    for (size_t k = 0; k < rho.size(); ++k) {
      if (types[k] != CellType::kFluid && types[k] != CellType::kInterface) continue;
      if (!std::isfinite(rho[k]) || !(rho[k] > 0) || !std::isfinite(ux[k]) || !std::isfinite(uy[k]))
        independent = true;
    }
    // Both scans agree at every step (an interface mass may go first).
    if (!issue.found || issue.quantity != "mass") {
      ASSERT_EQ(issue.found, independent) << "step " << engine->step_count();
    }
  }
  ASSERT_TRUE(issue.found) << "no blow-up within 20000 steps";
  std::printf("blew up at step %lld: %s %g at (%d, %d)\n", static_cast<long long>(issue.step),
              issue.quantity.c_str(), issue.value, issue.x, issue.y);
  EXPECT_NE(issue.quantity, "mach");
  EXPECT_TRUE(!std::isfinite(issue.value) || issue.value <= 0);
}

TEST(StabilityDetector, LeavesAStableRunAlone) {
  // The same flow at the scene's own settings (TRT + Smagorinsky, Mach 0.1).
  const scene::Scene scene =
      cosim::parse_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt",
                         {"fluid.resolution.cells_per_reference=16"})
          .scene;
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  const int64_t steps = to_steps(2.0 * reference_time(scene), units.dt);
  EXPECT_NO_THROW(while (model->step_count() < steps) model->step(););
  EXPECT_TRUE(model->diagnostics().finite);
  EXPECT_EQ(kGuardThresholds.runtime_max_mach, 0.5);
  EXPECT_LE(kGuardThresholds.runtime_scan_interval, 100);
}

}  // namespace
}  // namespace cosim::fluid
