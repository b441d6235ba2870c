#include "checkpoint_file.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/wire_format_lite.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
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

constexpr int kChecksumField = 100;

// CRC-32 of the first `length` bytes.
uint32_t crc32_of(const std::string& bytes, size_t length) {
  uLong crc = crc32(0L, Z_NULL, 0);
  size_t done = 0;
  // zlib takes lengths as uInt: feed large states in pieces.
  while (done < length) {
    const size_t piece = std::min<size_t>(length - done, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + done), static_cast<uInt>(piece));
    done += piece;
  }
  return static_cast<uint32_t>(crc);
}

// The checksum is field 100, the highest number, so a deterministic
// serialization writes it last: the sealed bytes are the open bytes (checksum
// 0, which proto3 omits) followed by this field. Writing and checking it
// then needs one pass over the state, not a second serialization.
std::string checksum_field_bytes(uint32_t crc) {
  std::string bytes;
  {
    pb::io::StringOutputStream stream(&bytes);
    pb::io::CodedOutputStream coded(&stream);
    coded.WriteTag(pb::internal::WireFormatLite::MakeTag(
        kChecksumField, pb::internal::WireFormatLite::WIRETYPE_FIXED32));
    coded.WriteLittleEndian32(crc);
  }
  return bytes;
}

void require_checksum_field(const pb::Message& message) {
  const pb::Descriptor* type = message.GetDescriptor();
  const pb::FieldDescriptor* field = type->FindFieldByNumber(kChecksumField);
  bool highest = true;
  for (int i = 0; i < type->field_count(); ++i)
    highest &= type->field(i)->number() <= kChecksumField;
  if (field == nullptr || field->type() != pb::FieldDescriptor::TYPE_FIXED32 || !highest) {
    throw std::logic_error(type->name() + " needs its checksum as its highest field, fixed32 100");
  }
}

}  // namespace

std::string checkpoint_folder(const std::string& run_folder, int64_t step) {
  char name[32];
  std::snprintf(name, sizeof name, "%s%010lld", kCheckpointStepPrefix,
                static_cast<long long>(step));
  return (std::filesystem::path(run_folder) / kCheckpointsFolder / name).string();
}

std::string service_state_path(const std::string& checkpoint_folder, const std::string& role) {
  return (std::filesystem::path(checkpoint_folder) / (role + ".state")).string();
}

std::string service_state_path_to_write(const std::string& run_folder, const std::string& role,
                                        int64_t step) {
  if (step < 1) throw RunFailure("checkpoint of step " + std::to_string(step) + " requested");
  const std::string folder = checkpoint_folder(run_folder, step);
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw RunFailure(folder + ": cannot create the checkpoint folder: " + ec.message());
  return service_state_path(folder, role);
}

std::string service_state_path_to_read(const std::string& run_folder, const std::string& role,
                                       int64_t step) {
  if (step < 1) throw BadInput("restore of step " + std::to_string(step) + " requested");
  const std::string path = service_state_path(checkpoint_folder(run_folder, step), role);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw BadInput(path + ": no " + role + " checkpoint file there");
  }
  return path;
}

std::string sealed_bytes(const pb::Message& message) {
  require_checksum_field(message);
  const pb::FieldDescriptor* field = message.GetDescriptor()->FindFieldByNumber(kChecksumField);
  if (message.GetReflection()->GetUInt32(message, field) != 0) {
    throw std::logic_error("sealed_bytes: the checksum field is set already");
  }
  std::string bytes = deterministic_bytes(message);
  if (bytes.empty() && message.ByteSizeLong() != 0) return {};
  bytes += checksum_field_bytes(crc32_of(bytes, bytes.size()));
  return bytes;
}

bool parse_sealed(const std::string& bytes, pb::Message& message) {
  require_checksum_field(message);
  const size_t trailer = checksum_field_bytes(0).size();
  if (bytes.size() < trailer) return false;
  const size_t open = bytes.size() - trailer;
  if (bytes.compare(open, trailer, checksum_field_bytes(crc32_of(bytes, open))) != 0) return false;
  return message.ParseFromString(bytes);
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
  const std::string bytes = sealed_bytes(state);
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
  // Saved entries are paths from the .pvd's folder; add() takes a frame's
  // path as written.
  const std::filesystem::path folder = std::filesystem::path(pvd_path).parent_path();
  for (const auto& entry : state.series()) {
    if (!series->add(entry.time(), (folder / entry.file()).string(), &error))
      throw RunFailure(error);
  }
  return series;
}

}  // namespace cosim
