#include "checkpoint_file.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <zlib.h>

#include <fstream>
#include <sstream>

#include "bad_input.h"
#include "io/atomic_file.h"

namespace cosim {

namespace {

namespace pb = google::protobuf;

std::string deterministic_bytes(const pb::Message& message) {
  std::string bytes;
  {
    pb::io::StringOutputStream stream(&bytes);
    pb::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    if (!message.SerializeToCodedStream(&coded)) return {};
  }
  return bytes;
}

uint32_t crc32_of(const std::string& bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  size_t done = 0;
  // zlib takes lengths as uInt: feed large states in pieces.
  while (done < bytes.size()) {
    const size_t piece = std::min<size_t>(bytes.size() - done, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + done), static_cast<uInt>(piece));
    done += piece;
  }
  return static_cast<uint32_t>(crc);
}

const pb::FieldDescriptor* checksum_field(const pb::Message& message) {
  const pb::FieldDescriptor* field = message.GetDescriptor()->FindFieldByName("checksum");
  if (field == nullptr || field->cpp_type() != pb::FieldDescriptor::CPPTYPE_UINT32) {
    throw std::logic_error(message.GetDescriptor()->name() + " has no checksum field");
  }
  return field;
}

}  // namespace

std::string sealed_bytes(pb::Message& message) {
  const pb::FieldDescriptor* field = checksum_field(message);
  const pb::Reflection* reflection = message.GetReflection();
  reflection->SetUInt32(&message, field, 0);
  const std::string open = deterministic_bytes(message);
  reflection->SetUInt32(&message, field, crc32_of(open));
  return deterministic_bytes(message);
}

bool parse_sealed(const std::string& bytes, pb::Message& message) {
  if (!message.ParseFromString(bytes)) return false;
  const pb::FieldDescriptor* field = checksum_field(message);
  const pb::Reflection* reflection = message.GetReflection();
  const uint32_t stored = reflection->GetUInt32(message, field);
  reflection->SetUInt32(&message, field, 0);
  const bool intact = message.GetReflection()->GetUnknownFields(message).empty() &&
                      crc32_of(deterministic_bytes(message)) == stored;
  reflection->SetUInt32(&message, field, stored);
  return intact;
}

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
  wire::ServiceState sealed = state;
  const std::string bytes = sealed_bytes(sealed);
  if (bytes.empty()) throw RunFailure(path + ": cannot encode the checkpoint");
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
  if (!parse_sealed(bytes.str(), state)) {
    throw BadInput(path + ": the " + role +
                   " checkpoint is damaged (its checksum does not match its contents) or "
                   "not a checkpoint of this version");
  }
  if (state.format() != wire::CHECKPOINT_FORMAT_CURRENT) {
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
