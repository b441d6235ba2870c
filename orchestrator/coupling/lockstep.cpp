#include "lockstep.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "bad_input.h"
#include "checkpoint.h"
#include "io/atomic_file.h"
#include "io/json.h"
#include "io/number_format.h"
#include "output_schedule.h"
#include "progress.h"
#include "run_folder.h"
#include "service_core.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

namespace {

// probes.csv, one complete line per write and flushed, so that a run that
// stops part-way leaves every row written so far intact.
class ProbeFile {
 public:
  explicit ProbeFile(const std::string& path) : path_(path), out_(path) {
    if (!out_) throw RunFailure(path + ": cannot open for writing");
  }
  // Continues a file already cut back to a checkpoint's `bytes` and `rows`.
  ProbeFile(const std::string& path, uint64_t bytes, uint64_t rows, size_t columns)
      : path_(path),
        out_(path, std::ios::app),
        header_written_(rows > 0),
        column_count_(columns),
        bytes_(bytes),
        rows_(rows) {
    if (!out_) throw RunFailure(path + ": cannot open for appending");
  }
  uint64_t bytes() const { return bytes_; }
  uint64_t rows() const { return rows_; }
  size_t columns() const { return column_count_; }
  void write_row(int64_t step, double t, double T, const std::vector<wire::ProbeValue>& columns) {
    std::string line;
    if (!header_written_) {
      line = "step,t,T";
      for (const auto& c : columns) line += "," + c.name();
      line += "\n";
      header_written_ = true;
      column_count_ = columns.size();
    }
    if (columns.size() != column_count_) {
      throw RunFailure(path_ + ": the probe columns changed during the run");
    }
    io::append_number(line, step);
    line += ',';
    io::append_number(line, t);
    line += ',';
    io::append_number(line, T);
    for (const auto& c : columns) {
      line += ',';
      io::append_number(line, c.value());
    }
    line += '\n';
    out_ << line;
    out_.flush();
    if (!out_) throw RunFailure(path_ + ": write failed");
    bytes_ += line.size();
    ++rows_;
  }

 private:
  std::string path_;
  std::ofstream out_;
  bool header_written_ = false;
  size_t column_count_ = 0;
  uint64_t bytes_ = 0;  // written so far (checkpoints)
  uint64_t rows_ = 0;
};

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// Time spent per participant: computing (as it reports) and in total
// (computing + messaging + waiting), for summary.json.
struct ParticipantClock {
  double compute = 0;
  double total = 0;
};

class LockstepRun {
 public:
  LockstepRun(const LoadedScene& loaded, Participants& participants, const RunOptions& options)
      : loaded_(loaded), scene_(loaded.scene), participants_(participants), options_(options) {}

  int run();

 private:
  void handshake(coupling::Participant& participant, const std::string& engine);
  void check(const wire::Reply& reply, coupling::Participant& participant, int64_t step);
  void do_step(int64_t step);
  wire::OutputRequest outputs_due(int64_t step) const;
  void observe(int64_t step, double wall) {
    StepObservation o;
    o.step = step;
    o.total_steps = schedule_.total_steps;
    o.t = static_cast<double>(step) * dt_;
    o.T = o.t / reference_time_;
    o.wall_seconds = wall;
    if (participants_.fluid) {
      o.fluid = &fluid_reply_.step();
      o.fluid_diagnostics = &fluid_diagnostics_;
      o.fluid_compute_seconds = fluid_clock_.compute;
    }
    if (participants_.grain) {
      o.grain = &grain_reply_.step();
      o.grain_diagnostics = &grain_diagnostics_;
      o.grain_compute_seconds = grain_clock_.compute;
    }
    o.probes = &row_;
    options_.observer->observe(o);
  }
  std::string progress_text() const {
    std::string text;
    if (participants_.fluid) {
      const double mass0 = fluid_diagnostics_.initial_mass();
      text += "mass drift " +
              fmt("%.1e", mass0 != 0 ? fluid_diagnostics_.total_mass() / mass0 - 1 : 0.0) + " Ma " +
              fmt("%.3f", fluid_diagnostics_.peak_mach());
    }
    if (participants_.grain) {
      text += (text.empty() ? "" : " ") +
              ("grain KE " + fmt("%.3g J/m", grain_diagnostics_.kinetic_energy()));
    }
    return text;
  }
  void write_summary(const std::string& status, const std::string& reason, int64_t steps,
                     double wall);
  // Checkpoints (checkpoint.h): save after `step`; resume returns the next step.
  void save_checkpoint(int64_t step, double wall);
  int64_t resume_from(const ResumePoint& point);

  const LoadedScene& loaded_;
  const scene::Scene& scene_;
  Participants& participants_;
  RunOptions options_;
  bool parallel_ = false;  // coupling scheme: Jacobi instead of Gauss-Seidel
  double dt_ = 0;
  double reference_time_ = 1;
  OutputSchedule schedule_;
  std::unique_ptr<ProbeFile> probes_;
  wire::Request fluid_request_, grain_request_;
  wire::Reply fluid_reply_, grain_reply_;
  std::vector<wire::ProbeValue> row_;
  wire::Diagnostics fluid_diagnostics_, grain_diagnostics_;
  ParticipantClock fluid_clock_, grain_clock_;
  std::vector<std::pair<std::string, std::string>> fluid_facts_, grain_facts_;
  CheckpointSchedule checkpoints_;
  double resumed_wall_ = 0;  // wall time of the run before its checkpoint
};

void LockstepRun::handshake(coupling::Participant& participant, const std::string& engine) {
  wire::Request request;
  auto* hello = request.mutable_hello();
  hello->set_protocol_version(wire::PROTOCOL_CURRENT);
  hello->set_scene_digest(scene_digest(scene_));
  hello->set_engine(engine);
  hello->set_run_folder(options_.output_folder);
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

void LockstepRun::check(const wire::Reply& reply, coupling::Participant& participant,
                        int64_t step) {
  if (reply.has_error()) {
    throw RunFailure("the " + participant.name() + " service failed at step " +
                     std::to_string(step) + ": " + reply.error().message());
  }
  if (!reply.has_step() || reply.step().step() != step) {
    throw RunFailure("the " + participant.name() + " service answered step " +
                     std::to_string(step) + " out of turn");
  }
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

void LockstepRun::do_step(int64_t step) {
  const wire::OutputRequest outputs = outputs_due(step);
  auto* fluid = participants_.fluid.get();
  auto* grain = participants_.grain.get();
  if (fluid != nullptr) {
    auto* request = fluid_request_.mutable_step();
    request->set_step(step);
    *request->mutable_outputs() = outputs;
  }
  if (grain != nullptr) {
    auto* request = grain_request_.mutable_step();
    request->set_step(step);
    *request->mutable_outputs() = outputs;
  }
  auto run_grain = [&](bool receive_only) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!receive_only) grain->send(grain_request_);
    grain->receive(grain_reply_);
    const auto t1 = std::chrono::steady_clock::now();
    check(grain_reply_, *grain, step);
    grain_clock_.total += std::chrono::duration<double>(t1 - t0).count();
    grain_clock_.compute += grain_reply_.step().compute_seconds();
    if (grain_reply_.step().has_diagnostics())
      grain_diagnostics_ = grain_reply_.step().diagnostics();
  };
  auto run_fluid = [&](bool receive_only) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!receive_only) fluid->send(fluid_request_);
    fluid->receive(fluid_reply_);
    const auto t1 = std::chrono::steady_clock::now();
    check(fluid_reply_, *fluid, step);
    fluid_clock_.total += std::chrono::duration<double>(t1 - t0).count();
    fluid_clock_.compute += fluid_reply_.step().compute_seconds();
    if (fluid_reply_.step().has_diagnostics())
      fluid_diagnostics_ = fluid_reply_.step().diagnostics();
  };
  if (fluid != nullptr && grain != nullptr) {
    // Coupled. The grains advance under the forces of the previous step
    // (none before step 1). Serial: the fluid then maps the grains' new
    // states. Parallel: the fluid maps the states of the previous step, so
    // both compute at once. Step 0 only places the grains, serially.
    auto* loads = grain_request_.mutable_step()->mutable_loads();
    if (step > 0) {
      *loads = fluid_reply_.step().forces();
    } else {
      loads->Clear();
    }
    auto* bodies = fluid_request_.mutable_step()->mutable_bodies();
    if (parallel_ && step > 0) {
      *bodies = grain_reply_.step().bodies();
      const auto t0 = std::chrono::steady_clock::now();
      grain->send(grain_request_);
      fluid->send(fluid_request_);
      const auto t1 = std::chrono::steady_clock::now();
      // Each clock counts from the moment both requests were out.
      grain_clock_.total += std::chrono::duration<double>(t1 - t0).count();
      run_grain(true);
      run_fluid(true);
    } else {
      run_grain(false);
      *bodies = grain_reply_.step().bodies();
      run_fluid(false);
    }
  } else if (grain != nullptr) {
    run_grain(false);
  } else if (fluid != nullptr) {
    run_fluid(false);
  }
  if (outputs.probes()) {
    row_.clear();
    if (fluid != nullptr) {
      for (const auto& p : fluid_reply_.step().probes()) row_.push_back(p);
    }
    if (grain != nullptr) {
      for (const auto& p : grain_reply_.step().probes()) row_.push_back(p);
    }
    const double t = static_cast<double>(step) * dt_;
    probes_->write_row(step, t, t / reference_time_, row_);
  }
}

void LockstepRun::write_summary(const std::string& status, const std::string& reason, int64_t steps,
                                double wall) {
  io::JsonObject summary;
  summary.set("scene", scene_.name()).set("scene_file", loaded_.path);
  summary.set("scene_digest", scene_digest(scene_));
  summary.set_strings("overrides", loaded_.overrides);
  summary.set("status", status);
  if (!reason.empty()) summary.set("failure", reason);
  if (scene_.has_fluid() && scene_.fluid().model() != scene::SHALLOW_WATER) {
    const LatticeUnits u = derive_lattice_units(scene_);
    auto& lattice = summary.object("lattice");
    lattice.set("nx", u.nx).set("ny", u.ny).set("dx_m", u.dx).set("dt_s", u.dt);
    lattice.set("tau", u.tau).set("nu_lattice", u.nu_lattice).set("g_lattice", u.g_lattice);
    lattice.set("peak_velocity_m_per_s", u.peak_velocity).set("mach_expected", u.mach);
    lattice.set("hydrostatic_density_variation", u.hydrostatic_variation);
  }
  summary.set("reference_time_s", reference_time_);
  summary.set("dt_s", dt_).set("steps_planned", schedule_.total_steps).set("steps", steps);
  summary.set("t_end_s", static_cast<double>(steps) * dt_);
  summary.set("T_end", static_cast<double>(steps) * dt_ / reference_time_);
  summary.set("wall_time_s", wall);
  summary.set("steps_per_second", wall > 0 ? static_cast<double>(steps) / wall : 0.0);
  auto add_clock = [&](const char* name, const ParticipantClock& clock) {
    auto& o = summary.object("time_split").object(name);
    o.set("compute_s", clock.compute);
    o.set("messaging_and_waiting_s", clock.total - clock.compute);
    o.set("steps_per_second", clock.total > 0 ? static_cast<double>(steps) / clock.total : 0.0);
  };
  if (participants_.fluid) {
    add_clock("fluid", fluid_clock_);
    const double initial = fluid_diagnostics_.initial_mass();
    auto& conservation = summary.object("conservation");
    conservation.set("initial_mass_kg_per_m", initial);
    conservation.set("final_mass_kg_per_m", fluid_diagnostics_.total_mass());
    conservation.set("relative_mass_drift",
                     initial != 0 ? (fluid_diagnostics_.total_mass() - initial) / initial : 0.0);
    auto& facts = summary.object("fluid");
    for (const auto& [key, value] : fluid_facts_) facts.set(key, value);
  }
  if (participants_.grain) {
    add_clock("grain", grain_clock_);
    auto& facts = summary.object("grains");
    for (const auto& [key, value] : grain_facts_) facts.set(key, value);
  }
  std::string error;
  if (!summary.write((fs::path(options_.output_folder) / "summary.json").string(), &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
  }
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
    save_participant_state(*participant, step, service_state_path(folder, participant->name()));
    state.add_services(participant->name());
  }
  state.set_probe_bytes(probes_->bytes());
  state.set_probe_rows(probes_->rows());
  state.set_probe_columns(probes_->columns());
  for (const auto& value : row_) *state.add_last_row() = value;
  *state.mutable_fluid_diagnostics() = fluid_diagnostics_;
  if (participants_.fluid && participants_.grain) {
    *state.mutable_last_forces() = fluid_reply_.step().forces();
    *state.mutable_last_bodies() = grain_reply_.step().bodies();
  }
  *state.mutable_grain_diagnostics() = grain_diagnostics_;
  state.mutable_fluid_clock()->set_compute_s(fluid_clock_.compute);
  state.mutable_fluid_clock()->set_total_s(fluid_clock_.total);
  state.mutable_grain_clock()->set_compute_s(grain_clock_.compute);
  state.mutable_grain_clock()->set_total_s(grain_clock_.total);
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
    restore_participant_state(*participant, state.step(),
                              service_state_path(point.folder, participant->name()));
  }
  const std::string path = (fs::path(options_.output_folder) / "probes.csv").string();
  truncate_probe_file(path, state.probe_bytes());
  probes_ = std::make_unique<ProbeFile>(path, state.probe_bytes(), state.probe_rows(),
                                        static_cast<size_t>(state.probe_columns()));
  row_.assign(state.last_row().begin(), state.last_row().end());
  fluid_diagnostics_ = state.fluid_diagnostics();
  if (participants_.fluid && participants_.grain) {
    *fluid_reply_.mutable_step()->mutable_forces() = state.last_forces();
    *grain_reply_.mutable_step()->mutable_bodies() = state.last_bodies();
  }
  grain_diagnostics_ = state.grain_diagnostics();
  fluid_clock_ = {state.fluid_clock().compute_s(), state.fluid_clock().total_s()};
  grain_clock_ = {state.grain_clock().compute_s(), state.grain_clock().total_s()};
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
  parallel_ = scene_.coupling().scheme() == scene::PARALLEL;
  reference_time_ = reference_time(scene_);
  std::optional<ResumePoint> resume;
  if (options_.resume) resume = find_resume_point(options_.output_folder, scene_digest(scene_));
  if (participants_.fluid) {
    handshake(*participants_.fluid,
              scene_.fluid().model() == scene::SHALLOW_WATER ? "shallow_water" : "lbm");
  }
  if (participants_.grain) handshake(*participants_.grain, scene_.grains().engine());
  schedule_ = make_output_schedule(scene_, dt_);
  checkpoints_ = make_checkpoint_schedule(scene_, dt_, schedule_.total_steps);

  if (!resume) prepare_run_folder(options_.output_folder);
  const fs::path folder(options_.output_folder);
  std::string error;
  if (!io::write_file_atomic((folder / "scene.pbtxt").string(), scene_to_text(scene_), &error)) {
    throw RunFailure(error);
  }
  const int64_t first_step = resume ? resume_from(*resume) : 0;
  if (!resume) probes_ = std::make_unique<ProbeFile>((folder / "probes.csv").string());

  ProgressDisplay progress(scene_.name(), schedule_.total_steps, options_.show_progress);
  progress.resume_at(first_step);
  std::string status = "completed";
  std::string reason;
  int exit_code = kExitDone;
  int64_t step = first_step;
  try {
    for (; step <= schedule_.total_steps; ++step) {
      do_step(step);
      if (options_.observer != nullptr) observe(step, progress.elapsed_seconds());
      progress.update(step, static_cast<double>(step) * dt_ / reference_time_, progress_text());
      if (checkpoints_.due(step)) save_checkpoint(step, progress.elapsed_seconds());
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
    step = std::max<int64_t>(0, step - 1);
  }
  const double wall = resumed_wall_ + progress.elapsed_seconds();
  progress.finish(exit_code == kExitDone ? "done in " + format_duration(wall)
                                         : "FAILED: " + reason);
  write_summary(status, reason, step, wall);
  if (options_.observer != nullptr) options_.observer->finished(status, reason);
  if (exit_code != kExitDone) std::fprintf(stderr, "error: %s\n", reason.c_str());
  return exit_code;
}

}  // namespace

int run_scene(const LoadedScene& loaded, Participants& participants, const RunOptions& options) {
  LockstepRun run(loaded, participants, options);
  return run.run();
}

}  // namespace cosim
