// The decomposed fluid against the single-process engine on the periodic
// 1024^2 lattice (TRT, double, driven by a body force): run under
// `mpirun -n R bench_fluid_ranks --threads T`. On one rank it times the
// single-process engine (make_lbm_engine) with T threads; on R > 1 ranks the
// slabs (decomposed_lbm.h). Prints key=value lines from rank 0, never fails
// on timing. Compare as interleaved pairs in one window (docs/scaling.md).
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "decomposition/decomposed_lbm.h"
#include "decomposition/slab_plan.h"
#include "free_surface_lbm.h"

namespace {

using cosim::fluid::BoundaryKind;
using cosim::fluid::LbmConfig;
using cosim::fluid::StoragePrecision;
namespace decomposition = cosim::fluid::decomposition;

struct Options {
  int n = 1024;
  int steps = 200;
  int warmup = 10;
  int threads = 1;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (flag == "--n") o.n = value;
    if (flag == "--steps") o.steps = value;
    if (flag == "--threads") o.threads = value;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const Options o = parse(argc, argv);
  LbmConfig config;
  config.nx = config.ny = o.n;
  config.tau = 0.6;
  config.left = config.right = config.bottom = config.top = BoundaryKind::kPeriodic;
  config.body_force_x = 1e-6;
  config.threads = o.threads;
  const std::vector<double> fill(static_cast<size_t>(o.n) * o.n, 1.0);
  const decomposition::SlabPlan plan = decomposition::plan_slabs(
      std::vector<int64_t>(static_cast<size_t>(o.n), o.n), o.n, ranks, true, 113, 8);

  double seconds = 0, communication = 0;
  int64_t bytes = 0, messages = 0;
  if (ranks == 1) {
    auto engine = cosim::fluid::make_lbm_engine(config, StoragePrecision::kDouble);
    engine->initialise(fill, {});
    for (int k = 0; k < o.warmup; ++k) engine->step();
    const double started = MPI_Wtime();
    for (int k = 0; k < o.steps; ++k) engine->step();
    seconds = MPI_Wtime() - started;
  } else {
    auto engine =
        decomposition::make_decomposed_lbm(config, StoragePrecision::kDouble, plan, MPI_COMM_WORLD);
    engine->initialise(fill, {});
    for (int k = 0; k < o.warmup; ++k) engine->step();
    const decomposition::HaloTraffic before = engine->traffic();
    MPI_Barrier(MPI_COMM_WORLD);
    const double started = MPI_Wtime();
    for (int k = 0; k < o.steps; ++k) engine->step();
    MPI_Barrier(MPI_COMM_WORLD);
    seconds = MPI_Wtime() - started;
    const decomposition::HaloTraffic after = engine->traffic();
    double local = after.seconds - before.seconds;
    MPI_Allreduce(&local, &communication, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    long long sent[2] = {after.bytes_sent - before.bytes_sent,
                         after.messages_sent - before.messages_sent};
    long long total[2] = {0, 0};
    MPI_Allreduce(sent, total, 2, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    bytes = total[0];
    messages = total[1];
  }
  if (rank == 0) {
    const double cells = static_cast<double>(o.n) * o.n;
    std::printf("case=periodic%d_trt_double ranks=%d threads_per_rank=%d steps=%d\n", o.n, ranks,
                o.threads, o.steps);
    std::printf("mlups=%.1f\n", cells * o.steps / seconds / 1e6);
    std::printf("seconds_per_step=%.6f\n", seconds / o.steps);
    std::printf("halo_bytes_per_step=%lld\n", static_cast<long long>(bytes / o.steps));
    std::printf("halo_messages_per_step=%lld\n", static_cast<long long>(messages / o.steps));
    std::printf("planned_halo_bytes_per_step=%lld\n",
                static_cast<long long>(plan.halo_bytes_per_step));
    std::printf("communication_seconds_per_step=%.6f\n", communication / o.steps);
  }
  MPI_Finalize();
  return 0;
}
