// Fluid kernel throughput against the memory-bandwidth roofline measured in
// the same process. Prints key=value lines; never fails on timing.
//
// The shared host's memory bandwidth moves by 10-30% from minute to minute,
// so one copy and one kernel pass can disagree on the machine they saw. The
// periodic cases therefore run in rounds: each round measures the copy and
// then every case, and each fraction is the median over rounds of the
// round's kernel rate over the same round's roofline.
//
// Bytes-per-cell model of the fused stream-collide, streamed in place: every
// update reads 9 distributions and writes 9 to the same places, plus one
// node byte, so 18 * sizeof(storage) + 1 bytes. Writing lines it has just
// read, the kernel moves no write-allocate bytes (the two-lattice pull moved
// about 216 per cell for the same 145 counted). The STREAM-style copy counts
// its bytes the same way (one read and one write per element,
// write-allocate not counted), so the ratio of the two is the fraction of
// the roofline reached.
#include <google/protobuf/text_format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "scene.pb.h"
#include "scene_setup.h"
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
class StreamCopy {
 public:
  explicit StreamCopy(int threads) : threads_(threads), a_(kCount), b_(kCount) {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int64_t i = 0; i < kCount; ++i) {
      a_[static_cast<size_t>(i)] = 1.0 + static_cast<double>(i % 7);
      b_[static_cast<size_t>(i)] = 0.0;
    }
  }
  double bandwidth(int repeats) {
    double best = 1e30;
    for (int repeat = 0; repeat < repeats; ++repeat) {
      double* __restrict to = b_.data();
      const double* __restrict from = a_.data();
      const auto start = Clock::now();
#pragma omp parallel for num_threads(threads_) schedule(static)
      for (int64_t i = 0; i < kCount; ++i) to[i] = from[i];
      best = std::min(best, seconds_since(start));
      std::swap(a_, b_);
    }
    return 2.0 * static_cast<double>(kCount) * sizeof(double) / best;
  }

 private:
  static constexpr int64_t kCount = int64_t{16} << 20;  // 16 Mi doubles = 128 MiB
  int threads_;
  std::vector<double> a_, b_;
};

// The kernel's memory traffic without its arithmetic: the nine pulls of a
// D2Q9 lattice (planes of (n + 2)^2 doubles, six of them shifted by a cell)
// copied cell by cell to the nine destination planes with ordinary stores,
// rows in bands of 8 handed out like the engine's tile rows. Its rate is the
// ceiling of any kernel with this access pattern and ordinary stores on this
// machine. Its roofline counts 18 values per cell (no node byte).
class PullStream {
 public:
  PullStream(int n, int threads)
      : n_(n), width_(static_cast<size_t>(n) + 2), plane_(width_ * width_ + 8), threads_(threads) {
    for (auto& lattice : lattice_) lattice.assign(9 * plane_, 0.01);
  }
  double mlups(int steps) {
    const int64_t w = static_cast<int64_t>(width_);
    const int64_t pull[9] = {0, -1, -w, 1, w, -w - 1, -w + 1, w + 1, w - 1};
    const int bands = (n_ + 7) / 8;
    const auto start = Clock::now();
    for (int s = 0; s < steps; ++s) {
      const double* __restrict from = lattice_[s % 2].data();
      double* __restrict to = lattice_[1 - s % 2].data();
#pragma omp parallel for num_threads(threads_) schedule(dynamic, 1)
      for (int band = 0; band < bands; ++band) {
        for (int y = band * 8; y < std::min(n_, band * 8 + 8); ++y) {
          const size_t row = static_cast<size_t>(y + 1) * width_ + 1;
          const size_t p = plane_;
#pragma omp simd
          for (size_t c = row; c < row + static_cast<size_t>(n_); ++c)
            for (int q = 0; q < 9; ++q) to[q * p + c] = from[q * p + c - pull[q]];
        }
      }
    }
    return static_cast<double>(n_) * n_ * steps / seconds_since(start) / 1e6;
  }

 private:
  int n_;
  size_t width_, plane_;
  int threads_;
  std::vector<double> lattice_[2];
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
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

std::unique_ptr<cosim::fluid::LbmEngine> periodic_pure_fluid(int n, CollisionKind op,
                                                             StoragePrecision precision,
                                                             int threads) {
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
  return engine;
}

KernelRun run_steps(cosim::fluid::LbmEngine& engine, int steps) {
  const int64_t before = engine.total_cell_updates();
  const auto start = Clock::now();
  for (int s = 0; s < steps; ++s) engine.step();
  KernelRun run;
  run.seconds = seconds_since(start);
  run.updates = engine.total_cell_updates() - before;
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
  const int steps = quick ? 3 : 10;  // per case and round
  const int rounds = quick ? 1 : 7;
  const int max_threads = std::min(2, omp_get_num_procs());

  struct Case {
    Case() = default;
    Case(const char* case_name, CollisionKind case_op, StoragePrecision case_precision,
         int case_threads)
        : name(case_name), op(case_op), precision(case_precision), threads(case_threads) {}
    const char* name = "";
    CollisionKind op = CollisionKind::kTrt;
    StoragePrecision precision = StoragePrecision::kDouble;
    int threads = 1;
    std::unique_ptr<cosim::fluid::LbmEngine> engine;
    std::vector<double> mlups, fractions;
  };
  Case cases[4];
  cases[0] = {"periodic1024_trt_double_2t", CollisionKind::kTrt, StoragePrecision::kDouble,
              max_threads};
  cases[1] = {"periodic1024_bgk_double_2t", CollisionKind::kBgk, StoragePrecision::kDouble,
              max_threads};
  cases[2] = {"periodic1024_trt_float_2t", CollisionKind::kTrt, StoragePrecision::kFloat,
              max_threads};
  cases[3] = {"periodic1024_trt_double_1t", CollisionKind::kTrt, StoragePrecision::kDouble, 1};
  for (Case& c : cases) c.engine = periodic_pure_fluid(lattice, c.op, c.precision, c.threads);

  StreamCopy copy_1(1), copy(max_threads);
  PullStream pull_stream(lattice, max_threads);
  std::vector<double> bandwidths, bandwidths_1, pull_fractions, kernel_over_pull;
  for (int round = 0; round < rounds; ++round) {
    const double bw_1 = copy_1.bandwidth(4);
    const double bw = copy.bandwidth(4);
    bandwidths_1.push_back(bw_1);
    bandwidths.push_back(bw);
    for (Case& c : cases) {
      const KernelRun run = run_steps(*c.engine, steps);
      const double roofline = (c.threads == 1 ? bw_1 : bw) / bytes_per_cell(c.precision) / 1e6;
      c.mlups.push_back(run.mlups);
      c.fractions.push_back(run.mlups / roofline);
    }
    const double pull = pull_stream.mlups(steps);
    pull_fractions.push_back(pull / (bw / 144.0 / 1e6));
    kernel_over_pull.push_back(cases[0].mlups.back() / pull);
  }
  std::printf("rounds=%d\n", rounds);
  std::printf("stream_copy_threads=%d\n", max_threads);
  std::printf("stream_copy_bandwidth_gb_s=%.3f\n", median(bandwidths) / 1e9);
  std::printf("stream_copy_bandwidth_min_gb_s=%.3f\n",
              *std::min_element(bandwidths.begin(), bandwidths.end()) / 1e9);
  std::printf("stream_copy_bandwidth_max_gb_s=%.3f\n",
              *std::max_element(bandwidths.begin(), bandwidths.end()) / 1e9);
  std::printf("stream_copy_bandwidth_1thread_gb_s=%.3f\n", median(bandwidths_1) / 1e9);
  std::printf("bytes_per_cell_double=%.0f\n", bytes_per_cell(StoragePrecision::kDouble));
  std::printf("bytes_per_cell_float=%.0f\n", bytes_per_cell(StoragePrecision::kFloat));
  for (const Case& c : cases) {
    std::printf("%s_mlups=%.2f\n", c.name, median(c.mlups));
    std::printf("%s_roofline_fraction=%.3f\n", c.name, median(c.fractions));
    std::printf("%s_roofline_fraction_min=%.3f\n", c.name,
                *std::min_element(c.fractions.begin(), c.fractions.end()));
    std::printf("%s_roofline_fraction_max=%.3f\n", c.name,
                *std::max_element(c.fractions.begin(), c.fractions.end()));
  }
  std::vector<double> float_over_double;
  for (size_t r = 0; r < cases[0].mlups.size(); ++r)
    float_over_double.push_back(cases[2].mlups[r] / cases[0].mlups[r]);
  std::printf("float_over_double_trt_2t=%.3f\n", median(float_over_double));
  std::printf("pull_stream_double_2t_roofline_fraction=%.3f\n", median(pull_fractions));
  std::printf("periodic1024_trt_double_2t_over_pull_stream=%.3f\n", median(kernel_over_pull));
  for (Case& c : cases) c.engine.reset();

  std::string description;
  int64_t lattice_cells = 0;
  const KernelRun dam =
      dam_break("TRT", quick ? 40 : 80, max_threads, quick ? 0.5 : 2.0, description, lattice_cells);
  const double dam_roofline = median(bandwidths) / bytes_per_cell(StoragePrecision::kDouble) / 1e6;
  std::printf("dam_break_operator=%s\n", description.c_str());
  std::printf("dam_break_lattice_cells=%lld\n", static_cast<long long>(lattice_cells));
  std::printf("dam_break_active_updates=%lld\n", static_cast<long long>(dam.updates));
  std::printf("dam_break_seconds=%.3f\n", dam.seconds);
  std::printf("dam_break_mlups=%.2f\n", dam.mlups);
  std::printf("dam_break_roofline_fraction=%.3f\n", dam.mlups / dam_roofline);

  // The same dam break on a lattice large enough for both threads (the one
  // above runs on one, below the kernel's parallel threshold), per active
  // cell against the periodic lattice's rate on as many threads.
  const KernelRun dam_2t = dam_break("TRT", quick ? 160 : 240, max_threads, quick ? 0.05 : 0.25,
                                     description, lattice_cells);
  std::printf("dam_break_2t_lattice_cells=%lld\n", static_cast<long long>(lattice_cells));
  std::printf("dam_break_2t_active_updates=%lld\n", static_cast<long long>(dam_2t.updates));
  std::printf("dam_break_2t_seconds=%.3f\n", dam_2t.seconds);
  std::printf("dam_break_2t_mlups=%.2f\n", dam_2t.mlups);
  std::printf("dam_break_2t_over_periodic_trt_double_2t=%.3f\n",
              dam_2t.mlups / median(cases[0].mlups));
  return EXIT_SUCCESS;
}
