// Grain engine cost on a dry column collapse: the custom DEM, Box2D and
// LAMMPS. Started by mpirun on N ranks, only LAMMPS runs (on N ranks; the
// other two are serial), and its lines say lammps_ranks=N.
//
// A dense polydisperse column (tiles of the compacted spl09 sample, d from 0.8
// to 1.2 mm, 2500 kg/m^3, mu = 0.5) stands against the left wall and is
// released at t = 0 to collapse to the right. Each engine runs 30 ms of the
// collapse as a warm-up, then is timed over the next steps. The DEM runs with a stiffness that
// keeps overlaps under 1 % of a diameter in the tallest column (k_n = 5e5 N/m per m, the stiffness
// the samples were compacted with, so that they start in equilibrium) and about 50 steps per
// contact of two mean grains; Box2D runs at its own step (a tenth of a radius at the free-fall
// speed of the column), so the cost per simulated time is reported as well as per step.
//
// Prints key=value lines; never fails on timing. One core (the engines are
// serial). Per-step costs are the fastest of five timed chunks (*_mean: their
// mean), since other jobs on a shared machine only ever slow a chunk down.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "dem_engine.h"
#include "grain_engine.h"
#include "lammps_ranks.h"
#include "sample_generation.h"

namespace {

using cosim::grain::BetaDiameterDistribution;
using cosim::grain::GrainEngine;
using cosim::grain::GrainEngineConfig;

constexpr double kDensity = 2500;
constexpr double kStiffness = 5e5;
constexpr double kAlpha = 0.3;

// A dense column: the committed spl09 sample (407 grains, 10 mm x 38 mm,
// compacted by grain_make_samples), tiled side by side and on top of itself,
// keeping the `count` lowest grains.
struct Column {
  std::vector<cosim::grain::SampleGrain> grains;
  double height = 0;
};

Column make_column(const std::string& sample_path, int count, int blocks_wide) {
  const auto block = cosim::grain::load_sample_csv(sample_path);
  double block_top = 0;
  for (const auto& g : block) block_top = std::max(block_top, g.y + g.r);
  const int blocks_high = (count + blocks_wide * static_cast<int>(block.size()) - 1) /
                          (blocks_wide * static_cast<int>(block.size()));
  Column column;
  for (int by = 0; by < blocks_high; ++by) {
    for (int bx = 0; bx < blocks_wide; ++bx) {
      for (auto g : block) {
        g.x += bx * 10e-3;
        g.y += by * block_top;
        column.grains.push_back(g);
      }
    }
  }
  std::stable_sort(column.grains.begin(), column.grains.end(),
                   [](const auto& a, const auto& b) { return a.y < b.y; });
  column.grains.resize(static_cast<std::size_t>(count));
  for (const auto& g : column.grains) column.height = std::max(column.height, g.y + g.r);
  return column;
}

struct Timing {
  double seconds = 0;       // fastest chunk
  double mean_seconds = 0;  // mean chunk
  int steps = 0;
  double step = 0;
  double max_overlap = 0;
  double contacts = 0;
};

Timing run(const std::string& name, const Column& column, double warm_time, int timed_steps,
           int max_warm_steps) {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = kAlpha, .beta = 1.0, .mu = 0.5};
  config.box2d_reference_radius = 0.5e-3;
  config.max_dt_fraction = 0.1;
  auto engine = cosim::grain::make_grain_engine(name, config);
  for (const auto& g : column.grains) {
    engine->add_disc({.radius = g.r, .density = kDensity, .x = g.x, .y = g.y});
  }
  const double height = column.height;
  engine->add_wall({0, 0, 4.0, 0});
  engine->add_wall({0, 0, 0, 2 * height});
  engine->add_wall({4.0, 0, 4.0, 2 * height});

  Timing timing;
  if (name == "dem" || name == "lammps") {
    // 50 steps per contact of two mean grains (d = 1 mm).
    const double mean_mass = kDensity * std::numbers::pi * 0.25e-6;
    const double omega = std::sqrt(kStiffness / (0.5 * mean_mass));
    const double contact_time = std::numbers::pi / (omega * std::sqrt(1 - kAlpha * kAlpha));
    timing.step = std::min(contact_time / 50, 0.099 * engine->critical_time_step());
  } else {
    timing.step = 0.1 * 0.5e-3 / std::sqrt(2 * 9.81 * height);
  }
  const int warm_steps = std::min(max_warm_steps, static_cast<int>(warm_time / timing.step));
  engine->advance(warm_steps * timing.step, warm_steps);
  // Five timed chunks; the fastest stands for the engine (the machine is
  // shared, and other jobs only ever slow a chunk down), the mean is printed
  // beside it.
  constexpr int kChunks = 5;
  const int chunk_steps = std::max(1, timed_steps / kChunks);
  double best = 1e300, total = 0;
  for (int chunk = 0; chunk < kChunks; ++chunk) {
    const auto start = std::chrono::steady_clock::now();
    engine->advance(chunk_steps * timing.step, chunk_steps);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, seconds);
    total += seconds;
  }
  timing.seconds = best;
  timing.mean_seconds = total / kChunks;
  timing.steps = chunk_steps;
  if (auto* dem = dynamic_cast<cosim::grain::DemEngine*>(engine.get())) {
    timing.max_overlap = dem->max_overlap();
    timing.contacts = static_cast<double>(dem->contact_count());
  }
  return timing;
}

}  // namespace

int main(int argc, char** argv) {
  if (cosim::grain::lammps::start_ranks() != 0) return cosim::grain::lammps::follow_rank0();
  const int ranks = cosim::grain::lammps::world_size();
  // The sample sits at ../scenes/samples/spl09.csv from this source file.
  std::string sample = std::string(__FILE__);
  sample = sample.substr(0, sample.rfind('/')) + "/../scenes/samples/spl09.csv";
  if (argc > 1) sample = argv[1];
  std::printf("bench=grain_dry_collapse\n");
  std::printf("k_n=%g alpha=%g mu=0.5 density=%g d_min=0.0008 d_max=0.0012\n", kStiffness, kAlpha,
              kDensity);
  struct Case {
    int count, columns;
    double warm_time;
    int dem_steps, box2d_steps, lammps_steps, max_warm_steps, box2d_max_warm_steps;
  };
  // 100,000 grains: a short warm-up (the column barely starts to move), as
  // LAMMPS takes about 2 us per grain-step; Box2D, at up to 80 us per
  // grain-step on a loaded machine, warms up over 10 steps and is timed over
  // 10 (its cost is per step).
  const Case cases[] = {{400, 10, 0.03, 20000, 2000, 2000, 1 << 30, 1 << 30},
                        {10000, 50, 0.03, 2000, 100, 200, 1 << 30, 1 << 30},
                        {100000, 200, 0.03, 100, 10, 25, 200, 10}};
  for (const Case& c : cases) {
    const Column column = make_column(sample, c.count, c.columns / 10);
    const Timing lammps = run("lammps", column, c.warm_time, c.lammps_steps, c.max_warm_steps);
    const double lammps_us = lammps.seconds / (lammps.steps * double(c.count)) * 1e6;
    const std::string n = std::to_string(c.count);
    std::printf(
        "n=%s lammps_ranks=%d lammps_step_s=%.4g lammps_us_per_grain_step=%.4f "
        "lammps_us_per_grain_step_mean=%.4f\n",
        n.c_str(), ranks, lammps.step, lammps_us,
        lammps.mean_seconds / (lammps.steps * double(c.count)) * 1e6);
    std::fflush(stdout);
    if (ranks > 1) continue;
    const Timing dem = run("dem", column, c.warm_time, c.dem_steps, c.max_warm_steps);
    const Timing box2d = run("box2d", column, c.warm_time, c.box2d_steps, c.box2d_max_warm_steps);
    std::printf("n=%d column_width_m=%.4f column_height_m=%.4f warm_time_s=%g\n", c.count,
                c.columns * 1e-3, column.height, c.warm_time);
    const double dem_us = dem.seconds / (dem.steps * double(c.count)) * 1e6;
    const double box2d_us = box2d.seconds / (box2d.steps * double(c.count)) * 1e6;
    // Cost of one simulated millisecond, per grain.
    const double dem_us_per_ms = dem_us * 1e-3 / dem.step;
    const double box2d_us_per_ms = box2d_us * 1e-3 / box2d.step;
    std::printf("n=%s ratio_lammps_over_dem_per_step=%.4f\n", n.c_str(), lammps_us / dem_us);
    std::printf(
        "n=%s dem_step_s=%.4g dem_us_per_grain_step=%.4f dem_ns_per_contact_step=%.2f "
        "dem_contacts_per_grain=%.3f dem_max_overlap_over_d=%.4f dem_target_us=0.04\n",
        n.c_str(), dem.step, dem_us, dem.seconds / (dem.steps * dem.contacts) * 1e9,
        dem.contacts / c.count, dem.max_overlap / 1e-3);
    std::printf(
        "n=%s box2d_step_s=%.4g box2d_us_per_grain_step=%.4f "
        "box2d_us_per_grain_step_mean=%.4f\n",
        n.c_str(), box2d.step, box2d_us,
        box2d.mean_seconds / (box2d.steps * double(c.count)) * 1e6);
    std::printf("n=%s dem_us_per_grain_step_mean=%.4f\n", n.c_str(),
                dem.mean_seconds / (dem.steps * double(c.count)) * 1e6);
    std::printf(
        "n=%s ratio_dem_over_box2d_per_step=%.4f ratio_dem_over_box2d_per_simulated_time=%.4f "
        "dem_us_per_grain_simulated_ms=%.3f box2d_us_per_grain_simulated_ms=%.3f\n",
        n.c_str(), dem_us / box2d_us, dem_us_per_ms / box2d_us_per_ms, dem_us_per_ms,
        box2d_us_per_ms);
    std::fflush(stdout);
  }
  return 0;
}
