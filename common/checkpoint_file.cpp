#include "checkpoint_file.h"

#include <fstream>
#include <sstream>

#include "bad_input.h"
#include "io/atomic_file.h"

namespace cosim {

wire::ServiceState service_state_header(const std::string& role, const std::string& digest,
                                        const std::string& engine, int64_t step,
                                        int64_t requested_step) {
  if (requested_step != step) {
    throw RunFailure("checkpoint of step " + std::to_string(requested_step) +
                     " requested after step " + std::to_string(step));
  }
  wire::ServiceState state;
  state.set_format(wire::CHECKPOINT_FORMAT_CURRENT);
  state.set_role(role);
  state.set_scene_digest(digest);
  state.set_engine(engine);
  state.set_step(step);
  return state;
}

uint64_t write_service_state(const std::string& path, const wire::ServiceState& state) {
  std::string bytes;
  if (!state.SerializeToString(&bytes)) throw RunFailure(path + ": cannot encode the checkpoint");
  std::string error;
  if (!io::write_file_atomic(path, bytes, &error)) throw RunFailure(error);
  return bytes.size();
}

wire::ServiceState read_service_state(const std::string& path, const std::string& role,
                                      const std::string& digest, const std::string& engine,
                                      int64_t step) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot read the " + role + " checkpoint");
  std::stringstream bytes;
  bytes << in.rdbuf();
  wire::ServiceState state;
  if (!state.ParseFromString(bytes.str()) || state.format() != wire::CHECKPOINT_FORMAT_CURRENT) {
    throw BadInput(path + ": not a " + role + " checkpoint of this version");
  }
  if (state.role() != role) {
    throw BadInput(path + ": a " + state.role() + " checkpoint, not a " + role + " one");
  }
  if (state.scene_digest() != digest) {
    throw BadInput(path + ": the checkpoint was saved by a run of another scene (digest " +
                   state.scene_digest() + ", this scene " + digest +
                   "): resume with the same scene file and --set overrides");
  }
  if (state.engine() != engine) {
    throw BadInput(path + ": the checkpoint was saved by the '" + state.engine() +
                   "' engine, this run uses '" + engine + "'");
  }
  if (state.step() != step) {
    throw BadInput(path + ": saved after step " + std::to_string(state.step()) +
                   ", the orchestrator's checkpoint is at step " + std::to_string(step));
  }
  return state;
}

void save_series(const io::PvdSeries* series, wire::ServiceState& state) {
  state.clear_series();
  if (series == nullptr) return;
  for (const auto& entry : series->entries()) {
    auto* saved = state.add_series();
    saved->set_time(entry.time);
    saved->set_file(entry.file);
  }
}

std::unique_ptr<io::PvdSeries> restore_series(const std::string& pvd_path,
                                              const wire::ServiceState& state) {
  if (state.series_size() == 0) return nullptr;
  // PvdSeries rewrites its file on every add: a few hundred frames at most.
  auto series = std::make_unique<io::PvdSeries>(pvd_path);
  std::string error;
  for (const auto& entry : state.series()) {
    if (!series->add(entry.time(), entry.file(), &error)) throw RunFailure(error);
  }
  return series;
}

}  // namespace cosim
