// Shared by test_collapse_rest.cpp and test_collapse_rest_long.cpp: a dry
// column collapse run to 10 sqrt(H/g), and the "at rest" check (see
// test_collapse_rest.cpp for the criterion and its reference).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "grain_scene.h"
#include "scene_loader.h"

namespace cosim::grain::collapse_rest {

struct CollapseCase {
  std::string engine = "dem";
  double aspect = 1;
  double mu_r = 0;
  bool rough_bed = false;
  bool epsd = false;
  double width = 0.006;  // m, column width L
  double k_n = 1e5;      // N/m per m
  double k_t = 2e4;      // N/m per m
};

struct CollapseResult {
  double worst_energy_ratio = 0;  // max_i KE_i/(m_i g d_i) at 10 sqrt(H/g)
  double rest_time_T = -1;        // first output time from which all stay at rest, sqrt(H/g)
  double runout_over_width = 0;
  int grains = 0;
};

constexpr double kGravity = 9.81;
constexpr double kDensity = 2500;
constexpr double kRestRatio = 1e-6;

inline std::string collapse_scene(const CollapseCase& c) {
  const double height = c.aspect * c.width;
  char text[2048];
  std::snprintf(text, sizeof text, R"(
name: "collapse_rest"
domain { length: 0.15 height: 0.05 gravity: 9.81 }
grains {
  engine: "%s"
  material { density: 2500 }
  contact { k_n: %g alpha: 0.3 beta: 1.0 mu: 0.5 mu_wall: 0.5 k_t: %g mu_r: %g
            rolling_model: %s }
  sample { beta_a: 2 beta_b: 2 d_min: 0.8e-3 d_max: 1.2e-3 column_width: %g
           column_height: %g count: 0 seed: 11 x0: 0 }
  dem { max_dt_fraction: 0.1 }
  gate_x: %g
  %s
}
run { end { seconds: 1 } }
)",
                c.engine.c_str(), c.k_n, c.k_t, c.mu_r, c.epsd ? "EPSD" : "CONSTANT", c.width,
                height, c.width, c.rough_bed ? "rough_bed { seed: 3 }" : "");
  return text;
}

inline CollapseResult collapse(const CollapseCase& c) {
  const LoadedScene loaded = parse_scene_text(collapse_scene(c), "collapse_rest.pbtxt");
  GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
  release_gate(setup);
  GrainEngine& engine = *setup.engine;
  const double time_scale = std::sqrt(setup.column_height / kGravity);
  const double interval = 0.01 * time_scale;
  const int substeps = setup.substeps_for(interval);
  CollapseResult result;
  result.grains = static_cast<int>(engine.body_count());
  BodyStates s;
  for (int k = 1; k <= 1000; ++k) {
    engine.advance(interval, substeps);
    engine.read_states(s);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double r = s.radius[i];
      const double m = kDensity * std::numbers::pi * r * r;
      const double energy = 0.5 * m * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) +
                            0.25 * m * r * r * s.omega[i] * s.omega[i];
      worst = std::max(worst, energy / (m * kGravity * 2 * r));
    }
    if (worst >= kRestRatio) {
      result.rest_time_T = -1;
    } else if (result.rest_time_T < 0) {
      result.rest_time_T = 0.01 * k;
    }
    result.worst_energy_ratio = worst;
  }
  const DepositAnalysis deposit = analyse_deposit(s, setup.column_width, 0.05 * setup.mean_radius);
  result.runout_over_width = deposit.runout / setup.column_width;
  std::printf(
      "%s a=%g mu_r=%g%s %s: %d grains, max KE/(m g d) at 10 sqrt(H/g) %.3e, at rest from "
      "%.2f sqrt(H/g), run-out/L %.2f\n",
      c.engine.c_str(), c.aspect, c.mu_r, c.epsd ? " EPSD" : "",
      c.rough_bed ? "rough bed" : "flat floor", result.grains, result.worst_energy_ratio,
      result.rest_time_T, result.runout_over_width);
  return result;
}

inline void expect_rest(const CollapseCase& c) {
  const CollapseResult r = collapse(c);
  EXPECT_LT(r.worst_energy_ratio, kRestRatio);
  EXPECT_GT(r.rest_time_T, 0);
}

}  // namespace cosim::grain::collapse_rest
