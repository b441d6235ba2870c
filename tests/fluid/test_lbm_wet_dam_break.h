// The wet-bed dam break against the 1D shallow-water model, shared by the
// fast test (20 cells per h_l) and the long one (40 cells per h_l).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "free_surface_lbm.h"
#include "lbm_probes.h"
#include "scene_setup.h"
#include "shallow_water.h"
#include "shallow_water_exact.h"
#include "test_lbm_support.h"

namespace cosim::fluid::lbm_test {

constexpr double kHLeft = 0.1, kHRight = 0.05, kLength = 4.8, kDam = 2.0;

struct Profile {
  std::vector<double> x, h;
};

inline double mean_depth(const Profile& p, double x0, double x1) {
  double sum = 0;
  int count = 0;
  for (size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i] >= x0 && p.x[i] <= x1) {
      sum += p.h[i];
      ++count;
    }
  return count > 0 ? sum / count : 0.0;
}

// The bore: first column from the right whose depth exceeds `level`,
// interpolated linearly to the crossing.
inline double bore_crossing(const Profile& p, double level) {
  for (size_t i = p.x.size() - 1; i > 0; --i)
    if (p.h[i - 1] > level && p.h[i] <= level)
      return p.x[i - 1] + (p.x[i] - p.x[i - 1]) * (p.h[i - 1] - level) / (p.h[i - 1] - p.h[i]);
  return 0.0;
}

// The bore as a mean: the position X of the sharp step from `plateau` down
// to h_r that holds the same excess volume above h_r, between x_start and
// x_end, as the profile. Undulations carry volume both ways and average
// out, which a level crossing does not. Both models use the same bounds
// (Stoker's rarefaction tail, and 3 h_l ahead of Stoker's bore, past the 2D
// front's foot) and the same step height (the 1D model's plateau), so that
// a plateau difference, measured on its own, is not counted again amplified
// by h_m / (h_m - h_r) = 3.2. The bound ahead keeps out the still water
// further on, whose 2D column heights read 0.1-0.3% of h_r high (surface
// noise; 1-2% at water's viscosity): over the 10-19 h_l left before the wall
// that alone moved X by up to +2.5%.
inline double bore_equivalent(const Profile& p, double x_start, double x_end, double plateau) {
  double volume = 0;
  const double dx = p.x[1] - p.x[0];
  for (size_t i = 0; i < p.x.size(); ++i)
    if (p.x[i] >= x_start && p.x[i] <= x_end) volume += (p.h[i] - kHRight) * dx;
  return x_start + volume / (plateau - kHRight);
}

// Where the measured profiles go when COSIM_WET_DAM_BREAK_PROFILES names a
// folder (scripts/wet_dam_break_chart.py): one x,h file per model and time,
// and one line per time with the windows and the means the test compared.
inline void write_profiles(const std::string& tag, double T, const Profile& lbm,
                           const Profile& reference, const std::string& measures_header,
                           const std::string& measures) {
  const char* dir = std::getenv("COSIM_WET_DAM_BREAK_PROFILES");
  if (dir == nullptr) return;
  for (const auto& [model, profile] : {std::pair{"lbm", &lbm}, std::pair{"sw", &reference}}) {
    char path[1024];
    std::snprintf(path, sizeof path, "%s/%s_%s_T%g.csv", dir, tag.c_str(), model, T);
    FILE* file = std::fopen(path, "w");
    ASSERT_NE(file, nullptr) << path;
    std::fprintf(file, "x,h\n");
    for (size_t i = 0; i < profile->x.size(); ++i)
      std::fprintf(file, "%.9g,%.9g\n", profile->x[i], profile->h[i]);
    std::fclose(file);
  }
  const std::string path = std::string(dir) + "/" + tag + "_measures.csv";
  const bool fresh = T < 7.5;
  FILE* file = std::fopen(path.c_str(), fresh ? "w" : "a");
  ASSERT_NE(file, nullptr) << path;
  if (fresh) std::fprintf(file, "%s\n", measures_header.c_str());
  std::fprintf(file, "%s\n", measures.c_str());
  std::fclose(file);
}

// collision_extra: more fields of the scene's collision block; check_bore:
// assert the bore position too. Returns the peak Mach number over all steps.
inline double compare_with_shallow_water(const std::string& op, double cells_per_h,
                                         double viscosity, const std::string& collision_extra = "",
                                         bool check_bore = true) {
  const std::string text = R"(
name: "wet_dam_break"
domain { length: 4.8 height: 0.15
  left { kind: FREE_SLIP } right { kind: FREE_SLIP } bottom { kind: FREE_SLIP } top { kind: NO_SLIP } }
fluid {
  density: 1000 kinematic_viscosity: )" +
                           std::to_string(viscosity) + R"( h0: 0.1
  water { x0: 0 x1: 2.0 y0: 0 y1: 0.1 }
  water { x0: 2.0 x1: 4.8 y0: 0 y1: 0.05 }
  resolution { cells_per_reference: )" +
                           std::to_string(cells_per_h) +
                           R"( mach: 0.1 peak_velocity: 0.990454 }
  collision { op: )" + op + " smagorinsky: true " +
                           collision_extra + R"( }
}
)";
  const scene::Scene scene = parse_scene(text);
  const LatticeUnits units = derive_lattice_units(scene);
  const LbmConfig config = lbm_config_from_scene(scene, units);
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});

  // The 1D reference at 10 times the LBM's resolution.
  const int sw_cells = 10 * config.nx;
  ShallowWater1D sw(sw_cells, kLength, units.gravity);
  std::vector<double> depth(static_cast<size_t>(sw_cells)), velocity(depth.size(), 0.0);
  for (int i = 0; i < sw_cells; ++i)
    depth[static_cast<size_t>(i)] = sw.cell_centre(i) < kDam ? kHLeft : kHRight;
  sw.set_state(depth, velocity);
  sw.set_boundaries(ShallowWater1D::Boundary::kWall, ShallowWater1D::Boundary::kWall);
  double sw_time = 0;

  const DamBreakSolution stoker(kHLeft, kHRight, units.gravity, kDam);
  const double t_ref = std::sqrt(kHLeft / units.gravity);
  std::printf("%s, %g cells per h_l, lattice %dx%d, tau %.6f, g_lattice %.3g\n", op.c_str(),
              cells_per_h, config.nx, config.ny, config.tau, config.gravity);
  double peak_mach = 0;  // over every step so far
  for (const double T : {5.0, 10.0, 15.0}) {
    const int64_t target = to_steps(T * t_ref, units.dt);
    while (engine->step_count() < target) {
      engine->step();
      peak_mach = std::max(peak_mach, engine->peak_speed() * std::sqrt(3.0));
    }
    EXPECT_TRUE(engine->finite());
    if (!engine->finite()) return peak_mach;
    std::printf("T=%4.1f peak Mach so far %.3f\n", T, peak_mach);
    const double t = static_cast<double>(target) * units.dt;  // the LBM's exact time
    while (sw_time < t) {
      const double dt = std::min(sw.max_stable_dt(0.4), t - sw_time);
      sw.step(dt);
      sw_time += dt;
    }
    Profile lbm, reference;
    const std::vector<double> fill = engine->fill_field();
    const std::vector<CellType> types = engine->type_field();
    for (int x = 0; x < config.nx; ++x) {
      lbm.x.push_back(units.metres(x + 0.5));
      lbm.h.push_back(units.metres(column_surface_height(fill, types, config.nx, config.ny, x)));
    }
    for (int i = 0; i < sw_cells; ++i) {
      reference.x.push_back(sw.cell_centre(i));
      reference.h.push_back(sw.depth()[static_cast<size_t>(i)]);
    }
    // Plateau: the mean depth over the whole span between Stoker's
    // rarefaction tail and bore, less one h_l at each end, the width of the
    // 2D transitions (the 2D bore front falls from 75% to 25% of its jump in
    // 0.55-0.65 h_l at all three times and at 20, 30 and 40 cells per h_l).
    // The 2D profile between them is not flat: the non-hydrostatic collapse
    // leaves a trough behind the rarefaction (0.65 h_l at T = 5) and the
    // bore is undular (first crest 0.89 h_l at T = 5, wavelength about
    // 3 h_l), so the plateau is the mean over these waves, as the issue says
    // ("compare means"). A window that tries to exclude them is shorter than
    // a wavelength at T = 5 (the span is 7.5 h_l) and its mean depends on
    // where it falls: the former middle-60% window (1.5 h_l off each end)
    // read -2.1% at T = 5, one of 1 h_l -0.3%, 2 h_l -1.4%, 2.5 h_l +0.7%,
    // 3 h_l +1.8% (TRT, 20 cells; the same within 0.3% at 30 and 40 cells:
    // it is the 2D flow, not the resolution). At T = 10 and 15 every such
    // window is within 1.1%.
    const double x_tail = kDam + stoker.rarefaction_tail_speed() * t;
    const double x_bore = kDam + stoker.bore_speed() * t;
    const double x0 = x_tail + kHLeft, x1 = x_bore - kHLeft;
    const double plateau_lbm = mean_depth(lbm, x0, x1);
    const double plateau_sw = mean_depth(reference, x0, x1);
    const double level = 0.5 * (plateau_sw + kHRight);
    const double crossing_lbm = bore_crossing(lbm, level) - kDam;
    const double crossing_sw = bore_crossing(reference, level) - kDam;
    const double x_ahead = x_bore + 3 * kHLeft;
    const double bore_lbm = bore_equivalent(lbm, x_tail, x_ahead, plateau_sw) - kDam;
    const double bore_sw = bore_equivalent(reference, x_tail, x_ahead, plateau_sw) - kDam;
    // The mid-level crossing is only reported: it sits on the bore front,
    // whose 2D width the 1D shock does not have, and lags the 1D shock by a
    // constant 0.41-0.50 h_l at all times and resolutions measured.
    std::printf("T=%4.1f mid-level crossing over h_l: LBM %.3f, SW %.3f, %+.2f%%\n", T,
                crossing_lbm / kHLeft, crossing_sw / kHLeft,
                100 * (crossing_lbm / crossing_sw - 1));
    std::printf(
        "T=%4.1f plateau h/h_l: LBM %.4f, SW %.4f (Stoker %.4f), %+.2f%%; bore x-x_dam over h_l: "
        "LBM %.3f, SW %.3f (Stoker %.3f), %+.2f%%\n",
        T, plateau_lbm / kHLeft, plateau_sw / kHLeft, stoker.plateau_depth() / kHLeft,
        100 * (plateau_lbm / plateau_sw - 1), bore_lbm / kHLeft, bore_sw / kHLeft,
        stoker.bore_speed() * t / kHLeft, 100 * (bore_lbm / bore_sw - 1));
    char measures[512];
    std::snprintf(measures, sizeof measures, "%g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", T,
                  x_tail, x_bore, x0, x1, plateau_lbm, plateau_sw, bore_lbm + kDam, bore_sw + kDam,
                  crossing_lbm + kDam);
    char tag[128];
    std::snprintf(tag, sizeof tag, "%s_%g%s", op.c_str(), cells_per_h,
                  viscosity < 1e-5 ? "_water" : "");
    write_profiles(tag, T, lbm, reference,
                   "T,x_tail,x_bore,x0,x1,plateau_lbm,plateau_sw,bore_lbm,bore_sw,crossing_lbm",
                   measures);
    // Plateau within 2%, bore position (distance from
    // the dam) within 3% of the 1D model, at T = 5, 10 and 15.
    // Against the 1D model (itself within 1e-6 of Stoker's plateau,
    // test_shallow_water.cpp). Measured at 20 cells per h_l: plateau -0.61%
    // at worst, bore -2.8% at worst (both operators, nu = 1e-4); 2% and 3%
    // hold the long variant and water's viscosity to the same bounds.
    EXPECT_NEAR(plateau_lbm / plateau_sw, 1.0, 0.02) << "T = " << T;
    if (check_bore) {
      EXPECT_NEAR(bore_lbm / bore_sw, 1.0, 0.03) << "T = " << T;
    }
  }
  return peak_mach;
}

}  // namespace cosim::fluid::lbm_test
