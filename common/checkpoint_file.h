// The services' checkpoint files (proto/checkpoint.proto, ServiceState):
// written atomically, read back with every check that keeps a run from
// resuming on a state that is not its own.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "checkpoint.pb.h"
#include "io/vtk.h"

namespace google::protobuf {
class Message;
}

namespace cosim {

inline constexpr const char* kCheckpointsFolder = "checkpoints";
inline constexpr const char* kCheckpointStepPrefix = "step_";

// <run>/checkpoints/step_<step, 10 digits>
std::string checkpoint_folder(const std::string& run_folder, int64_t step);
// <folder>/<role>.state
std::string service_state_path(const std::string& checkpoint_folder, const std::string& role);

// The file a service saves its state after `step` into, derived from its own
// run folder (requests name no paths), with its folder created. Throws
// RunFailure for a step below 1 or a folder that cannot be made.
std::string service_state_path_to_write(const std::string& run_folder, const std::string& role,
                                        int64_t step);
// The file a service restores the state after `step` from. Throws BadInput
// unless it is a regular file (a device or a FIFO would never end or block).
std::string service_state_path_to_read(const std::string& run_folder, const std::string& role,
                                       int64_t step);

// A checkpoint message's bytes (its checksum field unset) followed by that
// field holding the CRC-32 of the bytes before it; empty if it cannot be
// encoded.
std::string sealed_bytes(const google::protobuf::Message& message);
// Parses bytes into message and checks its checksum; false when the bytes do
// not parse or the checksum does not match (the file is damaged).
bool parse_sealed(const std::string& bytes, google::protobuf::Message& message);

// Writes the state to path atomically (temporary file, then rename).
// Returns the bytes written; throws RunFailure naming the path on failure.
// The header every service state starts with, after checking that the
// checkpoint asked for is of the step the service has completed.
wire::ServiceState service_state_header(const std::string& role, const std::string& digest,
                                        const std::string& engine, int64_t step,
                                        int64_t requested_step);

uint64_t write_service_state(const std::string& path, const wire::ServiceState& state);

// Reads the state at path and checks that it is a state of this role, scene
// digest and engine, saved after `step`. Throws BadInput naming the path and
// what differs.
wire::ServiceState read_service_state(const std::string& path, const std::string& role,
                                      const std::string& digest, const std::string& engine,
                                      int64_t step);

// The frames of a ParaView series so far, and the series rebuilt from them
// (its .pvd rewritten to hold exactly those frames).
void save_series(const io::PvdSeries* series, wire::ServiceState& state);
std::unique_ptr<io::PvdSeries> restore_series(const std::string& pvd_path,
                                              const wire::ServiceState& state);

}  // namespace cosim
