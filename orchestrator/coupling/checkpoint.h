// Checkpoint and restart of a run (run.checkpoint_interval, --resume DIR).
//
// After every checkpoint step the orchestrator asks each service to save its
// state into <run>/checkpoints/step_<step>/<role>.state, then writes its own
// (orchestrator.state: step, probes.csv size and last row, diagnostics,
// clocks, wall time), last: a checkpoint is complete when that file exists.
// Every file is written atomically. The last kKeptCheckpoints complete
// checkpoints are kept; older ones, and incomplete ones, are removed.
//
// --resume DIR finds the last complete checkpoint in DIR, checks it was saved
// by this scene (digest), has each service restore its state, truncates
// probes.csv to the checkpoint's row and continues from the next step. See
// docs/checkpoints.md.
#pragma once

#include <cstdint>
#include <string>

#include "checkpoint.pb.h"
#include "checkpoint_file.h"
#include "participant.h"
#include "scene.pb.h"

namespace cosim {

inline constexpr const char* kOrchestratorStateFile = "orchestrator.state";
inline constexpr int kKeptCheckpoints = 2;

// Steps at which checkpoints are due: every `every` steps (0: none), not at
// step 0 (nothing to save) nor at the last step (the run is done).
struct CheckpointSchedule {
  int64_t every = 0;
  int64_t total_steps = 0;
  bool due(int64_t step) const {
    return every > 0 && step > 0 && step < total_steps && step % every == 0;
  }
  // The first step at or after `step` (> 0) with a checkpoint due, or
  // total_steps if none is.
  int64_t next_due(int64_t step) const {
    if (every <= 0) return total_steps;
    const int64_t next = (step + every - 1) / every * every;
    return next < total_steps ? next : total_steps;
  }
};

// From run.checkpoint_interval, rounded to whole steps of dt, at least one.
CheckpointSchedule make_checkpoint_schedule(const scene::Scene& scene, double dt,
                                            int64_t total_steps);

// Asks the participant to save its state after `step` (into
// service_state_path(checkpoint_folder(its run folder, step), role)).
// Throws RunFailure if it cannot.
void save_participant_state(coupling::Participant& participant, int64_t step);
// Asks the participant to restore the state it saved after `step`. Throws
// BadInput if it refuses (another scene, a damaged file).
void restore_participant_state(coupling::Participant& participant, int64_t step);

// Writes orchestrator.state into the checkpoint folder (completing it), then
// removes all but the last kKeptCheckpoints complete checkpoints and any
// incomplete one older than it. Throws RunFailure on a write error.
void complete_checkpoint(const std::string& run_folder, const wire::OrchestratorState& state);

struct ResumePoint {
  std::string folder;  // the checkpoint folder
  wire::OrchestratorState state;
};

// The last complete checkpoint in run_folder. Throws BadInput when the folder
// is not a run folder, holds no complete checkpoint, or its checkpoint was
// saved by another scene (digest).
ResumePoint find_resume_point(const std::string& run_folder, const std::string& digest);

// Cuts probes.csv back to the checkpoint's size (rows written after it go).
// Throws BadInput if the file is shorter than that or missing.
void truncate_probe_file(const std::string& path, uint64_t bytes);

}  // namespace cosim
