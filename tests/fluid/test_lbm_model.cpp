// The LBM behind the FluidModel interface: probes, profiles, writers and
// summary facts, checked on the dry dam break at T = 0 where every value is
// known exactly from the initial condition, then after a short run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fluid_model.h"
#include "scene_setup.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

scene::Scene dam_break_with_probes() {
  scene::Scene scene = lbm_test::parse_scene(lbm_test::dam_break_scene_text("TRT", 20));
  auto* outputs = scene.mutable_outputs();
  auto add = [&](const std::string& name, scene::ProbeKind kind, double x, double reference) {
    scene::Probe* p = outputs->add_probes();
    p->set_name(name);
    p->set_kind(kind);
    p->set_x(x);
    p->set_reference_length(reference);
  };
  add("front", scene::FRONT_POSITION, 0, 0.1);
  add("column", scene::WATER_DEPTH, 0.0, 0);
  add("mass", scene::TOTAL_MASS, 0, 0);
  add("speed", scene::MAX_VELOCITY, 0, 0);
  return scene;
}

std::map<std::string, double> probe_values(const FluidModel& model, const scene::Scene& scene) {
  std::vector<ProbeColumn> columns;
  model.evaluate_probes(scene.outputs().probes(), columns);
  std::map<std::string, double> values;
  for (const auto& c : columns) values[c.name] = c.value;
  return values;
}

TEST(LbmModel, ProbesAtTimeZeroMatchTheInitialColumn) {
  const scene::Scene scene = dam_break_with_probes();
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  EXPECT_EQ(model->description(), "lbm/trt+smagorinsky/double");
  std::vector<ProbeColumn> columns;
  model->evaluate_probes(scene.outputs().probes(), columns);
  std::vector<std::string> names;
  for (const auto& c : columns) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"front", "front_Z", "column", "column_H", "mass",
                                             "speed", "speed_mach"}));
  const auto v = probe_values(*model, scene);
  // The column a = h0 = 0.1 m covers whole cells at 20 cells per h0: the
  // front is at x = a (Z = 1) and the depth at the wall is h0 (H = 1).
  EXPECT_NEAR(v.at("front"), 0.1, 1e-12);
  EXPECT_NEAR(v.at("front_Z"), 1.0, 1e-12);
  EXPECT_NEAR(v.at("column"), 0.1, 1e-12);
  EXPECT_NEAR(v.at("column_H"), 1.0, 1e-12);
  // Mass rho a h0 = 10 kg/m, raised by the hydrostatic compression: the mean
  // of rho_ref exp(3 g d) over the depth, 1 + 3 g h/2 to first order.
  const double compression = 1.0 + 1.5 * units.g_lattice * 20;
  EXPECT_NEAR(v.at("mass") / (1000 * 0.1 * 0.1), compression, 1e-5);
  EXPECT_EQ(v.at("speed"), 0.0);
  const FluidDiagnostics d = model->diagnostics();
  EXPECT_DOUBLE_EQ(d.total_mass, v.at("mass"));
  EXPECT_TRUE(d.finite);

  // Surface profile: h0 over the column, dry beyond.
  const auto profile = model->surface_profile();
  ASSERT_EQ(profile.size(), static_cast<size_t>(units.nx));
  EXPECT_NEAR(profile[0].first, 0.5 * units.dx, 1e-15);
  EXPECT_NEAR(profile[10].second, 0.1, 1e-12);
  EXPECT_EQ(profile[30].second, 0.0);
}

TEST(LbmModel, RunWritesFieldsSnapshotsAndFacts) {
  const scene::Scene scene = dam_break_with_probes();
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  // T = 1: the front has left the column and the column has dropped.
  const int64_t steps = to_steps(reference_time(scene), units.dt);
  for (int64_t s = 0; s < steps; ++s) model->step();
  EXPECT_EQ(model->step_count(), steps);
  const auto v = probe_values(*model, scene);
  EXPECT_GT(v.at("front_Z"), 1.2);
  EXPECT_LT(v.at("column_H"), 0.9);
  // Peak speed below Ritter's front speed 2 sqrt(g h0) and the Mach number its lattice value.
  EXPECT_LT(v.at("speed"), 2 * std::sqrt(units.gravity * units.h0));
  EXPECT_NEAR(v.at("speed_mach"), units.lattice_velocity(v.at("speed")) * std::sqrt(3.0), 1e-12);
  const FluidDiagnostics d = model->diagnostics();
  EXPECT_LE(std::fabs(d.total_mass - d.initial_mass) / d.initial_mass, 1e-12);
  EXPECT_GT(d.active_cells, 0);

  const auto dir = std::filesystem::temp_directory_path() / "cosim_test_lbm_model";
  std::filesystem::create_directories(dir);
  const std::string vti = (dir / "fields.vti").string();
  const std::string png = (dir / "snapshot.png").string();
  ASSERT_TRUE(model->write_fields(vti, {}));
  ASSERT_TRUE(model->write_snapshot_png(png));
  std::ifstream in(vti, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* name : {"fill_fraction", "cell_type", "velocity", "pressure"})
    EXPECT_NE(text.str().find(name), std::string::npos) << name;
  EXPECT_GT(std::filesystem::file_size(png), 100u);

  std::map<std::string, std::string> facts;
  for (const auto& [k, value] : model->summary_facts()) facts[k] = value;
  EXPECT_EQ(facts.at("nx"), std::to_string(units.nx));
  EXPECT_EQ(facts.at("operator"), "trt");
  EXPECT_EQ(facts.at("precision"), "double");
  EXPECT_GT(std::stod(facts.at("mlups")), 0.0);
  EXPECT_LE(std::fabs(std::stod(facts.at("mass_drift"))), 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(LbmModel, FloatStorageRunsAndConservesMass) {
  scene::Scene scene = lbm_test::parse_scene(lbm_test::dam_break_scene_text("BGK", 20, "FLOAT"));
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  EXPECT_EQ(model->description(), "lbm/bgk+smagorinsky/float");
  for (int s = 0; s < 1000; ++s) model->step();
  const FluidDiagnostics d = model->diagnostics();
  ASSERT_TRUE(d.finite);
  // Float keeps f - w_i (|f - w_i| < 1e-2 here) to 6e-8 relative; interface
  // masses stay in double. Over 1,000 steps the drift stays below 1e-6.
  std::printf("float mass drift after 1000 steps: %.3e\n",
              (d.total_mass - d.initial_mass) / d.initial_mass);
  EXPECT_LE(std::fabs(d.total_mass - d.initial_mass) / d.initial_mass, 1e-6);
}

// A water box that reaches the domain's edge fills the lattice up to the wall,
// even where the domain is not a whole number of cells long (the lattice then
// rounds it). The collapse scenes at 8 cells per diameter had 0.8 of their last
// column filled, a sliver of air along the right wall whose collapse made a
// wave of its own (docs/paper.md, "Right wall").
TEST(LbmModel, WaterBoxToTheDomainEdgeFillsUpToTheWall) {
  // 0.5 m at 20 cells per 0.1 m is 100 cells; 0.4985 m is 99.7, which the
  // lattice rounds to 100, 0.3 of a cell past the domain's edge.
  scene::Scene scene =
      lbm_test::parse_scene(lbm_test::dam_break_scene_text("TRT", 20, "DOUBLE", 0.4985));
  scene.mutable_fluid()->mutable_water(0)->set_x1(0.4985);
  scene.mutable_fluid()->mutable_water(0)->set_y1(0.05);
  const LatticeUnits units = derive_lattice_units(scene);
  ASSERT_EQ(units.nx, 100);
  const std::vector<double> fill = initial_fill_from_scene(scene, units);
  for (int y = 0; y < units.ny; ++y) {
    const double expected = y < 10 ? 1.0 : 0.0;
    EXPECT_EQ(fill[static_cast<size_t>(y) * units.nx + units.nx - 1], expected) << "row " << y;
    EXPECT_EQ(fill[static_cast<size_t>(y) * units.nx + units.nx - 2], expected) << "row " << y;
  }
  // A box edge inside the domain keeps its place: a box to x = 0.4925 m
  // (98.5 cells) half fills column 98.
  scene.mutable_fluid()->mutable_water(0)->set_x1(0.4925);
  const std::vector<double> inner = initial_fill_from_scene(scene, units);
  EXPECT_NEAR(inner[98], 0.5, 1e-9);
  EXPECT_EQ(inner[99], 0.0);
}

TEST(LbmModel, ShallowWaterSceneDispatchesToTheOneDimensionalModel) {
  scene::Scene scene = lbm_test::parse_scene(lbm_test::dam_break_scene_text("TRT", 20));
  scene.mutable_fluid()->set_model(scene::SHALLOW_WATER);
  scene.mutable_fluid()->set_shallow_water_cells(200);
  auto model = make_fluid_model(scene, derive_lattice_units(scene));
  EXPECT_EQ(model->description().rfind("lbm", 0), std::string::npos) << model->description();
}

}  // namespace
}  // namespace cosim::fluid
