// Runs a validated scene to its end: steps the models, writes the outputs on
// schedule, shows progress, and writes summary.json (also when the run fails).
#pragma once

#include <string>

#include "scene_loader.h"

namespace cosim {

struct RunOptions {
  std::string output_folder;  // prepared by the caller or created here
  bool show_progress = true;
};

// Exit codes of every program here.
inline constexpr int kExitDone = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRunFailure = 3;

// Returns kExitDone or kExitRunFailure (with the reason on stderr and in
// summary.json). Throws BadInput for problems found before anything is written.
int run_scene(const LoadedScene& loaded, const RunOptions& options);

}  // namespace cosim
