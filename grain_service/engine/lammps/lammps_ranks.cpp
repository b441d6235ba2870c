#include "lammps_ranks.h"

#include <lammps/library.h>
#include <mpi.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/state_bytes.h"
#include "lammps_engine.h"

namespace cosim::grain::lammps {
namespace {

int g_size = 1;
int g_rank = 0;
bool g_released = false;

void send(Operation operation, const std::string& payload) {
  long long header[2] = {static_cast<long long>(operation), static_cast<long long>(payload.size())};
  MPI_Bcast(header, 2, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  if (!payload.empty()) {
    MPI_Bcast(const_cast<char*>(payload.data()), static_cast<int>(payload.size()), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  }
}

}  // namespace

int start_ranks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  if (size == nullptr || std::atoi(size) <= 1) return 0;
  lammps_mpi_init();
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  if (g_rank == 0) {
    std::atexit([] { release_followers(); });
  }
  return g_rank;
}

int world_size() {
  return g_size;
}
int world_rank() {
  return g_rank;
}

bool broadcasting() {
  return g_size > 1 && g_rank == 0 && !g_released;
}

void broadcast(Operation operation, const std::string& payload) {
  if (!broadcasting()) return;
  if (payload.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("lammps: a broadcast of more than 2 GB");
  }
  send(operation, payload);
}

void release_followers() {
  if (!broadcasting()) return;
  send(Operation::kExit, {});
  g_released = true;
  lammps_mpi_finalize();
}

int follow_rank0() {
  std::unique_ptr<LammpsEngine> engine;
  std::string payload;
  for (;;) {
    long long header[2] = {0, 0};
    MPI_Bcast(header, 2, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    payload.assign(static_cast<std::size_t>(header[1]), '\0');
    if (!payload.empty()) {
      MPI_Bcast(payload.data(), static_cast<int>(payload.size()), MPI_CHAR, 0, MPI_COMM_WORLD);
    }
    const auto operation = static_cast<Operation>(header[0]);
    if (operation == Operation::kExit) break;
    try {
      if (operation == Operation::kCreate) {
        io::StateReader in(payload, "lammps follower");
        engine = std::make_unique<LammpsEngine>(in.get<GrainEngineConfig>());
      } else if (operation == Operation::kDestroy) {
        engine.reset();
      } else if (engine != nullptr) {
        engine->follow(operation, payload);
      }
    } catch (const std::exception& error) {
      // Rank 0 meets the same error in the same collective call and reports
      // it; this rank waits for its next operation or its exit.
      (void)error;
    }
  }
  engine.reset();
  lammps_mpi_finalize();
  return 0;
}

}  // namespace cosim::grain::lammps
