// Fluid kernel throughput against the memory-bandwidth roofline measured in
// the same process. Prints key=value lines; never fails on timing.
//
// Bytes-per-cell model of the fused pull stream-collide (two lattices):
// every update reads 9 distributions and writes 9, plus one node byte, so
// 18 * sizeof(storage) + 1 bytes. The STREAM-style copy counts its bytes the
// same way (one read and one write per element, write-allocate not counted),
// so the ratio of the two is the fraction of the roofline reached.
#include <google/protobuf/text_format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "lbm_model.h"
#include "scene.pb.h"
#include "units.h"

namespace {

using cosim::fluid::CollisionKind;
using cosim::fluid::LbmConfig;
using cosim::fluid::StoragePrecision;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Best of several parallel copies of a 128 MiB double array (read + write bytes per second).
double stream_copy_bandwidth(int threads) {
  const size_t n = size_t{16} << 20;  // 16 Mi doubles = 128 MiB per array
  std::vector<double> a(n), b(n);
  const int64_t count = static_cast<int64_t>(n);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t i = 0; i < count; ++i) {
    a[i] = 1.0 + static_cast<double>(i % 7);
    b[i] = 0.0;
  }
  double best = 1e30;
  for (int repeat = 0; repeat < 8; ++repeat) {
    const auto start = Clock::now();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int64_t i = 0; i < count; ++i) b[i] = a[i];
    best = std::min(best, seconds_since(start));
    std::swap(a, b);
  }
  return 2.0 * static_cast<double>(n * sizeof(double)) / best;
}

double bytes_per_cell(StoragePrecision precision) {
  const double storage = precision == StoragePrecision::kFloat ? 4.0 : 8.0;
  return 18.0 * storage + 1.0;
}

struct KernelRun {
  double mlups = 0;
  double seconds = 0;
  int64_t updates = 0;
};

KernelRun periodic_pure_fluid(int n, CollisionKind op, StoragePrecision precision, int threads,
                              int steps) {
  LbmConfig config;
  config.nx = n;
  config.ny = n;
  config.tau = 0.6;
  config.collision = op;
  config.left = config.right = config.bottom = config.top = cosim::fluid::BoundaryKind::kPeriodic;
  config.threads = threads;
  auto engine = cosim::fluid::make_lbm_engine(config, precision);
  engine->initialise_uniform(1.0, 0.01, 0.005);
  for (int s = 0; s < 3; ++s) engine->step();  // first touch and warm caches
  const int64_t before = engine->total_cell_updates();
  const auto start = Clock::now();
  for (int s = 0; s < steps; ++s) engine->step();
  KernelRun run;
  run.seconds = seconds_since(start);
  run.updates = engine->total_cell_updates() - before;
  run.mlups = static_cast<double>(run.updates) / run.seconds / 1e6;
  return run;
}

KernelRun dam_break(const std::string& op, double cells_per_h0, int threads, double end_T,
                    std::string& description, int64_t& lattice_cells) {
  omp_set_num_threads(threads);
  const std::string text = R"(
name: "bench_dam_break"
domain { length: 0.5 height: 0.15 }
fluid {
  density: 1000 kinematic_viscosity: 1.0e-6 h0: 0.1
  water { x0: 0 x1: 0.1 y0: 0 y1: 0.1 }
  resolution { cells_per_reference: )" +
                           std::to_string(cells_per_h0) + R"( }
  collision { op: )" + op + R"( smagorinsky: true }
}
)";
  cosim::scene::Scene scene;
  google::protobuf::TextFormat::ParseFromString(text, &scene);
  const cosim::LatticeUnits units = cosim::derive_lattice_units(scene);
  LbmConfig config = cosim::fluid::lbm_config_from_scene(scene, units);
  config.threads = threads;
  auto engine = cosim::fluid::make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise(cosim::fluid::initial_fill_from_scene(scene, units), {});
  const int64_t steps = cosim::to_steps(end_T * cosim::reference_time(scene), units.dt);
  const auto start = Clock::now();
  for (int64_t s = 0; s < steps; ++s) engine->step();
  KernelRun run;
  run.seconds = seconds_since(start);
  run.updates = engine->total_cell_updates();
  run.mlups = static_cast<double>(run.updates) / run.seconds / 1e6;
  description = engine->description();
  lattice_cells = static_cast<int64_t>(config.nx) * config.ny;
  return run;
}

}  // namespace

int main(int argc, char** argv) {
  // --quick: smaller runs for a smoke test.
  const bool quick = argc > 1 && std::string(argv[1]) == "--quick";
  const int lattice = 1024;
  const int steps = quick ? 5 : 30;
  const int max_threads = std::min(2, omp_get_num_procs());

  const double bandwidth_1 = stream_copy_bandwidth(1);
  const double bandwidth = stream_copy_bandwidth(max_threads);
  std::printf("stream_copy_threads=%d\n", max_threads);
  std::printf("stream_copy_bandwidth_gb_s=%.3f\n", bandwidth / 1e9);
  std::printf("stream_copy_bandwidth_1thread_gb_s=%.3f\n", bandwidth_1 / 1e9);
  std::printf("bytes_per_cell_double=%.0f\n", bytes_per_cell(StoragePrecision::kDouble));
  std::printf("bytes_per_cell_float=%.0f\n", bytes_per_cell(StoragePrecision::kFloat));

  struct Case {
    const char* name;
    CollisionKind op;
    StoragePrecision precision;
    int threads;
  };
  const Case cases[] = {
      {"periodic1024_trt_double_2t", CollisionKind::kTrt, StoragePrecision::kDouble, max_threads},
      {"periodic1024_bgk_double_2t", CollisionKind::kBgk, StoragePrecision::kDouble, max_threads},
      {"periodic1024_trt_float_2t", CollisionKind::kTrt, StoragePrecision::kFloat, max_threads},
      {"periodic1024_trt_double_1t", CollisionKind::kTrt, StoragePrecision::kDouble, 1},
  };
  for (const Case& c : cases) {
    const KernelRun run = periodic_pure_fluid(lattice, c.op, c.precision, c.threads, steps);
    const double bw = c.threads == 1 ? bandwidth_1 : bandwidth;
    const double roofline = bw / bytes_per_cell(c.precision) / 1e6;
    std::printf("%s_mlups=%.2f\n", c.name, run.mlups);
    std::printf("%s_roofline_mlups=%.2f\n", c.name, roofline);
    std::printf("%s_roofline_fraction=%.3f\n", c.name, run.mlups / roofline);
  }

  std::string description;
  int64_t lattice_cells = 0;
  const KernelRun dam =
      dam_break("TRT", quick ? 40 : 80, max_threads, quick ? 0.5 : 2.0, description, lattice_cells);
  const double dam_roofline = bandwidth / bytes_per_cell(StoragePrecision::kDouble) / 1e6;
  std::printf("dam_break_operator=%s\n", description.c_str());
  std::printf("dam_break_lattice_cells=%lld\n", static_cast<long long>(lattice_cells));
  std::printf("dam_break_active_updates=%lld\n", static_cast<long long>(dam.updates));
  std::printf("dam_break_seconds=%.3f\n", dam.seconds);
  std::printf("dam_break_mlups=%.2f\n", dam.mlups);
  std::printf("dam_break_roofline_fraction=%.3f\n", dam.mlups / dam_roofline);
  return EXIT_SUCCESS;
}
