// The scene-level builder, the deposit analysis and the grain writers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grain_scene.h"
#include "scene_loader.h"

namespace cosim::grain {
namespace {

std::string scene_text(const std::string& engine) {
  return R"(
name: "grain_scene_test"
domain { length: 0.3 height: 0.1 gravity: 9.81 }
grains {
  engine: ")" +
         engine + R"("
  material { density: 2500 }
  contact { k_n: 5.0e5 alpha: 0.3 beta: 1.0 mu: 0.5 mu_wall: 0.5 }
  grain_file: ")" +
         std::string(COSIM_SOURCE_DIR) +
         R"(/scenes/samples/spl05.csv"
  dem { max_dt_fraction: 0.045 }
  gate_x: 0.010
}
run { end { seconds: 0.1 } }
)";
}

double max_displacement(const BodyStates& a, const BodyStates& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::hypot(a.x[i] - b.x[i], a.y[i] - b.y[i]));
  }
  return worst;
}

// The committed spl05 sample stands still behind the gate (its compaction
// left it in equilibrium with the same k_n: it moves less than 1 % of a
// diameter in 20 ms), then collapses past the gate once it is released.
TEST(GrainScene, BuildsWallsGateAndStepFromTheScene) {
  const LoadedScene loaded = parse_scene_text(scene_text("dem"), "test.pbtxt");
  GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
  ASSERT_EQ(setup.engine->body_count(), 229u);
  EXPECT_EQ(setup.engine_name, "dem");
  EXPECT_GE(setup.gate_wall, 0);
  EXPECT_NE(setup.floor_wall, setup.left_wall);
  EXPECT_NEAR(setup.step / (0.045 * setup.critical_time_step), 1.0, 1e-6);
  EXPECT_NEAR(setup.column_width, 0.010, 2e-4);
  EXPECT_GE(setup.substeps_for(1e-3) * setup.step, 1e-3 * (1 - 1e-12));

  const int substeps = setup.substeps_for(1e-3);
  const BodyStates start = setup.engine->states();
  setup.engine->advance(0.02, 20 * substeps);
  const BodyStates held = setup.engine->states();
  const double d_mean = 2 * setup.mean_radius;
  EXPECT_LT(max_displacement(start, held), 0.01 * d_mean);

  release_gate(setup);
  EXPECT_EQ(setup.gate_wall, -1);
  setup.engine->advance(0.05, 50 * substeps);
  const BodyStates released = setup.engine->states();
  const double tolerance = 0.05 * d_mean;
  EXPECT_GT(front_position(released, tolerance), 0.010 + d_mean);
}

// The shipped dry-collapse scene passes the scene loader's validation and
// stability guard.
TEST(GrainScene, DryCollapseSceneLoads) {
  EXPECT_NO_THROW(load_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt", {}));
}

TEST(GrainScene, Box2dSetupHasNoCriticalStep) {
  const LoadedScene loaded = parse_scene_text(scene_text("box2d"), "test.pbtxt");
  const GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
  EXPECT_EQ(setup.engine->name(), "box2d");
  EXPECT_EQ(setup.critical_time_step, 0.0);
  EXPECT_GT(setup.step, 0.0);
  EXPECT_LT(setup.step, 1e-3);
}

TEST(GrainScene, UnknownEngineIsRefused) {
  const LoadedScene loaded = parse_scene_text(scene_text("liggghts"), "test.pbtxt");
  EXPECT_THROW(build_grain_setup(loaded.scene, loaded.directory), std::invalid_argument);
}

BodyStates discs(const std::vector<std::array<double, 3>>& xyr) {
  BodyStates s;
  s.resize(xyr.size());
  for (std::size_t i = 0; i < xyr.size(); ++i) {
    s.id[i] = static_cast<int32_t>(i);
    s.x[i] = xyr[i][0];
    s.y[i] = xyr[i][1];
    s.radius[i] = xyr[i][2];
  }
  return s;
}

// Reference: by construction, a row of five touching unit discs from the wall
// with one on top, and three discs away from it (one alone, a touching pair).
TEST(DepositAnalysis, PileIsConnectedToTheLeftWall) {
  const BodyStates s = discs({{1, 1, 1},
                              {3, 1, 1},
                              {5, 1, 1},
                              {7, 1, 1},
                              {9, 1, 1},
                              {2, 1 + std::sqrt(3.0), 1},
                              {20, 1, 1},
                              {30, 1, 1},
                              {32.0005, 1, 1}});
  const DepositAnalysis deposit = analyse_deposit(s, 2.0, 0.01);
  EXPECT_EQ(deposit.pile_count, 6);
  EXPECT_EQ(deposit.outside_count, 3);
  EXPECT_DOUBLE_EQ(deposit.front, 10.0);
  EXPECT_DOUBLE_EQ(deposit.runout, 8.0);
  EXPECT_DOUBLE_EQ(deposit.final_height, 2 + std::sqrt(3.0));
  EXPECT_EQ(deposit.in_pile[6], 0);
  // A gap above the tolerance breaks the chain.
  const BodyStates broken = discs({{1, 1, 1}, {3.05, 1, 1}});
  EXPECT_EQ(analyse_deposit(broken, 2.0, 0.01).pile_count, 1);
}

TEST(DepositAnalysis, FrontSettlingTimeIsWhenTheFrontStaysWithinOnePercent) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<double> front = {0, 5, 8, 8.9, 9.5, 9.85, 9.95, 10, 10, 10, 10};
  // 1 % of a run-out of 10 is 0.1: the front is within it from t = 6 on.
  EXPECT_DOUBLE_EQ(front_settling_time(t, front, 10.0), 6.0);
  // With a run-out of 100 the band is 1: within it from t = 4 on.
  EXPECT_DOUBLE_EQ(front_settling_time(t, front, 100.0), 4.0);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(GrainWriters, ProfileVtpAndFinalState) {
  const auto dir = std::filesystem::temp_directory_path() / "grain_test_writers";
  std::filesystem::create_directories(dir);
  BodyStates s = discs({{1, 1, 1}, {3, 1, 1}, {40, 1, 1}});
  s.vx = {0.5, 0.25, 0};
  const DepositAnalysis deposit = analyse_deposit(s, 2.0, 0.01);
  ASSERT_TRUE(write_deposit_profile_csv((dir / "profile.csv").string(), s, deposit, 0.5));
  // Bins of 0.5 from 0 to the front at x = 4: centres 0.25 ... 3.75. At
  // x = 1.25 the first disc's top is 1 + sqrt(1 - 0.25^2).
  std::istringstream profile(read_all((dir / "profile.csv").string()));
  std::string line;
  std::getline(profile, line);
  EXPECT_EQ(line, "# units: x=m,height=m");
  std::getline(profile, line);
  EXPECT_EQ(line, "x,height");
  std::vector<std::pair<double, double>> rows;
  while (std::getline(profile, line)) {
    const auto comma = line.find(',');
    rows.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
  }
  ASSERT_EQ(rows.size(), 8u);
  EXPECT_DOUBLE_EQ(rows[2].first, 1.25);
  EXPECT_NEAR(rows[2].second, 1 + std::sqrt(1 - 0.0625), 1e-12);

  ASSERT_TRUE(write_grain_vtp((dir / "grains.vtp").string(), s, {1.0, 2.0, 0.0}, {}));
  const std::string vtp = read_all((dir / "grains.vtp").string());
  for (const char* name : {"radius", "velocity", "angular_velocity", "contact_force"}) {
    EXPECT_NE(vtp.find(std::string("Name=\"") + name + "\""), std::string::npos) << name;
  }
  EXPECT_NE(vtp.find("NumberOfPoints=\"3\""), std::string::npos);

  ASSERT_TRUE(write_final_state_csv((dir / "final.csv").string(), s));
  std::istringstream final_state(read_all((dir / "final.csv").string()));
  std::getline(final_state, line);
  EXPECT_EQ(line, "# units: id=1,x=m,y=m,r=m,vx=m/s,vy=m/s,omega=rad/s");
  std::getline(final_state, line);
  EXPECT_EQ(line, "id,x,y,r,vx,vy,omega");
  std::getline(final_state, line);
  EXPECT_EQ(line, "0,1,1,1,0.5,0,0");

  // grains.csv: a header with the first frame, rows per frame; cutting back
  // to a step keeps the frames up to it.
  const std::string trajectories = (dir / "grains.csv").string();
  std::string error;
  s.angle = {0.5, 0, 0};
  ASSERT_TRUE(append_grain_frame_csv(trajectories, s, {0.25, 0.5, 10, ""}, &error)) << error;
  s.x[0] = 1.5;
  ASSERT_TRUE(append_grain_frame_csv(trajectories, s, {0.5, 1.0, 20, ""}, &error)) << error;
  const std::string two_frames = read_all(trajectories);
  EXPECT_EQ(two_frames.substr(0, two_frames.find("0,1,1,0.5")),
            "# units: step=1,t=s,T=1,id=1,x=m,y=m,angle=rad,vx=m/s,vy=m/s,omega=rad/s,radius=m\n"
            "step,t,T,id,x,y,angle,vx,vy,omega,radius\n10,0.25,0.5,");
  EXPECT_NE(two_frames.find("20,0.5,1,0,1.5,1,0.5,0.5,0,0,1\n"), std::string::npos);
  EXPECT_EQ(std::count(two_frames.begin(), two_frames.end(), '\n'), 2 + 6);
  ASSERT_TRUE(cut_grain_frames_csv(trajectories, 15, &error)) << error;
  const std::string one_frame = read_all(trajectories);
  EXPECT_EQ(std::count(one_frame.begin(), one_frame.end(), '\n'), 2 + 3);
  EXPECT_EQ(one_frame, two_frames.substr(0, one_frame.size()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cosim::grain
