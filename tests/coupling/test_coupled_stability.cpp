// Regression: the coupled stability map (docs/stability.md, "Coupled map";
// scripts/coupled_stability_map.py) at two of its points: two discs settling
// in scenes/settling/settling_grain.pbtxt made small and short, in process
// through the lockstep orchestrator. One point the map shows unstable and one
// it shows stable are rerun here and their outcome asserted with the map's
// own criteria:
// - unstable: run_scene returns kExitRunFailure, or the peak fluid speed
//   exceeds 5 times the bound sqrt(2 E_k / m) on the largest grain speed;
// - stable: the run completes, the fluid stays below that bound, and the
//   last-row settling velocity matches the map's reference run (50 sub-steps,
//   the same treatment) within 10% (the map's accuracy line), and the
//   velocity this run wrote before. Both velocities are golden values
//   (tests/regression/golden/coupled_stability_reference.csv);
//   tests/regression/regenerate_golden.sh reruns the reference to make them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "golden_values.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.0005;  // m, scenes/settling/two_grains.csv

struct Outcome {
  int exit_code = -1;
  size_t rows = 0;
  double vmax_peak = 0;    // m/s, fluid
  double speed_bound = 0;  // m/s, sqrt(2 E_k / m), peak over rows
  double vy_end = 0;       // m/s, mean grain velocity, last row
};

Outcome run_point(double density, int substeps, const std::string& force, double end_seconds) {
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt";
  const auto loaded = cosim::load_scene(
      scene,
      {"grains.grain_file=two_grains.csv", "domain.length=0.012", "fluid.water[0].x1=0.012",
       "fluid.resolution.cells_per_reference=8", "coupling.hydraulic_radius_factor=0.75",
       "run.end.seconds=" + std::to_string(end_seconds),
       "grains.material.density=" + std::to_string(density),
       "coupling.substeps=" + std::to_string(substeps), "coupling.force=" + force},
      nullptr, cosim::GuardPolicy::kWarn);  // the guard refuses HOLD here: the map's point
  const fs::path folder =
      fs::temp_directory_path() /
      ("cosim_coupled_stability_" + std::to_string(int(density)) + "_" + std::to_string(substeps) +
       "_" + force + "_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  Outcome outcome;
  outcome.exit_code = cosim::run_scene(loaded, participants, options);

  std::ifstream probes(folder / "probes.csv");
  std::string line;
  // The units comment line, then the header.
  while (std::getline(probes, line) && line.rfind("#", 0) == 0) {
  }
  if (line.empty()) return outcome;
  int vmax_column = -1, energy_column = -1, vy_column = -1;
  {
    std::stringstream header(line);
    std::string name;
    for (int i = 0; std::getline(header, name, ','); ++i) {
      if (name == "vmax") vmax_column = i;
      if (name == "grains_kinetic_energy") energy_column = i;
      if (name == "grains_mean_vy") vy_column = i;
    }
  }
  EXPECT_GE(vmax_column, 0);
  EXPECT_GE(energy_column, 0);
  EXPECT_GE(vy_column, 0);
  const double mass = density * kPi * kRadius * kRadius;  // kg/m, one disc
  while (std::getline(probes, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int i = 0; std::getline(row, cell, ','); ++i) {
      const double value = std::stod(cell);
      if (i == vmax_column) outcome.vmax_peak = std::max(outcome.vmax_peak, value);
      if (i == energy_column)
        outcome.speed_bound =
            std::max(outcome.speed_bound, std::sqrt(2 * std::max(value, 0.0) / mass));
      if (i == vy_column) outcome.vy_end = value;
    }
    ++outcome.rows;
  }
  fs::remove_all(folder);
  return outcome;
}

}  // namespace

namespace {

// Map point rho_s/rho_f = 1.01, 10 sub-steps, HOLD: unstable (the detector
// stops it at step 65, t = 1.4 ms, Mach 0.54). The run would last 0.03 s;
// 5 ms is plenty for the detector and keeps the test short either way.
TEST(CoupledStability, LightGrainsWithTheForceHeldBlowUp) {
  const Outcome o = run_point(1010, 10, "HOLD", 0.005);
  const bool unstable = o.exit_code == cosim::kExitRunFailure || o.vmax_peak > 5 * o.speed_bound;
  EXPECT_TRUE(unstable) << "exit " << o.exit_code << ", vmax " << o.vmax_peak << " m/s, bound "
                        << o.speed_bound << " m/s";
  EXPECT_EQ(o.exit_code, cosim::kExitRunFailure);
  std::printf("hold_1010: exit=%d rows=%zu vmax_peak=%.4g speed_bound=%.4g\n", o.exit_code, o.rows,
              o.vmax_peak, o.speed_bound);
}

// Map point rho_s/rho_f = 1.01, 10 sub-steps, AVERAGE_TWO_STEPS: stable. The
// same light grains, the force averaged over two LBM steps, to the map's
// 0.03 s: no detector stop, the fluid no faster than the grains (peak vmax
// 2.1 mm/s against a bound of 3.1 mm/s in the map), and the last-row mean
// velocity within 10% of the map's reference run (50 sub-steps, the same
// treatment; docs/figures/stability_coupled.csv has 6.324e-4 m/s).
TEST(CoupledStability, LightGrainsWithTheTwoStepMeanStayStable) {
  const std::string golden_name = "coupled_stability_reference.csv";
  const Outcome o = run_point(1010, 10, "AVERAGE_TWO_STEPS", 0.03);
  if (!cosim::golden::regenerating_at_commit().empty()) {
    const Outcome reference = run_point(1010, 50, "AVERAGE_TWO_STEPS", 0.03);
    ASSERT_EQ(reference.exit_code, cosim::kExitDone);
    cosim::golden::Table table;
    table.columns = {"density", "substeps", "force", "end_s", "vy_end_m_per_s"};
    for (const auto& [substeps, run] : {std::pair{50, reference}, std::pair{10, o}})
      table.rows.push_back({"1010", std::to_string(substeps), "AVERAGE_TWO_STEPS", "0.03",
                            cosim::golden::exact(run.vy_end)});
    cosim::golden::write(golden_name,
                         "Two discs settling in the coupled stability map's set-up "
                         "(tests/coupling/test_coupled_stability.cpp, run_point),\n"
                         "the force averaged over two steps: the last-row mean grain velocity "
                         "of the map's reference run (50 DEM\nsub-steps) and of the tested "
                         "point (10).",
                         table);
  }
  ASSERT_EQ(o.exit_code, cosim::kExitDone);
  EXPECT_GT(o.rows, 50u);
  EXPECT_GT(o.speed_bound, 0.0);
  EXPECT_LE(o.vmax_peak, 5 * o.speed_bound);
  const cosim::golden::Table golden = cosim::golden::read(golden_name);
  ASSERT_EQ(golden.rows.size(), 2u);
  const auto vy = static_cast<size_t>(golden.column("vy_end_m_per_s"));
  const double vy_reference = std::stod(golden.rows[0][vy]);
  const double vy_golden = std::stod(golden.rows[1][vy]);
  // The map's criterion: within its 10% accuracy line of the reference run
  // (measured +0.20%).
  EXPECT_NEAR(o.vy_end, vy_reference, 0.10 * std::abs(vy_reference));
  // The same run as when the golden values were written: 1e-9 relative
  // allows a compiler's rounding of a library call, not a change of the
  // coupling.
  EXPECT_NEAR(o.vy_end, vy_golden, 1e-9 * std::abs(vy_golden));
  std::printf("average_1010: exit=%d rows=%zu vmax_peak=%.4g speed_bound=%.4g vy_end=%.5g\n",
              o.exit_code, o.rows, o.vmax_peak, o.speed_bound, o.vy_end);
}

}  // namespace
