// Dam break on a dry bed: total mass is
// conserved to round-off, results do not depend on the thread count, and
// the surge front converges with resolution, below Ritter's ideal front.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "scene_loader.h"
#include "scene_setup.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

struct DamBreakRun {
  std::vector<double> front_Z;  // x_front/a at the sample times
  double mass_drift = 0;
  double ledger_peak = 0;
  bool finite = true;
  std::vector<double> final_fill;
};

// T = 0.1, 0.2, ..., 2.0: the whole surge until shortly before Z = 3.5.
const std::vector<double> kSampleT = [] {
  std::vector<double> t;
  for (int i = 1; i <= 20; ++i) t.push_back(0.1 * i);
  return t;
}();

// Column a = h0 = 0.1 m in a tank 0.5 m long (Z up to 5).
DamBreakRun run_dam_break(const std::string& op, double cells_per_h0, int threads,
                          const std::string& bed = "NO_SLIP", bool force_team = false) {
  const scene::Scene scene = lbm_test::parse_scene(
      lbm_test::dam_break_scene_text(op, cells_per_h0, "DOUBLE", 0.5, 0.15, bed));
  const LatticeUnits units = derive_lattice_units(scene);
  LbmConfig config = lbm_config_from_scene(scene, units);
  config.threads = threads;
  if (force_team) config.parallel_min_cells = 0;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});
  const double mass0 = engine->total_mass();
  DamBreakRun run;
  for (const double T : kSampleT) {
    const int64_t target = to_steps(T * reference_time(scene), units.dt);
    while (engine->step_count() < target) {
      engine->step();
      run.ledger_peak = std::max(run.ledger_peak, std::fabs(engine->mass_ledger()));
    }
    const std::vector<double> fill = engine->fill_field();
    int furthest = -1;
    for (int x = 0; x < config.nx; ++x)
      if (fill[static_cast<size_t>(x)] >= 0.5) furthest = x;
    run.front_Z.push_back(units.metres(furthest + 1.0) / 0.1);
  }
  run.mass_drift = (engine->total_mass() - mass0) / mass0;
  run.finite = engine->finite();
  run.final_fill = engine->fill_field();
  return run;
}

void expect_mass_conserved(const std::string& op) {
  // 20 cells per h0, 2,780 steps to T = 2 with the column collapsed and the
  // surge past Z = 3: interface cells convert every step.
  const DamBreakRun run = run_dam_break(op, 20, 2);
  std::printf("%s: mass drift %.3e after T=2, ledger peak %.3e\n", op.c_str(), run.mass_drift,
              run.ledger_peak);
  ASSERT_TRUE(run.finite);
  // Exact conservation: at most 1e-12 relative in double, the requirement
  // (the drift is round-off, set by the compiler and the step count).
  EXPECT_LE(std::fabs(run.mass_drift), 1e-12);
}

TEST(LbmDamBreak, BgkConservesMass) {
  expect_mass_conserved("BGK");
}
TEST(LbmDamBreak, TrtConservesMass) {
  expect_mass_conserved("TRT");
}

// The project's scene (scenes/dam_break.pbtxt: a = h0 = 0.057 m, 60 cells
// per h0, free-slip walls, TRT + Smagorinsky) run to its end, T = 3, with each operator.
void expect_scene_conserves_mass(scene::CollisionOperator op) {
  scene::Scene scene =
      cosim::parse_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt", {}).scene;
  scene.mutable_fluid()->mutable_collision()->set_op(op);
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  const int64_t steps = to_steps(to_seconds(scene.run().end(), scene), units.dt);
  for (int64_t s = 0; s < steps; ++s) model->step();
  const FluidDiagnostics d = model->diagnostics();
  const double drift = (d.total_mass - d.initial_mass) / d.initial_mass;
  std::printf("%s scenes/dam_break.pbtxt, %lld steps: mass drift %.3e\n",
              model->description().c_str(), static_cast<long long>(steps), drift);
  ASSERT_TRUE(d.finite);
  // Exact conservation: at most 1e-12 relative in double, the requirement
  // (the drift is round-off, set by the compiler and the step count).
  EXPECT_LE(std::fabs(drift), 1e-12);
}

TEST(LbmDamBreak, BgkSceneConservesMass) {
  expect_scene_conserves_mass(scene::BGK);
}
TEST(LbmDamBreak, TrtSceneConservesMass) {
  expect_scene_conserves_mass(scene::TRT);
}

TEST(LbmDamBreak, ResultsDoNotDependOnThreadCount) {
  // The team runs every step (no serial fallback for small lattices).
  const DamBreakRun one = run_dam_break("TRT", 40, 1, "NO_SLIP", true);
  const DamBreakRun two = run_dam_break("TRT", 40, 2, "NO_SLIP", true);
  // Bit-identical: every cell update and every reduction has a fixed order.
  EXPECT_EQ(one.mass_drift, two.mass_drift);
  EXPECT_EQ(one.front_Z, two.front_Z);
  EXPECT_TRUE(one.final_fill == two.final_fill);
}

void expect_front_converges(const std::string& op, const std::string& bed) {
  const double resolutions[] = {20, 40, 80};
  std::vector<DamBreakRun> runs;
  for (const double n : resolutions) runs.push_back(run_dam_break(op, n, 2, bed));
  double previous_difference = 0;
  for (size_t r = 0; r < runs.size(); ++r) {
    std::printf("%s %3.0f cells/h0: Z(T=0.5,1,1.5,2) =", op.c_str(), resolutions[r]);
    for (const size_t i : {4, 9, 14, 19}) std::printf(" %.4f", runs[r].front_Z[i]);
    std::printf("\n");
    for (size_t i = 0; i < kSampleT.size(); ++i) {
      // Ritter (1892): the ideal dry-bed front runs at 2 sqrt(g h0), Z = 1 + 2T
      // for a = h0; the real front is slower (Martin & Moyce 1952). Half a cell
      // of slack for the front's discretisation.
      EXPECT_LE(runs[r].front_Z[i], 1.0 + 2.0 * kSampleT[i] + 0.5 / resolutions[r]);
      EXPECT_GE(runs[r].front_Z[i], 1.0);
    }
    if (r == 0) continue;
    // Root-mean-square difference of the two front curves over the 20 times.
    double sum2 = 0;
    for (size_t i = 0; i < kSampleT.size(); ++i) {
      const double d = runs[r].front_Z[i] - runs[r - 1].front_Z[i];
      sum2 += d * d;
    }
    const double difference = std::sqrt(sum2 / static_cast<double>(kSampleT.size()));
    std::printf("%s rms |Z(%g) - Z(%g)| = %.4f\n", op.c_str(), resolutions[r], resolutions[r - 1],
                difference);
    // Convergence: the difference between successive resolutions shrinks.
    if (r >= 2) {
      EXPECT_LT(difference, previous_difference);
    }
    previous_difference = difference;
  }
}

TEST(LbmDamBreak, BgkFrontConvergesWithResolution) {
  expect_front_converges("BGK", "NO_SLIP");
}
TEST(LbmDamBreak, TrtFrontConvergesWithResolution) {
  expect_front_converges("TRT", "NO_SLIP");
}

}  // namespace
}  // namespace cosim::fluid
