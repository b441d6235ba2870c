#include "checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "bad_input.h"
#include "checkpoint_file.h"
#include "io/atomic_file.h"
#include "run_folder.h"
#include "units.h"

namespace cosim {

namespace fs = std::filesystem;

namespace {

constexpr const char* kStepPrefix = kCheckpointStepPrefix;

// Checkpoint folders by step, ascending; names that are not step_<digits> are ignored.
std::vector<std::pair<int64_t, fs::path>> checkpoint_folders(const std::string& run_folder) {
  std::vector<std::pair<int64_t, fs::path>> out;
  std::error_code ec;
  const fs::path root = fs::path(run_folder) / kCheckpointsFolder;
  if (!fs::is_directory(root, ec)) return out;
  for (const auto& entry : fs::directory_iterator(root, ec)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory(ec) || name.rfind(kStepPrefix, 0) != 0) continue;
    const std::string digits = name.substr(std::string(kStepPrefix).size());
    if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
    out.emplace_back(std::stoll(digits), entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The orchestrator state of a checkpoint folder, if it is complete: the
// state is intact (its checksum matches) and every service it names left its
// file. A state that exists but does not match its checksum sets *damaged.
bool read_complete(const fs::path& folder, wire::OrchestratorState& state,
                   bool* damaged = nullptr) {
  std::ifstream in(folder / kOrchestratorStateFile, std::ios::binary);
  if (!in) return false;
  std::stringstream bytes;
  bytes << in.rdbuf();
  if (!parse_sealed(bytes.str(), state)) {
    if (damaged != nullptr) *damaged = true;
    return false;
  }
  if (state.format() != wire::CHECKPOINT_FORMAT_CURRENT) return false;
  std::error_code ec;
  for (const auto& role : state.services()) {
    if (!fs::is_regular_file(service_state_path(folder.string(), role), ec)) return false;
  }
  return true;
}

}  // namespace

CheckpointSchedule make_checkpoint_schedule(const scene::Scene& scene, double dt,
                                            int64_t total_steps) {
  CheckpointSchedule schedule;
  schedule.total_steps = total_steps;
  if (scene.run().has_checkpoint_interval() && dt > 0) {
    schedule.every =
        std::max<int64_t>(1, to_steps(to_seconds(scene.run().checkpoint_interval(), scene), dt));
  }
  return schedule;
}

void save_participant_state(coupling::Participant& participant, int64_t step) {
  wire::Request request;
  request.mutable_checkpoint()->set_step(step);
  wire::Reply reply;
  participant.exchange(request, reply);
  if (reply.has_error()) {
    throw RunFailure("the " + participant.name() +
                     " service could not save its checkpoint at step " + std::to_string(step) +
                     ": " + reply.error().message());
  }
  if (!reply.has_checkpoint() || reply.checkpoint().step() != step) {
    throw RunFailure("the " + participant.name() + " service answered the checkpoint of step " +
                     std::to_string(step) + " with something else");
  }
}

void restore_participant_state(coupling::Participant& participant, int64_t step) {
  wire::Request request;
  request.mutable_restore()->set_step(step);
  wire::Reply reply;
  participant.exchange(request, reply);
  if (reply.has_error()) {
    throw BadInput("the " + participant.name() +
                   " service could not resume: " + reply.error().message());
  }
  if (!reply.has_restore() || reply.restore().step() != step) {
    throw BadInput("the " + participant.name() + " service answered the restore of step " +
                   std::to_string(step) + " with something else");
  }
}

void complete_checkpoint(const std::string& run_folder, const wire::OrchestratorState& state) {
  const std::string folder = checkpoint_folder(run_folder, state.step());
  const std::string bytes = sealed_bytes(state);
  if (bytes.empty()) throw RunFailure(folder + ": cannot encode the checkpoint");
  std::string error;
  if (!io::write_file_atomic((fs::path(folder) / kOrchestratorStateFile).string(), bytes, &error)) {
    throw RunFailure(error);
  }
  // Keep the newest complete checkpoints; drop older ones and unfinished ones.
  std::vector<fs::path> complete;
  std::error_code ec;
  for (const auto& [step, path] : checkpoint_folders(run_folder)) {
    wire::OrchestratorState other;
    if (read_complete(path, other)) {
      complete.push_back(path);
    } else if (step != state.step()) {
      fs::remove_all(path, ec);
    }
  }
  for (size_t i = 0; i + kKeptCheckpoints < complete.size(); ++i) fs::remove_all(complete[i], ec);
}

ResumePoint find_resume_point(const std::string& run_folder, const std::string& digest) {
  std::error_code ec;
  if (!fs::is_directory(run_folder, ec)) {
    throw BadInput("--resume " + run_folder + ": no such folder");
  }
  if (!fs::exists(fs::path(run_folder) / kRunMarker, ec)) {
    throw BadInput("--resume " + run_folder + ": not a run folder (no " + kRunMarker + ")");
  }
  const auto folders = checkpoint_folders(run_folder);
  for (auto it = folders.rbegin(); it != folders.rend(); ++it) {
    ResumePoint point;
    bool damaged = false;
    if (!read_complete(it->second, point.state, &damaged)) {
      if (damaged) {
        throw BadInput((it->second / kOrchestratorStateFile).string() +
                       ": the checkpoint is damaged (its checksum does not match its contents); "
                       "remove its folder to resume from an earlier checkpoint");
      }
      continue;
    }
    if (point.state.step() != it->first) continue;
    if (point.state.scene_digest() != digest) {
      throw BadInput("--resume " + run_folder + ": its checkpoint (step " +
                     std::to_string(point.state.step()) +
                     ") was saved by a run of another scene (digest " + point.state.scene_digest() +
                     ", this scene " + digest +
                     "): resume with the same scene file and --set overrides");
    }
    point.folder = it->second.string();
    return point;
  }
  throw BadInput("--resume " + run_folder + ": no complete checkpoint in " +
                 (fs::path(run_folder) / kCheckpointsFolder).string() +
                 "/ (a run saves them when its scene sets run.checkpoint_interval)");
}

void truncate_probe_file(const std::string& path, uint64_t bytes) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size < bytes) {
    throw BadInput(path + ": " +
                   (ec ? "missing"
                       : "shorter than at the checkpoint (" + std::to_string(size) + " < " +
                             std::to_string(bytes) + " bytes)") +
                   ": cannot resume");
  }
  fs::resize_file(path, bytes, ec);
  if (ec) throw BadInput(path + ": cannot truncate to the checkpoint: " + ec.message());
}

}  // namespace cosim
