// The lockstep orchestrator: drives the participants a scene needs (fluid,
// grain, or both) on one integer step counter, asks each for the outputs due
// at that step, writes probes.csv and summary.json, and shows progress.
//
// Coupled step k, serial (Gauss-Seidel): the grains advance under the forces
// of step k-1 and return their states; the fluid maps them and returns new
// forces. Parallel (Jacobi): both advance at once from step k-1's data.
#pragma once

#include <memory>
#include <string>

#include "participant.h"
#include "scene_loader.h"

namespace cosim {

struct RunOptions {
  std::string output_folder;
  bool show_progress = true;
};

struct Participants {
  std::unique_ptr<coupling::Participant> fluid;  // absent in dry scenes
  std::unique_ptr<coupling::Participant> grain;  // absent in grain-free scenes
};

// Exit codes of every program here.
inline constexpr int kExitDone = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRunFailure = 3;

// The services' cores in this process (tests, --in-process).
Participants make_in_process_participants(const LoadedScene& loaded,
                                          const std::string& output_folder);

// Returns kExitDone or kExitRunFailure (the reason on stderr and in
// summary.json). Throws BadInput for problems found before anything is
// written, including a refused handshake.
int run_scene(const LoadedScene& loaded, Participants& participants, const RunOptions& options);

}  // namespace cosim
