// Scenes and measurements shared by the LBM tests.
#pragma once

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "free_surface_lbm.h"
#include "scene.pb.h"
#include "units.h"

namespace cosim::fluid::lbm_test {

inline scene::Scene parse_scene(const std::string& text) {
  scene::Scene scene;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &scene)) << text;
  return scene;
}

// The dry dam break the rest and conservation tests share: a square column
// a = h0 = 0.1 m of water at 40 cells per h0, Mach 0.1 on the dry-bed front
// speed 2 sqrt(g h0), water's viscosity (tau = 0.500035, so Smagorinsky is on).
inline std::string dam_break_scene_text(const std::string& op, double cells_per_h0,
                                        const std::string& precision = "DOUBLE",
                                        double length = 0.5, double height = 0.15,
                                        const std::string& bed = "NO_SLIP") {
  return R"(
name: "dam_break_test"
domain { length: )" +
         std::to_string(length) + R"( height: )" + std::to_string(height) + R"(
  left { kind: NO_SLIP } right { kind: NO_SLIP } bottom { kind: )" +
         bed + R"( } top { kind: NO_SLIP } }
fluid {
  model: LBM density: 1000 kinematic_viscosity: 1.0e-6 h0: 0.1
  water { x0: 0 x1: 0.1 y0: 0 y1: 0.1 }
  resolution { cells_per_reference: )" +
         std::to_string(cells_per_h0) + R"( mach: 0.1 }
  collision { op: )" +
         op + R"( smagorinsky: true }
  precision: )" +
         precision + R"(
}
)";
}

// A closed tank with free-slip walls and bed, still water `depth` cells deep
// under gas up to ny, initialised hydrostatically; gravity keeps the
// hydrostatic density variation 3 g h at 1%. One thread.
inline std::unique_ptr<LbmEngine> still_tank(int nx, int ny, int depth, double tau,
                                             CollisionKind op) {
  LbmConfig config;
  config.nx = nx;
  config.ny = ny;
  config.tau = tau;
  config.collision = op;
  config.gravity = 0.01 / (3.0 * depth);
  config.left = config.right = config.bottom = config.top = BoundaryKind::kFreeSlip;
  config.threads = 1;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  std::vector<double> fill(static_cast<size_t>(nx) * ny, 0.0);
  for (int y = 0; y < depth; ++y)
    for (int x = 0; x < nx; ++x) fill[static_cast<size_t>(y) * nx + x] = 1.0;
  engine->initialise(fill, {});
  return engine;
}

}  // namespace cosim::fluid::lbm_test

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "free_surface_lbm.h"
#include "lbm_probes.h"
#include "scene_setup.h"

namespace cosim::fluid::lbm_test {

// First standing mode in a closed tank with free-slip walls and bed, k h = 1,
// surface eta = a cos(k x) released from rest.
struct StandingWaveResult {
  double k = 0, h = 0, amplitude = 0;  // lattice units
  double g = 0, nu = 0, tau = 0;
  double period = 0, period_theory = 0;          // steps
  double decay_rate = 0, decay_rate_theory = 0;  // per step, of the amplitude
  double peak_mach = 0;
  double mass_drift = 0;
  int crossings = 0;
  std::vector<double> times, amplitudes;  // the sampled mode amplitude
};

// depth: still-water depth in cells; g_lattice keeps 3 g h near 1%.
inline StandingWaveResult run_standing_wave(const std::string& op, int depth, double g_lattice,
                                            double tau, double periods) {
  StandingWaveResult r;
  // Physical scene: h0 = 1 m at `depth` cells, tank length pi h0 (k h = 1
  // with k = pi/L for the first mode), gravity 9.81; the peak speed is set so
  // that dt gives the requested lattice gravity: g_lat = g dt^2/dx.
  const double dx = 1.0 / depth;
  const double dt = std::sqrt(g_lattice * dx / 9.81);
  const double mach = 0.05;
  const double peak_velocity = mach * std::sqrt(1.0 / 3.0) * dx / dt;
  const double nu = (tau - 0.5) / 3.0 * dx * dx / dt;
  const std::string text = R"(
name: "standing_wave"
domain { length: )" + std::to_string(std::numbers::pi) +
                           R"( height: 1.25
  left { kind: FREE_SLIP } right { kind: FREE_SLIP } bottom { kind: FREE_SLIP } top { kind: FREE_SLIP } }
fluid {
  density: 1000 kinematic_viscosity: )" +
                           std::to_string(nu) + R"( h0: 1
  water { x0: 0 x1: 3.2 y0: 0 y1: 1 }
  resolution { cells_per_reference: )" +
                           std::to_string(depth) + R"( mach: )" + std::to_string(mach) +
                           R"( peak_velocity: )" + std::to_string(peak_velocity) + R"( }
  collision { op: )" + op + R"( }
}
)";
  const scene::Scene scene = parse_scene(text);
  const LatticeUnits units = derive_lattice_units(scene);
  const LbmConfig config = lbm_config_from_scene(scene, units);
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  const int nx = config.nx, ny = config.ny;
  r.k = std::numbers::pi / nx;
  r.h = depth;
  r.g = config.gravity;
  r.tau = config.tau;
  r.nu = (config.tau - 0.5) / 3.0;
  r.amplitude = std::max(2.0, 0.04 / r.k);  // k a <= 0.05 and a >= 2 cells

  std::vector<double> fill(static_cast<size_t>(nx) * ny, 0.0);
  for (int x = 0; x < nx; ++x) {
    const double surface = r.h + r.amplitude * std::cos(r.k * (x + 0.5));
    for (int y = 0; y < ny; ++y)
      fill[static_cast<size_t>(y) * nx + x] = std::clamp(surface - y, 0.0, 1.0);
  }
  engine->initialise(fill, {});
  const double mass0 = engine->total_mass();

  const double omega = std::sqrt(r.g * r.k * std::tanh(r.k * r.h));
  r.period_theory = 2.0 * std::numbers::pi / omega;
  r.decay_rate_theory = 2.0 * r.nu * r.k * r.k;  // Lamb (1932) art. 348/349, free-slip bed
  const int sample_every = 10;
  const int64_t steps = static_cast<int64_t>(periods * r.period_theory);

  // Projection of the surface on cos(k x): the mode amplitude.
  auto mode_amplitude = [&]() {
    const std::vector<double> f = engine->fill_field();
    const std::vector<CellType> t = engine->type_field();
    double sum = 0;
    for (int x = 0; x < nx; ++x)
      sum += (column_surface_height(f, t, nx, ny, x) - r.h) * std::cos(r.k * (x + 0.5));
    return 2.0 * sum / nx;
  };
  std::vector<double> times, values;
  times.push_back(0);
  values.push_back(mode_amplitude());
  for (int64_t s = 1; s <= steps; ++s) {
    engine->step();
    r.peak_mach = std::max(r.peak_mach, engine->peak_speed() * std::sqrt(3.0));
    if (s % sample_every == 0) {
      times.push_back(static_cast<double>(s));
      values.push_back(mode_amplitude());
    }
  }
  r.mass_drift = (engine->total_mass() - mass0) / mass0;
  r.times = times;
  r.amplitudes = values;

  // Zero crossings by linear interpolation: half a period apart.
  std::vector<double> crossings;
  for (size_t i = 1; i < values.size(); ++i)
    if ((values[i - 1] < 0) != (values[i] < 0))
      crossings.push_back(times[i - 1] +
                          (times[i] - times[i - 1]) * values[i - 1] / (values[i - 1] - values[i]));
  r.crossings = static_cast<int>(crossings.size());
  if (crossings.size() >= 2)
    r.period =
        2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  // Extremes between successive crossings (and before the first): least-squares
  // slope of log |A| against time.
  std::vector<double> peak_t, peak_log;
  size_t start = 0;
  for (size_t c = 0; c <= crossings.size(); ++c) {
    const double end_time = c < crossings.size() ? crossings[c] : times.back() + 1;
    size_t best = start;
    size_t i = start;
    for (; i < times.size() && times[i] < end_time; ++i)
      if (std::fabs(values[i]) > std::fabs(values[best])) best = i;
    // Only complete half-cycles: the extreme must not sit on the interval's ends.
    if (best > start && i > 0 && best < i - 1) {
      // Parabolic refinement of the extreme through three samples.
      const double y0 = std::fabs(values[best - 1]), y1 = std::fabs(values[best]),
                   y2 = std::fabs(values[best + 1]);
      const double denom = y0 - 2 * y1 + y2;
      const double shift = denom != 0 ? 0.5 * (y0 - y2) / denom : 0.0;
      peak_t.push_back(times[best] + shift * sample_every);
      peak_log.push_back(std::log(y1 - 0.25 * (y0 - y2) * shift));
    }
    start = i;
  }
  if (peak_t.size() >= 2) {
    double mt = 0, ml = 0;
    for (size_t i = 0; i < peak_t.size(); ++i) {
      mt += peak_t[i];
      ml += peak_log[i];
    }
    mt /= static_cast<double>(peak_t.size());
    ml /= static_cast<double>(peak_t.size());
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < peak_t.size(); ++i) {
      sxy += (peak_t[i] - mt) * (peak_log[i] - ml);
      sxx += (peak_t[i] - mt) * (peak_t[i] - mt);
    }
    r.decay_rate = -sxy / sxx;
  }
  return r;
}

}  // namespace cosim::fluid::lbm_test
