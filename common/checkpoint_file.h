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
