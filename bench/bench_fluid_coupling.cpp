// Cost of the fluid-grain coupling per step, as a fraction of the fluid step:
// 400 grains of hydraulic radius 3.5 cells (a packed
// column at 10 cells per diameter with kappa = 0.7) moving through a tank
// of 800 x 480 cells, 400 deep. Three timings in the same process, on the
// same lattice and thread count:
//   fluid      steps of the tank without grains;
//   placement  set_grains (rasterisation, covering, refilling);
//   coupled    steps with the grains in (their links and the force sums).
// coupling_fraction = (placement + coupled - fluid) / fluid. Prints
// key=value lines; never fails on timing.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "free_surface_lbm.h"

namespace {

using namespace cosim::fluid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::unique_ptr<LbmEngine> make_tank(int threads) {
  LbmConfig config;
  config.nx = 800;
  config.ny = 480;
  config.tau = 0.51;
  config.collision = CollisionKind::kTrt;
  config.smagorinsky = true;
  config.gravity = 1.6e-5;
  config.threads = threads;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  std::vector<double> fill(static_cast<size_t>(config.nx) * config.ny, 0.0);
  for (int y = 0; y < 400; ++y)
    for (int x = 0; x < config.nx; ++x) fill[static_cast<size_t>(y) * config.nx + x] = 1.0;
  engine->initialise(fill, {});
  return engine;
}

// 20 x 20 grains on a 10-cell grid, two fluid cells between neighbours.
std::vector<GrainDisc> column(double t) {
  std::vector<GrainDisc> grains;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      GrainDisc d;
      d.radius = 3.5;
      d.vx = 0.004 * std::cos(0.01 * t + 0.3 * j);
      d.vy = -0.002 * std::sin(0.01 * t + 0.7 * i);
      d.omega = 0.001 * std::sin(0.02 * t + i + j);
      d.x = 10.0 + 10.0 * i + 0.4 * std::sin(0.01 * t + 0.3 * j);
      d.y = 8.0 + 10.0 * j + 0.2 * std::cos(0.01 * t + 0.7 * i);
      grains.push_back(d);
    }
  }
  return grains;
}

void measure(int threads, int steps) {
  auto plain = make_tank(threads);
  for (int s = 0; s < 20; ++s) plain->step();  // warm up
  auto start = Clock::now();
  for (int s = 0; s < steps; ++s) plain->step();
  const double fluid = seconds_since(start);

  auto coupled = make_tank(threads);
  coupled->set_grains(column(0), true);
  for (int s = 0; s < 20; ++s) {
    coupled->set_grains(column(s), false);
    coupled->step();
  }
  double placement = 0, stepping = 0;
  for (int s = 0; s < steps; ++s) {
    const auto grains = column(20 + s);
    start = Clock::now();
    coupled->set_grains(grains, false);
    placement += seconds_since(start);
    start = Clock::now();
    coupled->step();
    stepping += seconds_since(start);
  }
  const double links = stepping - fluid;
  std::printf("coupling_%dt_fluid_step_ms=%.4f\n", threads, 1e3 * fluid / steps);
  std::printf("coupling_%dt_placement_ms=%.4f\n", threads, 1e3 * placement / steps);
  std::printf("coupling_%dt_coupled_step_ms=%.4f\n", threads, 1e3 * stepping / steps);
  std::printf("coupling_%dt_placement_fraction=%.4f\n", threads, placement / fluid);
  std::printf("coupling_%dt_links_fraction=%.4f\n", threads, links / fluid);
  std::printf("coupling_%dt_coupling_fraction=%.4f\n", threads, (placement + links) / fluid);
}

}  // namespace

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 200;
  std::printf("coupling_grains=400\ncoupling_lattice=800x480\ncoupling_steps=%d\n", steps);
  measure(1, steps);
  if (omp_get_max_threads() > 1) measure(2, steps);
  return 0;
}
