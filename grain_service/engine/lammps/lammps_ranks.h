// The LAMMPS engine on several MPI ranks. Rank 0 alone speaks to the
// orchestrator and owns the GrainEngine the service sees; every call it makes
// on a LammpsEngine is broadcast (MPI_Bcast on MPI_COMM_WORLD) to the other
// ranks, which repeat it on their own LammpsEngine, so that every LAMMPS
// command, atom creation, scatter and gather is collective. The ranks start
// identically (mpirun), so they build identical instances.
//
// Started without mpirun (no OMPI_COMM_WORLD_SIZE in the environment, or a
// size of 1) nothing of this is used and no MPI launcher is needed.
#pragma once

#include <string>

namespace cosim::grain::lammps {

// Initialises MPI when the process was started by mpirun with more than one
// rank; returns this process's rank (0 without mpirun).
int start_ranks();
int world_size();
int world_rank();

// On a rank other than 0: repeats rank 0's engine calls until rank 0 exits;
// returns the process's exit code.
int follow_rank0();

// Rank 0: tells the others to leave (called at exit).
void release_followers();

// The operations rank 0 broadcasts; payloads as StateWriter bytes.
enum class Operation : int {
  kCreate = 1,
  kAddDisc,
  kAddFixedDisc,
  kAddWall,
  kRemoveWall,
  kAdvance,
  kBuild,
  kRestore,
  kDestroy,
  kExit
};

// Rank 0 with more than one rank: sends one operation to every other rank.
bool broadcasting();
void broadcast(Operation operation, const std::string& payload);

}  // namespace cosim::grain::lammps
