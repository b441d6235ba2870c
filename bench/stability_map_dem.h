// Stability map of the custom DEM over (dt / critical dt, restitution).
//
// Two cases per point, both with make_grain_engine("dem"), the linear
// spring-dashpot without clamping (N may pull while the overlap closes), so
// that the continuous-time restitution is exactly
// e = exp(-pi alpha / sqrt(1 - alpha^2)) (the contact law without clamping):
//
// - a head-on binary collision of two equal discs, no gravity, no friction:
//   the measured restitution -v_rel,after / v_rel,before against that e;
// - a resting column of three discs on a floor under gravity, started with
//   each contact 1% of a radius short of its static overlap so that it rings:
//   the column's kinetic energy over 400 oscillation periods of the pair
//   contact must stay below its initial elastic energy (a damped or
//   conservative integrator cannot gain energy).
//
// A point is unstable when the collision gains energy (e > 1), the discs
// pass through each other, or the column gains energy or leaves its place;
// inaccurate when |e_measured / e - 1| > 10%; stable otherwise.
//
// The critical step is the engine's (critical_time_step(): the lightest pair,
// reduced mass m/2, 2/omega (sqrt(1 + alpha^2) - alpha)).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "grain_engine.h"

namespace cosim::stability_map {

struct DemPoint {
  double dt_fraction = 0;  // dt / critical dt
  double restitution = 0;  // target e
  double alpha = 0;
  double measured_restitution = 0;  // binary collision; NaN if it never separated
  double restitution_error = 0;     // |measured/e - 1|
  double pile_energy_ratio = 0;     // peak kinetic energy / initial elastic energy
  std::string verdict;              // stable, inaccurate, unstable
  std::string reason;               // what failed
};

inline double alpha_for_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

inline std::vector<double> default_dt_fractions() {
  return {0.01, 0.03, 0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 1.0, 1.1, 1.3, 1.6, 2.0};
}
inline std::vector<double> default_restitutions() {
  return {0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99};
}

struct DemMapOptions {
  double radius = 1e-3;       // m
  double density = 2500;      // kg/m^3
  double k_n = 1e5;           // N/m per m
  double speed = 0.1;         // m/s, relative approach speed
  double pile_periods = 400;  // of the pair contact
};

inline grain::GrainEngineConfig dem_config(double alpha, double gravity) {
  grain::GrainEngineConfig c;
  c.gravity = gravity;
  c.contact.k_n = DemMapOptions{}.k_n;
  c.contact.alpha = alpha;
  c.contact.beta = 0;
  c.contact.mu = 0;
  c.contact.k_t = 0;
  c.contact.clamp_normal = false;
  c.max_dt_fraction = 10;  // the map goes past the critical step on purpose
  return c;
}

inline DemPoint dem_point(double dt_fraction, double restitution, const DemMapOptions& o = {}) {
  DemPoint p;
  p.dt_fraction = dt_fraction;
  p.restitution = restitution;
  p.alpha = alpha_for_restitution(restitution);
  const double r = o.radius;
  const double mass = o.density * std::numbers::pi * r * r;
  const double omega_pair = std::sqrt(o.k_n / (0.5 * mass));
  bool unstable = false;

  // Binary collision.
  {
    auto engine = grain::make_grain_engine("dem", dem_config(p.alpha, 0.0));
    grain::Disc a{r, o.density, 0, -1.5 * r, 0, 0.5 * o.speed, 0, 0};
    grain::Disc b{r, o.density, 0, 1.5 * r, 0, -0.5 * o.speed, 0, 0};
    engine->add_disc(a);
    engine->add_disc(b);
    const double dt = dt_fraction * engine->critical_time_step();
    // Free flight to contact (r at 0.1 m/s), the contact (pi/omega), and as much again.
    const double duration = 2.0 * (r / o.speed + std::numbers::pi / omega_pair);
    const int64_t steps = static_cast<int64_t>(std::ceil(duration / dt));
    grain::BodyStates s;
    p.measured_restitution = std::nan("");
    for (int64_t i = 0; i < steps; ++i) {
      engine->advance(dt, 1);
      engine->read_states(s);
      const double gap = s.x[1] - s.x[0] - 2 * r;
      const double v_rel = s.vx[1] - s.vx[0];
      if (!std::isfinite(gap) || !std::isfinite(v_rel) || s.x[1] < s.x[0]) {
        unstable = true;
        p.reason = "the discs passed through each other";
        break;
      }
      if (gap > 0 && v_rel > 0 && i > 0) {
        p.measured_restitution = v_rel / o.speed;
        break;
      }
    }
    if (!unstable && std::isnan(p.measured_restitution)) {
      unstable = true;
      p.reason = "the discs never separated";
    }
    if (!unstable) {
      p.restitution_error = std::fabs(p.measured_restitution / restitution - 1.0);
      if (p.measured_restitution > 1.0 + 1e-9) {
        unstable = true;
        p.reason = "the collision gained energy (e > 1)";
      }
    }
  }

  // Resting column of three discs on a floor.
  {
    const double g = 9.81;
    auto engine = grain::make_grain_engine("dem", dem_config(p.alpha, g));
    engine->add_wall({-10 * r, 0, 10 * r, 0});
    // Static overlaps: floor carries 3 m g, the contacts above 2 m g and m g.
    const double d1 = 3 * mass * g / o.k_n, d2 = 2 * mass * g / o.k_n, d3 = mass * g / o.k_n;
    const double shortfall = 0.01 * r;  // each contact starts this much less compressed
    double y = r - d1 + shortfall;
    const double overlaps[3] = {d1, d2, d3};
    for (int i = 0; i < 3; ++i) {
      engine->add_disc({r, o.density, 0, 0, y, 0, 0, 0});
      if (i < 2) y += 2 * r - overlaps[i + 1] + shortfall;
    }
    const double dt = dt_fraction * engine->critical_time_step();
    // Elastic energy of the shortfall, the scale of everything that rings.
    const double e0 = 3 * 0.5 * o.k_n * shortfall * shortfall + 3 * mass * g * shortfall;
    const int64_t steps =
        static_cast<int64_t>(std::ceil(o.pile_periods * 2 * std::numbers::pi / omega_pair / dt));
    grain::BodyStates s;
    double peak = 0;
    bool column_failed = false;
    for (int64_t i = 0; i < steps && !column_failed; ++i) {
      engine->advance(dt, 1);
      if (i % 16 != 0 && i != steps - 1) continue;
      engine->read_states(s);
      double kinetic = 0;
      bool lost = false;
      for (size_t k = 0; k < s.size(); ++k) {
        kinetic += 0.5 * mass * (s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k]);
        if (!std::isfinite(s.y[k]) || std::fabs(s.x[k]) > r || s.y[k] < 0 || s.y[k] > 8 * r)
          lost = true;
      }
      if (!std::isfinite(kinetic)) lost = true;
      peak = std::max(peak, kinetic);
      if (lost || kinetic > e0) {
        column_failed = true;
        if (!p.reason.empty()) p.reason += "; ";
        p.reason += lost ? "the column left its place" : "the column gained energy";
      }
    }
    unstable = unstable || column_failed;
    p.pile_energy_ratio = peak / e0;
  }
  if (unstable) {
    p.verdict = "unstable";
  } else if (p.restitution_error > 0.10) {
    p.verdict = "inaccurate";
    p.reason = "restitution error above 10%";
  } else {
    p.verdict = "stable";
  }
  return p;
}

}  // namespace cosim::stability_map
