// The lockstep orchestrator: drives the participants a scene needs (fluid,
// grain, or both) on one integer step counter, asks each for the outputs due
// at that step, writes probes.csv (runner/probe_file.h) and summary.json
// (runner/run_summary.h), saves checkpoints and shows progress. A coupled
// step follows the scene's scheme (coupling_scheme.h): serial (Gauss-Seidel)
// or parallel (Jacobi). The participants come from the program that runs the
// scene: this library knows only their interface (participant.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "participant.h"
#include "scene_loader.h"

namespace cosim {

// What the orchestrator knows after each step, for observers such as the
// monitoring publisher. Pointers are valid during the call only.
struct StepObservation {
  int64_t step = 0;
  int64_t total_steps = 0;
  double t = 0;  // s
  double T = 0;  // t*sqrt(g/h0), or t in dry scenes
  double wall_seconds = 0;
  const wire::StepReply* fluid = nullptr;                // null in dry scenes
  const wire::StepReply* grain = nullptr;                // null in grain-free scenes
  const wire::Diagnostics* fluid_diagnostics = nullptr;  // latest, may be older than step
  const wire::Diagnostics* grain_diagnostics = nullptr;
  double fluid_compute_seconds = 0;  // totals so far
  double grain_compute_seconds = 0;
  const std::vector<wire::ProbeValue>* probes = nullptr;  // latest row
};

// Watches a run without slowing it: observe() is called once per step on the
// orchestrator's thread and must return quickly (hand work to another thread).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // Asked before each step: a non-zero stride makes the fluid return its
  // fill-fraction and cell-type fields down-sampled by it, for that step.
  virtual int monitor_field_stride(int64_t /*step*/) { return 0; }
  // How often the observer wants to see the run (0: no preference). A
  // grain-free run, which otherwise goes up to a quarter second without a
  // message, then reports at least twice per period.
  virtual double frame_period_seconds() const { return 0; }
  virtual void observe(const StepObservation& observation) = 0;
  virtual void finished(const std::string& status, const std::string& reason) = 0;
};

struct RunOptions {
  std::string output_folder;
  bool show_progress = true;
  RunObserver* observer = nullptr;  // not owned; may be null
  // Continue the run in output_folder from its last complete checkpoint
  // (coupling/checkpoint.h) instead of starting afresh.
  bool resume = false;
  // The program's whole command line, for summary.json's provenance.
  std::vector<std::string> command_line{};
  // Grain-free scenes: let one request advance the fluid over the steps
  // without outputs (false: one request per step, the same results).
  bool batch_grain_free = true;
};

// The name of the signal that asked the run to stop ("SIGINT"), empty while
// none did; checked before every step. Empty function: never interrupted.
using StopSignalName = std::function<std::string()>;

struct Participants {
  std::unique_ptr<coupling::Participant> fluid;  // absent in dry scenes
  std::unique_ptr<coupling::Participant> grain;  // absent in grain-free scenes
};

// Exit codes of every program here.
inline constexpr int kExitDone = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRunFailure = 3;
// Stopped by SIGINT (Ctrl-C) or SIGTERM: 128 + SIGINT, as shells report it.
inline constexpr int kExitInterrupted = 130;

// Returns kExitDone, kExitRunFailure or kExitInterrupted (the reason on stderr and in
// summary.json). Throws BadInput for problems found before anything is
// written, including a refused handshake.
int run_scene(const LoadedScene& loaded, Participants& participants, const RunOptions& options,
              const StopSignalName& stop_signal_name = {});

}  // namespace cosim
