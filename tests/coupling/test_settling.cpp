// Issue 5, validation 1, fast variant: a single glass disc (d = 1 mm,
// rho_s = 2500 kg/m^3) settling in a closed tank of liquid (rho_f =
// 1000 kg/m^3, nu = 5.3e-6 m^2/s, Galileo number 22.9), coupled in-process
// through the lockstep orchestrator: scenes/settling/settling_grain.pbtxt at
// 10 cells per diameter, 20 diameters wide, for the first 40 ms of the fall.
// The terminal velocity, the width trend, the resolution study and the
// paper's Newton model are scripts/settling_validation.py (docs/coupling.md):
// the grain needs well over 0.1 s to reach its plateau, too long for ctest.
//
// Asserted here:
// - the fall stays slower than the paper's Newton model with the added mass
//   of a circular cylinder (C_a = 1) and the unbounded steady drag,
//   u = U_ref tanh(t / tau): walls and the wake's history force slow it, and
//   nothing may speed it up;
// - it does not slow down (beyond the ripple of staircase cell crossings);
// - the velocity at 40 ms, against the value the script measures;
// - the water mass is conserved within 1e-10 relative (issue 5).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;
// The scene's physics (scenes/settling/settling_grain.pbtxt).
constexpr double kD = 0.001;        // m
constexpr double kRhoS = 2500.0;    // kg/m^3
constexpr double kRhoF = 1000.0;    // kg/m^3
constexpr double kNu = 5.3e-6;      // m^2/s
constexpr double kG = 9.81;         // m/s^2
constexpr double kAddedMass = 1.0;  // C_a of a circular cylinder

// C_D of a circular cylinder in unbounded steady flow (Dennis & Chang 1970;
// Fornberg 1980): 2.846 at Re 10, 2.045 at 20, 1.522 at 40, log-log between.
double drag_coefficient(double re) {
  const double re0 = re < 20 ? 10.0 : 20.0, re1 = re < 20 ? 20.0 : 40.0;
  const double c0 = re < 20 ? 2.846 : 2.045, c1 = re < 20 ? 2.045 : 1.522;
  return c0 * std::exp(std::log(c1 / c0) / std::log(re1 / re0) * std::log(re / re0));
}

// Solves 0.5 rho_f U^2 d C_D(U d / nu) = (rho_s - rho_f) g pi d^2 / 4.
double reference_velocity() {
  const double weight = (kRhoS - kRhoF) * kG * kPi * kD * kD / 4;
  double lo = 1e-4, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double drag = 0.5 * kRhoF * mid * mid * kD * drag_coefficient(mid * kD / kNu);
    (drag < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Settling, SingleGrainFallsWithTheAddedMassAndBelowTheDragLimit) {
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/settling/settling_grain.pbtxt";
  const double end = 0.04;         // s
  const double interval = 2.5e-4;  // s, probe rows (about 15 fluid steps)
  const auto loaded = cosim::load_scene(
      scene, {"fluid.resolution.cells_per_reference=10", "run.end.seconds=" + std::to_string(end),
              "outputs.probe_interval.seconds=" + std::to_string(interval)});
  const fs::path folder = fs::temp_directory_path() / "cosim_coupling_settling";
  fs::remove_all(folder);
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);

  // probes.csv: step,t,T,...,grains_mean_vy,...
  std::ifstream probes(folder / "probes.csv");
  std::string line;
  ASSERT_TRUE(std::getline(probes, line));
  int t_column = -1, vy_column = -1;
  {
    std::stringstream header(line);
    std::string name;
    for (int i = 0; std::getline(header, name, ','); ++i) {
      if (name == "t") t_column = i;
      if (name == "grains_mean_vy") vy_column = i;
    }
  }
  ASSERT_GE(t_column, 0);
  ASSERT_GE(vy_column, 0);
  std::vector<double> t, u;
  while (std::getline(probes, line)) {
    std::stringstream row(line);
    std::string cell;
    for (int i = 0; std::getline(row, cell, ','); ++i) {
      if (i == t_column) t.push_back(std::stod(cell));
      if (i == vy_column) u.push_back(-std::stod(cell));  // downward speed
    }
  }
  ASSERT_EQ(t.size(), u.size());
  ASSERT_GT(t.size(), 150u);
  EXPECT_NEAR(t.back(), end, interval);
  EXPECT_EQ(u[0], 0.0);

  // Newton model with the unbounded steady drag: u = U_ref tanh(t / tau),
  // tau = (m + C_a m_f) U_ref / W_b. U_ref = 0.1064 m/s (Re 20.1). Walls and
  // the history force only slow the grain, so it stays below the model once
  // the added mass is established: the lattice fluid is weakly compressible
  // (sound speed dx/(dt sqrt 3) = 3.43 m/s here), so the pressure field
  // needs a few acoustic times d/c_s = 0.29 ms to build up; before that
  // the disc accelerates faster than (rho_s - rho_f) g / (rho_s + rho_f).
  const double u_ref = reference_velocity();
  EXPECT_NEAR(u_ref, 0.1064, 0.0005);
  const double tau = (kRhoS + kAddedMass * kRhoF) * u_ref / ((kRhoS - kRhoF) * kG);
  const double acoustic = 3 * kD / 3.43;  // s
  int faster = 0, slowing = 0;
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i] > acoustic && u[i] > u_ref * std::tanh(t[i] / tau)) ++faster;
    // Staircase cell crossings make the force ripple by about 1% of the
    // drag; a drop of more than 2% of u between rows is not ripple.
    if (u[i] < u[i - 1] - 0.02 * u[i - 1]) ++slowing;
  }
  EXPECT_EQ(faster, 0) << "rows faster than the unbounded Newton model";
  EXPECT_EQ(slowing, 0) << "rows where the grain slows down by more than 2%";

  // The velocity at 40 ms in the 20 d tank at 10 cells/d, against the
  // script's run of the same case (docs/coupling.md: 0.0722 m/s, 0.68 U_ref),
  // within 3%: a change in the coupling that moves it is a change in the
  // physics. It is still rising: the plateau needs far longer (the script).
  EXPECT_NEAR(u.back() / u_ref, 0.68, 0.03 * 0.68);
  const double re = u.back() * kD / kNu;
  EXPECT_GT(re, 10.0);  // steady-wake regime of issue 5: Re 10 to 40
  EXPECT_LT(re, 40.0);

  // Water mass conserved within 1e-10 relative (issue 5).
  const std::string summary = read(folder / "summary.json");
  const std::regex drift_pattern("\"relative_mass_drift\": *([-+0-9.eE]+)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(summary, match, drift_pattern));
  EXPECT_LT(std::abs(std::stod(match[1].str())), 1e-10);
  std::printf("u_end=%.5f u_end/u_ref=%.4f re=%.2f mass_drift=%s\n", u.back(), u.back() / u_ref, re,
              match[1].str().c_str());
}

}  // namespace
