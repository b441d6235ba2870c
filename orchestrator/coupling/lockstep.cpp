#include "lockstep.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <utility>

#include "bad_input.h"
#include "checkpoint.h"
#include "coupling_scheme.h"
#include "handshake.h"
#include "io/atomic_file.h"
#include "output_schedule.h"
#include "participant_channel.h"
#include "probe_file.h"
#include "progress.h"
#include "run_folder.h"
#include "run_summary.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

namespace {

// The longest a grain-free run goes without a message: progress, a stop
// signal and a monitoring client still see the run several times a second.
constexpr double kBatchSeconds = 0.25;

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

class LockstepRun {
 public:
  LockstepRun(const LoadedScene& loaded, Participants& participants, const RunOptions& options,
              StopSignalName stop_signal_name)
      : loaded_(loaded),
        scene_(loaded.scene),
        participants_(participants),
        options_(options),
        stop_signal_name_(std::move(stop_signal_name)),
        fluid_(participants.fluid.get()),
        grain_(participants.grain.get()) {}

  int run();

 private:
  void handshake(coupling::Participant& participant, const std::string& engine);
  // Advances steps first..last (more than one only in grain-free scenes) and
  // asks for the outputs of `last`.
  void do_steps(int64_t first, int64_t last);
  // The last step of the request that starts at `step`.
  int64_t batch_end(int64_t step) const;
  // After a request of `steps` steps took `seconds`: how many the next may take.
  void size_batches(int64_t steps, double seconds);
  wire::OutputRequest outputs_due(int64_t step) const;
  void observe(int64_t step, double wall) {
    StepObservation o;
    o.step = step;
    o.total_steps = schedule_.total_steps;
    o.t = static_cast<double>(step) * dt_;
    o.T = o.t / reference_time_;
    o.wall_seconds = wall;
    if (fluid_.present()) {
      o.fluid = &fluid_.reply.step();
      o.fluid_diagnostics = &fluid_.diagnostics;
      o.fluid_compute_seconds = fluid_.clock.compute;
    }
    if (grain_.present()) {
      o.grain = &grain_.reply.step();
      o.grain_diagnostics = &grain_.diagnostics;
      o.grain_compute_seconds = grain_.clock.compute;
    }
    o.probes = &row_;
    options_.observer->observe(o);
  }
  // Most telling first: the display drops items from the end to fit 80 columns.
  std::vector<std::string> progress_items() const {
    std::vector<std::string> items;
    if (fluid_.present()) {
      const double mass0 = fluid_.diagnostics.initial_mass();
      items.push_back("Ma " + fmt("%.3f", fluid_.diagnostics.peak_mach()));
      items.push_back("mass " +
                      fmt("%+.0e", mass0 != 0 ? fluid_.diagnostics.total_mass() / mass0 - 1 : 0.0));
    }
    if (grain_.present()) {
      items.push_back("KE " + fmt("%.2e", grain_.diagnostics.kinetic_energy()) + " J/m");
    }
    return items;
  }
  bool interrupted() const { return stop_signal_name_ && !stop_signal_name_().empty(); }
  void write_summary(const std::string& status, const std::string& reason, int64_t steps,
                     double wall);
  // Checkpoints (checkpoint.h): save after `step`; resume returns the next step.
  void save_checkpoint(int64_t step, double wall);
  int64_t resume_from(const ResumePoint& point);

  const LoadedScene& loaded_;
  const scene::Scene& scene_;
  Participants& participants_;
  RunOptions options_;
  StopSignalName stop_signal_name_;
  // The coupled step's scheme: serial (Gauss-Seidel) or parallel (Jacobi).
  void (*advance_coupled_)(int64_t, coupling::ParticipantChannel&,
                           coupling::ParticipantChannel&) = coupling::advance_serial;
  double dt_ = 0;
  double reference_time_ = 1;
  std::string started_utc_;  // when run() began, for the provenance
  OutputSchedule schedule_;
  std::unique_ptr<ProbeFile> probes_;
  coupling::ParticipantChannel fluid_, grain_;  // each absent when the scene lacks it
  std::vector<wire::ProbeValue> row_;
  std::vector<std::pair<std::string, std::string>> fluid_facts_, grain_facts_;
  CheckpointSchedule checkpoints_;
  // Grain-free scenes exchange messages only when something needs them:
  // outputs, checkpoints, the end, and progress and monitoring frames at
  // least every batch_seconds_ of wall time.
  bool batched_ = false;
  int64_t batch_steps_ = 1;
  double batch_seconds_ = kBatchSeconds;
  double resumed_wall_ = 0;  // wall time of the run before its checkpoint
};

void LockstepRun::handshake(coupling::Participant& participant, const std::string& engine) {
  wire::Request request;
  auto* hello = request.mutable_hello();
  hello->set_protocol_version(wire::PROTOCOL_CURRENT);
  hello->set_scene_digest(scene_digest(scene_));
  hello->set_engine(engine);
  wire::Reply reply;
  participant.exchange(request, reply);
  if (reply.has_error()) {
    throw BadInput("the " + participant.name() +
                   " service refused the handshake: " + reply.error().message());
  }
  if (!reply.has_hello()) {
    throw BadInput("the " + participant.name() + " service answered the handshake with " +
                   "something else");
  }
  const auto& answer = reply.hello();
  wire::Hello mirrored;
  mirrored.set_protocol_version(answer.protocol_version());
  mirrored.set_scene_digest(answer.scene_digest());
  mirrored.set_engine(answer.engine());
  const std::string mismatch = hello_mismatch(mirrored, scene_digest(scene_), answer.engine());
  if (!mismatch.empty()) {
    throw BadInput("orchestrator: the " + participant.name() + " service: " + mismatch);
  }
  // The fluid sets the coupling step; a dry scene steps in frames of DEM steps.
  if (participant.name() == "fluid" || participants_.fluid == nullptr) dt_ = answer.dt();
}

wire::OutputRequest LockstepRun::outputs_due(int64_t step) const {
  wire::OutputRequest outputs;
  outputs.set_probes(schedule_.probe_due(step));
  if (auto it = schedule_.profiles.find(step); it != schedule_.profiles.end()) {
    outputs.set_profile_label(it->second);
  }
  if (auto it = schedule_.snapshots.find(step); it != schedule_.snapshots.end()) {
    outputs.set_snapshot_label(it->second);
  }
  outputs.set_fields(schedule_.field_due(step));
  if (options_.observer != nullptr) {
    outputs.set_monitor_field_stride(options_.observer->monitor_field_stride(step));
  }
  return outputs;
}

int64_t LockstepRun::batch_end(int64_t step) const {
  if (!batched_ || step == 0) return step;
  int64_t last = std::min(schedule_.total_steps, step + batch_steps_ - 1);
  last = std::min(last, schedule_.next_output_step(step));
  return std::min(last, checkpoints_.next_due(step));
}

void LockstepRun::size_batches(int64_t steps, double seconds) {
  if (!batched_ || steps <= 0) return;
  // Grow at most twofold per request: a first step that is slower than the
  // rest (caches, page faults) cannot set a long first batch.
  const int64_t most = 2 * batch_steps_;
  const double per_step = seconds / static_cast<double>(steps);
  const double fit = per_step > 0 ? batch_seconds_ / per_step : static_cast<double>(most);
  batch_steps_ = std::clamp<int64_t>(static_cast<int64_t>(std::min(fit, 1e12)), 1, most);
}

void LockstepRun::do_steps(int64_t first, int64_t last) {
  const int64_t step = last;
  const wire::OutputRequest outputs = outputs_due(step);
  for (auto* channel : {&fluid_, &grain_}) {
    if (!channel->present()) continue;
    auto* request = channel->request.mutable_step();
    request->set_step(step);
    request->set_steps(last > first ? last - first + 1 : 0);
    *request->mutable_outputs() = outputs;
  }
  if (fluid_.present() && grain_.present()) {
    advance_coupled_(step, grain_, fluid_);
  } else if (grain_.present()) {
    grain_.advance(step);
  } else if (fluid_.present()) {
    fluid_.advance(step);
  }
  if (outputs.probes()) {
    row_.clear();
    if (fluid_.present()) {
      for (const auto& p : fluid_.reply.step().probes()) row_.push_back(p);
    }
    if (grain_.present()) {
      for (const auto& p : grain_.reply.step().probes()) row_.push_back(p);
    }
    const double t = static_cast<double>(step) * dt_;
    probes_->write_row(step, t, t / reference_time_, row_);
  }
}

void LockstepRun::write_summary(const std::string& status, const std::string& reason, int64_t steps,
                                double wall) {
  RunRecord record;
  record.status = status;
  record.failure = reason;
  record.reference_time = reference_time_;
  record.dt = dt_;
  record.steps_planned = schedule_.total_steps;
  record.steps = steps;
  record.wall_seconds = wall;
  record.command_line = options_.command_line;
  record.started_utc = started_utc_;
  if (fluid_.present()) {
    record.fluid = ParticipantRecord{fluid_.clock.compute, fluid_.clock.total, fluid_.diagnostics,
                                     fluid_facts_};
  }
  if (grain_.present()) {
    record.grain = ParticipantRecord{grain_.clock.compute, grain_.clock.total, grain_.diagnostics,
                                     grain_facts_};
  }
  write_run_summary(options_.output_folder, loaded_, record);
}

void LockstepRun::save_checkpoint(int64_t step, double wall) {
  const std::string folder = checkpoint_folder(options_.output_folder, step);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw RunFailure(folder + ": cannot create the checkpoint folder: " + ec.message());
  wire::OrchestratorState state;
  state.set_format(wire::CHECKPOINT_FORMAT_CURRENT);
  state.set_scene_digest(scene_digest(scene_));
  state.set_step(step);
  state.set_total_steps(schedule_.total_steps);
  state.set_dt(dt_);
  for (auto* participant : {participants_.fluid.get(), participants_.grain.get()}) {
    if (participant == nullptr) continue;
    save_participant_state(*participant, step);
    state.add_services(participant->name());
  }
  state.set_probe_bytes(probes_->bytes());
  state.set_probe_rows(probes_->rows());
  state.set_probe_columns(probes_->columns());
  for (const auto& value : row_) *state.add_last_row() = value;
  *state.mutable_fluid_diagnostics() = fluid_.diagnostics;
  if (fluid_.present() && grain_.present()) {
    *state.mutable_last_forces() = fluid_.reply.step().forces();
    *state.mutable_last_bodies() = grain_.reply.step().bodies();
  }
  *state.mutable_grain_diagnostics() = grain_.diagnostics;
  state.mutable_fluid_clock()->set_compute_s(fluid_.clock.compute);
  state.mutable_fluid_clock()->set_total_s(fluid_.clock.total);
  state.mutable_grain_clock()->set_compute_s(grain_.clock.compute);
  state.mutable_grain_clock()->set_total_s(grain_.clock.total);
  state.set_wall_s(resumed_wall_ + wall);
  complete_checkpoint(options_.output_folder, state);
}

int64_t LockstepRun::resume_from(const ResumePoint& point) {
  const auto& state = point.state;
  if (state.total_steps() != schedule_.total_steps || state.dt() != dt_) {
    throw BadInput("--resume " + options_.output_folder + ": the checkpoint's schedule (" +
                   std::to_string(state.total_steps()) + " steps) differs from this run's (" +
                   std::to_string(schedule_.total_steps) + ")");
  }
  for (auto* participant : {participants_.fluid.get(), participants_.grain.get()}) {
    if (participant == nullptr) continue;
    restore_participant_state(*participant, state.step());
  }
  const std::string path = (fs::path(options_.output_folder) / "probes.csv").string();
  truncate_probe_file(path, state.probe_bytes());
  probes_ = std::make_unique<ProbeFile>(path, state.probe_bytes(), state.probe_rows(),
                                        static_cast<size_t>(state.probe_columns()));
  row_.assign(state.last_row().begin(), state.last_row().end());
  fluid_.diagnostics = state.fluid_diagnostics();
  if (fluid_.present() && grain_.present()) {
    *fluid_.reply.mutable_step()->mutable_forces() = state.last_forces();
    *grain_.reply.mutable_step()->mutable_bodies() = state.last_bodies();
  }
  grain_.diagnostics = state.grain_diagnostics();
  fluid_.clock = {state.fluid_clock().compute_s(), state.fluid_clock().total_s()};
  grain_.clock = {state.grain_clock().compute_s(), state.grain_clock().total_s()};
  resumed_wall_ = state.wall_s();
  std::fprintf(stderr, "resuming %s from step %lld of %lld (%s)\n", scene_.name().c_str(),
               static_cast<long long>(state.step()), static_cast<long long>(schedule_.total_steps),
               point.folder.c_str());
  return state.step() + 1;
}

int LockstepRun::run() {
  if (scene_.has_fluid() != (participants_.fluid != nullptr) ||
      scene_.has_grains() != (participants_.grain != nullptr)) {
    throw BadInput("orchestrator: the services started do not match the scene (fluid: " +
                   std::string(scene_.has_fluid() ? "needed" : "not needed") +
                   ", grains: " + std::string(scene_.has_grains() ? "needed" : "not needed") + ")");
  }
  if (scene_.coupling().scheme() == scene::PARALLEL) advance_coupled_ = coupling::advance_parallel;
  reference_time_ = reference_time(scene_);
  started_utc_ = utc_now_iso8601();
  std::optional<ResumePoint> resume;
  if (options_.resume) resume = find_resume_point(options_.output_folder, scene_digest(scene_));
  if (participants_.fluid) {
    handshake(*participants_.fluid,
              scene_.fluid().model() == scene::SHALLOW_WATER ? "shallow_water" : "lbm");
  }
  if (participants_.grain) handshake(*participants_.grain, scene_.grains().engine());
  schedule_ = make_output_schedule(scene_, dt_);
  checkpoints_ = make_checkpoint_schedule(scene_, dt_, schedule_.total_steps);
  batched_ = fluid_.present() && !grain_.present() && options_.batch_grain_free;
  if (options_.observer != nullptr && options_.observer->frame_period_seconds() > 0) {
    batch_seconds_ = std::min(batch_seconds_, 0.5 * options_.observer->frame_period_seconds());
  }

  if (!resume) prepare_run_folder(options_.output_folder);
  const fs::path folder(options_.output_folder);
  std::string error;
  if (!io::write_file_atomic((folder / "scene.pbtxt").string(), scene_to_text(scene_), &error)) {
    throw RunFailure(error);
  }
  const int64_t first_step = resume ? resume_from(*resume) : 0;
  if (!resume) {
    probes_ =
        std::make_unique<ProbeFile>((folder / "probes.csv").string(), probe_column_units(scene_));
  }

  ProgressDisplay progress(scene_.name(), schedule_.total_steps, options_.show_progress);
  progress.resume_at(first_step);
  std::string status = "completed";
  std::string reason;
  int exit_code = kExitDone;
  int64_t step = first_step;
  try {
    while (step <= schedule_.total_steps) {
      if (interrupted()) throw RunFailure("stop requested");
      const int64_t last = batch_end(step);
      const double started = progress.elapsed_seconds();
      do_steps(step, last);
      size_batches(last - step + 1, progress.elapsed_seconds() - started);
      step = last;
      if (options_.observer != nullptr) observe(step, progress.elapsed_seconds());
      progress.update(step, static_cast<double>(step) * dt_ / reference_time_, progress_items());
      if (checkpoints_.due(step)) save_checkpoint(step, progress.elapsed_seconds());
      ++step;
    }
    step = schedule_.total_steps;
    wire::Request finish;
    finish.mutable_finish()->set_step(step);
    wire::Reply reply;
    auto finish_participant = [&](coupling::Participant* participant,
                                  std::vector<std::pair<std::string, std::string>>& facts) {
      if (participant == nullptr) return;
      participant->exchange(finish, reply);
      if (reply.has_error()) {
        throw RunFailure("the " + participant->name() +
                         " service failed to finish: " + reply.error().message());
      }
      for (const auto& fact : reply.finish().facts()) facts.emplace_back(fact.key(), fact.value());
    };
    finish_participant(participants_.fluid.get(), fluid_facts_);
    finish_participant(participants_.grain.get(), grain_facts_);
  } catch (const std::exception& e) {
    status = "failed";
    reason = e.what();
    exit_code = kExitRunFailure;
    // A request for several steps fails at the step its service names.
    if (fluid_.failed_step > 0) step = fluid_.failed_step;
    step = std::max<int64_t>(0, step - 1);
    // A stop signal makes the transport give up waiting: that failure is
    // the interruption, and reported as one.
    if (interrupted()) {
      status = "interrupted";
      reason = "interrupted by " + stop_signal_name_() + " after step " + std::to_string(step) +
               " of " + std::to_string(schedule_.total_steps);
      exit_code = kExitInterrupted;
    }
  }
  const double wall = resumed_wall_ + progress.elapsed_seconds();
  progress.finish(exit_code == kExitDone          ? "done in " + format_duration(wall)
                  : exit_code == kExitInterrupted ? "INTERRUPTED: " + reason
                                                  : "FAILED: " + reason);
  write_summary(status, reason, step, wall);
  if (options_.observer != nullptr) options_.observer->finished(status, reason);
  if (exit_code != kExitDone) std::fprintf(stderr, "error: %s\n", reason.c_str());
  return exit_code;
}

}  // namespace

int run_scene(const LoadedScene& loaded, Participants& participants, const RunOptions& options,
              const StopSignalName& stop_signal_name) {
  LockstepRun run(loaded, participants, options, stop_signal_name);
  return run.run();
}

}  // namespace cosim
