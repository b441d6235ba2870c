// Shared by test_lammps_collapse.cpp and test_lammps_collapse_long.cpp: the
// dry collapse of the spl07 sample (scenes/samples/spl07.csv, 316 discs) in
// spl07's tank with its contact law, gate released at t = 0, run by one
// engine, with the front of the pile attached to the left wall sampled
// every 0.01 s.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "grain_scene.h"
#include "scene_loader.h"

namespace cosim::grain::lammps_collapse {

struct Collapse {
  double runout = 0;         // m, front - column width
  double height = 0;         // m, top of the pile
  double settling_time = 0;  // s, from front_settling_time
  double wall_seconds = 0;   // s of computer time
  int grains = 0;
  BodyStates final_states;
};

inline std::string spl07_dry_scene(const std::string& engine, double dt_fraction) {
  return R"(
name: "spl07_dry"
domain { length: 0.3296 height: 0.0618 gravity: 9.81 }
grains {
  engine: ")" +
         engine + R"("
  material { density: 2500 }
  contact { k_n: 5.0e5 alpha: 0.3 beta: 1.0 mu: 0.5 mu_wall: 0.5 }
  grain_file: ")" +
         std::string(COSIM_SOURCE_DIR) +
         R"(/scenes/samples/spl07.csv"
  dem { max_dt_fraction: )" +
         std::to_string(dt_fraction) + R"( }
  gate_x: 0.010
  gate_release_T: 0
}
run { end { seconds: 1 } }
)";
}

inline Collapse run_collapse(const std::string& engine_name, double end_seconds,
                             double dt_fraction = 0.1) {
  const LoadedScene loaded =
      parse_scene_text(spl07_dry_scene(engine_name, dt_fraction), "spl07_dry.pbtxt");
  GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
  release_gate(setup);
  GrainEngine& engine = *setup.engine;
  const double interval = 0.01;
  const int substeps = setup.substeps_for(interval);
  const double tolerance = 0.05 * setup.mean_radius;
  std::vector<double> times, fronts;
  BodyStates s;
  const auto start = std::chrono::steady_clock::now();
  const int outputs = static_cast<int>(std::lround(end_seconds / interval));
  for (int k = 1; k <= outputs; ++k) {
    engine.advance(interval, substeps);
    engine.read_states(s);
    times.push_back(k * interval);
    fronts.push_back(front_position(s, tolerance));
  }
  Collapse result;
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const DepositAnalysis deposit = analyse_deposit(s, setup.column_width, tolerance);
  result.runout = deposit.runout;
  result.height = deposit.final_height;
  result.settling_time = front_settling_time(times, fronts, deposit.runout);
  result.grains = static_cast<int>(engine.body_count());
  result.final_states = s;
  std::printf(
      "%s spl07 dry to %.2f s: %d grains, run-out %.3f mm, height %.3f mm, front settled "
      "at %.3f s (%.1f s of computer time, %d sub-steps per 0.01 s)\n",
      engine_name.c_str(), end_seconds, result.grains, 1e3 * result.runout, 1e3 * result.height,
      result.settling_time, result.wall_seconds, substeps);
  return result;
}

}  // namespace cosim::grain::lammps_collapse
