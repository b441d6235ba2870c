// The shallow-water FluidModel built from a scene: set-up from water boxes,
// the fixed step dt = 0.4 dx/(2 sqrt(g h0)), probe columns and values, mass,
// the CFL guard, and the output files.
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "fluid_model.h"
#include "shallow_water_exact.h"
#include "shallow_water_model.h"

namespace fs = std::filesystem;
using namespace cosim;

namespace {

// The wet-bed dam break of scenes/wet_dam_break_shallow_water.pbtxt, coarser.
scene::Scene wet_dam_break(int cells) {
  scene::Scene s;
  s.set_name("sw_test");
  auto* domain = s.mutable_domain();
  domain->set_length(4.0);
  domain->set_height(0.2);
  domain->mutable_left()->set_kind(scene::FREE_SLIP);
  domain->mutable_right()->set_kind(scene::NO_SLIP);
  auto* fluid = s.mutable_fluid();
  fluid->set_model(scene::SHALLOW_WATER);
  fluid->set_density(1000);
  fluid->set_kinematic_viscosity(1e-6);
  fluid->set_h0(0.1);
  fluid->set_shallow_water_cells(cells);
  auto* left = fluid->add_water();
  left->set_x0(0);
  left->set_x1(2.0);
  left->set_y1(0.1);
  auto* right = fluid->add_water();
  right->set_x0(2.0);
  right->set_x1(4.0);
  right->set_y1(0.05);
  auto add_probe = [&](const char* name, scene::ProbeKind kind, double x, double reference) {
    auto* p = s.mutable_outputs()->add_probes();
    p->set_name(name);
    p->set_kind(kind);
    p->set_x(x);
    p->set_reference_length(reference);
  };
  add_probe("front", scene::FRONT_POSITION, 0, 2.0);
  add_probe("dam", scene::WATER_DEPTH, 2.0, 0);
  add_probe("mass", scene::TOTAL_MASS, 0, 0);
  add_probe("vmax", scene::MAX_VELOCITY, 0, 0);
  return s;
}

double column(const std::vector<fluid::ProbeColumn>& columns, const std::string& name) {
  for (const auto& c : columns)
    if (c.name == name) return c.value;
  ADD_FAILURE() << "no column " << name;
  return NAN;
}

}  // namespace

TEST(ShallowWaterModel, BuildsFromTheSceneWithTheFixedStep) {
  const auto s = wet_dam_break(800);
  const auto model = fluid::make_fluid_model(s, LatticeUnits{});
  const double dx = 4.0 / 800, g = 9.81;
  EXPECT_DOUBLE_EQ(model->dt(), 0.4 * dx / (2 * std::sqrt(g * 0.1)));
  EXPECT_EQ(model->step_count(), 0);
  EXPECT_NE(model->description().find("shallow_water"), std::string::npos);

  const auto profile = model->surface_profile();
  ASSERT_EQ(profile.size(), 800u);
  EXPECT_DOUBLE_EQ(profile[0].first, 0.5 * dx);
  EXPECT_DOUBLE_EQ(profile[0].second, 0.1);
  EXPECT_DOUBLE_EQ(profile[799].second, 0.05);
  // rho * (0.1 * 2 + 0.05 * 2) m^2 per metre of width.
  const auto d = model->diagnostics();
  EXPECT_NEAR(d.total_mass, 1000 * 0.3, 1e-9);
  EXPECT_EQ(d.active_cells, 800);

  bool has_cells = false, has_dt = false;
  for (const auto& [key, value] : model->summary_facts()) {
    has_cells |= key == "cells" && value == "800";
    has_dt |= key == "dt_s" && std::stod(value) == model->dt();
  }
  EXPECT_TRUE(has_cells);
  EXPECT_TRUE(has_dt);
}

// Probes against Stoker at h_r/h_l = 0.5 (shallow_water_exact.h): at T = 5
// the depth at the dam site is the fan value there (measured +8.7e-7;
// within 2.5e-6); the mass is conserved to round-off (1e-13 relative,
// measured 1.5e-14) with walls.
TEST(ShallowWaterModel, ProbesFollowTheExactSolution) {
  const auto s = wet_dam_break(2000);
  const auto model = fluid::make_fluid_model(s, LatticeUnits{});
  std::vector<fluid::ProbeColumn> columns;
  model->evaluate_probes(s.outputs().probes(), columns);
  std::vector<std::string> names;
  for (const auto& c : columns) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"front", "front_Z", "dam", "dam_H", "mass", "vmax",
                                             "vmax_froude"}));
  EXPECT_DOUBLE_EQ(column(columns, "front"), 4.0 - 0.5 * 4.0 / 2000);  // wet to the end
  EXPECT_DOUBLE_EQ(column(columns, "dam"), 0.075);  // the interface: mean of both sides
  EXPECT_DOUBLE_EQ(column(columns, "vmax"), 0.0);

  const double g = 9.81, h0 = 0.1;
  const double T_end = 5.0;
  const auto steps = static_cast<int64_t>(std::llround(T_end * std::sqrt(h0 / g) / model->dt()));
  const double initial_mass = model->diagnostics().total_mass;
  for (int64_t k = 0; k < steps; ++k) model->step();
  EXPECT_EQ(model->step_count(), steps);
  const double t = static_cast<double>(steps) * model->dt();

  columns.clear();
  model->evaluate_probes(s.outputs().probes(), columns);
  const fluid::DamBreakSolution exact(0.1, 0.05, g, 2.0);
  const double h_dam = exact.depth(2.0, t);
  std::printf(
      "model at T = 5: dam depth / exact - 1 = %.2e, vmax / u_m - 1 = %.2e, mass drift %.3e\n",
      column(columns, "dam") / h_dam - 1, column(columns, "vmax") / exact.plateau_velocity() - 1,
      column(columns, "mass") / initial_mass - 1);
  EXPECT_NEAR(column(columns, "dam") / h_dam, 1.0, 2.5e-6);
  EXPECT_DOUBLE_EQ(column(columns, "dam_H"), column(columns, "dam") / h0);
  // The fastest water is the plateau, u_m (measured +0.17%: near the bore
  // it peaks); within 0.5%.
  EXPECT_NEAR(column(columns, "vmax") / exact.plateau_velocity(), 1.0, 0.005);
  EXPECT_NEAR(column(columns, "vmax_froude"), column(columns, "vmax") / std::sqrt(g * h0), 1e-12);
  EXPECT_NEAR(column(columns, "mass") / initial_mass - 1, 0.0, 1e-13);
  EXPECT_TRUE(model->diagnostics().finite);
}

// FRONT_POSITION on a dry bed: the h = 1e-3 h0 contour of Ritter's solution
// moves at (2 - 3 sqrt(1e-3)) c0 = 1.905 c0. Its speed between t = 0.5 s and
// 1 s (before it reaches the wall at 4 m): measured +0.12%, within 0.3%.
TEST(ShallowWaterModel, FrontProbeOnADryBed) {
  auto s = wet_dam_break(2000);
  s.mutable_fluid()->mutable_water()->RemoveLast();  // dry right half
  const auto model = fluid::make_fluid_model(s, LatticeUnits{});
  const double g = 9.81, h0 = 0.1, c0 = std::sqrt(g * h0);
  auto front_after = [&](double seconds, double& t) {
    const auto steps = static_cast<int64_t>(std::llround(seconds / model->dt()));
    while (model->step_count() < steps) model->step();
    t = static_cast<double>(steps) * model->dt();
    std::vector<fluid::ProbeColumn> columns;
    model->evaluate_probes(s.outputs().probes(), columns);
    EXPECT_DOUBLE_EQ(column(columns, "front_Z"), column(columns, "front") / 2.0);
    return column(columns, "front");
  };
  double t1 = 0, t2 = 0;
  const double x1 = front_after(0.5, t1);
  const double x2 = front_after(1.0, t2);
  const double speed = (x2 - x1) / (t2 - t1);
  std::printf("model front probe speed / exact contour speed = %.6f\n",
              speed / ((2 - 3 * std::sqrt(1e-3)) * c0));
  EXPECT_NEAR(speed / ((2 - 3 * std::sqrt(1e-3)) * c0), 1.0, 0.003);
  EXPECT_LT(x2, 4.0);
}

// The fixed step assumes waves no faster than 2 sqrt(g h0); a scene whose
// water is far deeper than its h0 breaks that, and step() must refuse.
TEST(ShallowWaterModel, StepThrowsWhenTheCflExceedsOne) {
  auto s = wet_dam_break(200);
  s.mutable_fluid()->set_h0(0.001);  // water 100 times deeper than assumed
  const auto model = fluid::make_fluid_model(s, LatticeUnits{});
  try {
    model->step();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("CFL"), std::string::npos) << e.what();
  }
}

TEST(ShallowWaterModel, RefusesUnsupportedSetUps) {
  auto s = wet_dam_break(100);
  s.mutable_domain()->mutable_left()->set_kind(scene::VELOCITY_INLET);
  EXPECT_THROW(fluid::make_fluid_model(s, LatticeUnits{}), std::invalid_argument);
  auto dry = wet_dam_break(100);
  dry.mutable_fluid()->clear_water();
  dry.mutable_fluid()->set_h0(0);
  EXPECT_THROW(fluid::make_fluid_model(dry, LatticeUnits{}), std::invalid_argument);
}

TEST(ShallowWaterModel, WritesFieldsAndSnapshot) {
  const auto s = wet_dam_break(300);
  const auto model = fluid::make_fluid_model(s, LatticeUnits{});
  for (int k = 0; k < 50; ++k) model->step();
  const fs::path folder =
      fs::temp_directory_path() / ("cosim_sw_model_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);

  const fs::path vti = folder / "fields.vti";
  ASSERT_TRUE(model->write_fields(vti.string(), {}));
  std::ifstream in(vti, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  EXPECT_NE(content.find("WholeExtent=\"0 300 0 1 0 0\""), std::string::npos);
  EXPECT_NE(content.find("Name=\"depth\""), std::string::npos);
  EXPECT_NE(content.find("Name=\"velocity\" NumberOfComponents=\"3\""), std::string::npos);

  const fs::path png_path = folder / "side.png";
  ASSERT_TRUE(model->write_snapshot_png(png_path.string()));
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&image, png_path.c_str())) << image.message;
  // 300 cells drawn at least 400 pixels wide and 200 high, inside the frame
  // of axes and time stamp.
  EXPECT_GT(image.width, 400u);
  EXPECT_LT(image.width, 600u);
  EXPECT_GT(image.height, 200u);
  png_image_free(&image);

  EXPECT_FALSE(model->write_fields((folder / "missing" / "x.vti").string(), {}));
  fs::remove_all(folder);
}
