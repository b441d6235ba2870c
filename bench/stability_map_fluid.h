// Stability maps of the fluid operators over (tau, Mach number).
//
// Two flows, each point classified stable, inaccurate (error over 10%) or
// unstable (blows up):
//
// - Decaying shear wave in a periodic box: u_x = U (1 + sin(k y)) / 2 (a mean
//   flow of half the peak speed, which is what makes BGK fail near tau = 1/2),
//   u_y a 1e-3 seed along x so that two-dimensional modes can grow. Exact
//   Navier-Stokes solution: the sine mode decays as exp(-nu k^2 t) whatever
//   its amplitude (u . grad u = 0). The error is that of the measured decay
//   rate, |nu_measured / nu - 1|. The engine has no per-cell initialiser, so
//   this driver streams on a periodic lattice itself and collides with the
//   engine's own operator (lattice/collision.h: collide<Op, Smagorinsky>, the
//   function the engine's kernel calls).
// - The dry dam break of scenes/dam_break.pbtxt through overrides
//   (fluid.resolution.*, fluid.collision.*) and the engine itself
//   (make_lbm_engine), with tau set directly: the error is the largest
//   relative difference of the front position x_f/a at T = 0.5, 1, 1.5, 2
//   from the scene's own configuration (TRT + Smagorinsky, water's
//   viscosity) at Mach 0.05 and the same resolution. At fixed resolution a
//   larger tau is a more viscous fluid, so the map's "inaccurate" at large
//   tau is the flow becoming another flow, not the scheme failing.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/collision.h"
#include "lattice/d2q9.h"
#include "scene_loader.h"
#include "scene_setup.h"
#include "units.h"

namespace cosim::stability_map {

enum class Verdict { kStable, kInaccurate, kUnstable };

inline const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kStable:
      return "stable";
    case Verdict::kInaccurate:
      return "inaccurate";
    default:
      return "unstable";
  }
}

// Error above which a finite run is "inaccurate".
inline constexpr double kInaccurateError = 0.10;

struct FluidOperator {
  fluid::CollisionKind kind = fluid::CollisionKind::kTrt;
  bool smagorinsky = false;
  std::string name() const {
    return std::string(kind == fluid::CollisionKind::kBgk ? "BGK" : "TRT") +
           (smagorinsky ? "+Smagorinsky" : "");
  }
};

inline std::vector<FluidOperator> all_operators() {
  return {{fluid::CollisionKind::kBgk, false},
          {fluid::CollisionKind::kTrt, false},
          {fluid::CollisionKind::kBgk, true},
          {fluid::CollisionKind::kTrt, true}};
}

struct FluidPoint {
  std::string flow;  // "shear_wave" or "dam_break"
  std::string op;
  double tau = 0;
  double mach = 0;
  Verdict verdict = Verdict::kStable;
  double error = 0;   // relative; NaN when unstable
  int64_t steps = 0;  // steps run (up to the blow-up)
};

// The map axes: tau - 1/2 and the peak Mach number.
inline std::vector<double> default_tau_margins() {
  return {1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0};
}
inline std::vector<double> default_machs() {
  return {0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0};
}

// ---------------------------------------------------------------- shear wave

struct ShearWaveOptions {
  int nx = 16, ny = 32;  // the wave runs along y, one wavelength
  int max_steps = 4000;
  // Runs long enough for the mode to lose this fraction of its log amplitude
  // (nu k^2 t), within max_steps.
  double target_decay = 0.5;
};

template <fluid::CollisionKind Op, bool Smag>
FluidPoint shear_wave_run(double tau, double mach, const ShearWaveOptions& o) {
  using namespace fluid::d2q9;
  FluidPoint point;
  point.flow = "shear_wave";
  point.op = FluidOperator{Op, Smag}.name();
  point.tau = tau;
  point.mach = mach;
  const int nx = o.nx, ny = o.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  const double k = 2.0 * std::numbers::pi / ny;
  const double nu = (tau - 0.5) / 3.0;
  const double peak = mach / std::sqrt(3.0);
  const double amplitude = 0.5 * peak;
  const double seed = 1e-3 * amplitude;
  const int steps =
      std::clamp(static_cast<int>(std::ceil(o.target_decay / (nu * k * k))), 200, o.max_steps);
  // Distributions shifted by their weights, [q][cell].
  std::vector<double> f(kQ * n), g(kQ * n);
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t c = static_cast<size_t>(y) * nx + x;
      const double ux = amplitude * (1.0 + std::sin(k * (y + 0.5)));
      const double uy = seed * std::sin(2.0 * std::numbers::pi * (x + 0.5) / nx);
      const double dudy = amplitude * k * std::cos(k * (y + 0.5));
      for (int q = 0; q < kQ; ++q) {
        // Equilibrium plus the Chapman-Enskog shear stress, -3 tau w c_x c_y du/dy,
        // so that the run starts without a stress transient.
        const double neq = -3.0 * tau * kWeight[q] * kCx[q] * kCy[q] * dudy;
        f[q * n + c] = equilibrium(q, 1.0, ux, uy) - kWeight[q] + neq;
      }
    }
  }
  fluid::RelaxationParameters p;
  p.tau = tau;
  p.trt_magic = 0.25;
  p.smagorinsky_c2 = 0.01;
  auto amplitude_of = [&](const std::vector<double>& ux_mean) {
    double s = 0, cc = 0;
    for (int y = 0; y < ny; ++y) {
      s += ux_mean[y] * std::sin(k * (y + 0.5));
      cc += ux_mean[y] * std::cos(k * (y + 0.5));
    }
    return 2.0 / ny * std::sqrt(s * s + cc * cc);
  };
  std::vector<double> ux_mean(ny);
  const int t1 = 10;
  double a1 = 0, a2 = 0;
  for (int step = 1; step <= steps; ++step) {
    // Pull streaming on the periodic lattice, then collision.
    double peak2 = 0;
    bool bad = false;
    std::fill(ux_mean.begin(), ux_mean.end(), 0.0);
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const size_t c = static_cast<size_t>(y) * nx + x;
        double cell[kQ];
        for (int q = 0; q < kQ; ++q) {
          const int xs = (x - kCx[q] + nx) % nx;
          const int ys = (y - kCy[q] + ny) % ny;
          cell[q] = f[q * n + static_cast<size_t>(ys) * nx + xs];
        }
        const fluid::CellMoments m = fluid::collide<Op, Smag>(cell, p);
        for (int q = 0; q < kQ; ++q) g[q * n + c] = cell[q];
        const double s2 = m.ux * m.ux + m.uy * m.uy;
        if (!std::isfinite(s2) || !(m.rho > 0)) bad = true;
        peak2 = std::max(peak2, s2);
        ux_mean[y] += m.ux / nx;
      }
    }
    f.swap(g);
    point.steps = step;
    // Blown up: not finite, a density <= 0, or the speed doubled.
    if (bad || peak2 > 4.0 * peak * peak) {
      point.verdict = Verdict::kUnstable;
      point.error = std::nan("");
      return point;
    }
    if (step == t1) a1 = amplitude_of(ux_mean);
    if (step == steps) a2 = amplitude_of(ux_mean);
  }
  const double nu_measured = -std::log(a2 / a1) / (k * k * (steps - t1));
  point.error = std::fabs(nu_measured / nu - 1.0);
  point.verdict = point.error > kInaccurateError ? Verdict::kInaccurate : Verdict::kStable;
  return point;
}

inline FluidPoint shear_wave_point(const FluidOperator& op, double tau, double mach,
                                   const ShearWaveOptions& o = {}) {
  using fluid::CollisionKind;
  if (op.kind == CollisionKind::kBgk)
    return op.smagorinsky ? shear_wave_run<CollisionKind::kBgk, true>(tau, mach, o)
                          : shear_wave_run<CollisionKind::kBgk, false>(tau, mach, o);
  return op.smagorinsky ? shear_wave_run<CollisionKind::kTrt, true>(tau, mach, o)
                        : shear_wave_run<CollisionKind::kTrt, false>(tau, mach, o);
}

// ----------------------------------------------------------------- dam break

struct DamBreakOptions {
  std::string scene_path;  // scenes/dam_break.pbtxt
  int cells_per_h0 = 16;
  double reference_mach = 0.05;
  std::vector<double> sample_T = {0.5, 1.0, 1.5, 2.0};
};

// Front position x_f/a at the sample times, or empty when the run blew up
// (not finite, a density <= 0 or a speed above c_s). tau <= 0 keeps the
// scene's own tau (from its viscosity).
inline std::vector<double> dam_break_front(const DamBreakOptions& o, const FluidOperator& op,
                                           double tau, double mach, int64_t* steps_run) {
  const std::vector<std::string> overrides = {
      "fluid.resolution.cells_per_reference=" + std::to_string(o.cells_per_h0),
      "fluid.resolution.mach=" + std::to_string(mach),
      std::string("fluid.collision.op=") + (op.kind == fluid::CollisionKind::kBgk ? "BGK" : "TRT"),
      std::string("fluid.collision.smagorinsky=") + (op.smagorinsky ? "true" : "false")};
  const scene::Scene scene = parse_scene(o.scene_path, overrides).scene;
  const LatticeUnits units = derive_lattice_units(scene);
  fluid::LbmConfig config = fluid::lbm_config_from_scene(scene, units);
  if (tau > 0) config.tau = tau;
  config.threads = 1;
  auto engine = fluid::make_lbm_engine(config, fluid::StoragePrecision::kDouble);
  engine->initialise(fluid::initial_fill_from_scene(scene, units), {});
  const double a = scene.fluid().water(0).x1() - scene.fluid().water(0).x0();
  const double t_ref = reference_time(scene);
  std::vector<double> front;
  for (const double T : o.sample_T) {
    const int64_t target = to_steps(T * t_ref, units.dt);
    while (engine->step_count() < target) {
      engine->step();
      const bool tripped = !(engine->peak_speed() * std::sqrt(3.0) <= 1.0) || !engine->finite();
      if (tripped || engine->step_count() % 10 == 0) {
        if (engine->first_unhealthy_cell(1.0).found || !engine->finite()) {
          if (steps_run) *steps_run = engine->step_count();
          return {};
        }
      }
    }
    const std::vector<double> fill = engine->fill_field();
    int furthest = -1;
    for (int x = 0; x < config.nx; ++x)
      if (fill[static_cast<size_t>(x)] >= 0.5) furthest = x;
    front.push_back(units.metres(furthest + 1.0) / a);
  }
  if (steps_run) *steps_run = engine->step_count();
  return front;
}

inline std::vector<double> dam_break_reference(const DamBreakOptions& o) {
  return dam_break_front(o, {fluid::CollisionKind::kTrt, true}, 0.0, o.reference_mach, nullptr);
}

inline FluidPoint dam_break_point(const DamBreakOptions& o, const std::vector<double>& reference,
                                  const FluidOperator& op, double tau, double mach) {
  FluidPoint point;
  point.flow = "dam_break";
  point.op = op.name();
  point.tau = tau;
  point.mach = mach;
  const std::vector<double> front = dam_break_front(o, op, tau, mach, &point.steps);
  if (front.empty()) {
    point.verdict = Verdict::kUnstable;
    point.error = std::nan("");
    return point;
  }
  for (size_t i = 0; i < front.size(); ++i)
    point.error = std::max(point.error, std::fabs(front[i] - reference[i]) / reference[i]);
  point.verdict = point.error > kInaccurateError ? Verdict::kInaccurate : Verdict::kStable;
  return point;
}

}  // namespace cosim::stability_map
