// One wire frame: an 8-byte header (a magic word, then the payload length)
// and a serialized Request or Reply. Protobuf parses many byte strings
// happily, including a valid message cut short at a field boundary; the
// header lets a service refuse random bytes and truncated messages outright
// instead of acting on them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <google/protobuf/message_lite.h>
#include <zmq.hpp>

namespace cosim::transport {

inline constexpr size_t kFrameHeaderBytes = 8;
inline constexpr uint32_t kFrameMagic = 0x6d736f63;  // "cosm", little-endian
// The largest message either side accepts from its peer (the ZeroMQ limit
// on each socket that receives one): well above the largest step reply or
// monitoring field, so that a peer announcing more is refused before its
// bytes are buffered.
inline constexpr int64_t kMaxMessageBytes = int64_t{256} << 20;
// Heartbeats (8 bytes) and subscriptions (a topic) are tiny; CURVE's
// handshake commands, a few hundred bytes, pass the same limit.
inline constexpr int64_t kMaxSmallMessageBytes = 4096;

// Serializes `message` into `frame` (its storage is replaced, the object is
// reused), followed by `extra_payload`: bytes of further fields of the same
// message type, which protobuf merges into it on parsing.
void encode_frame(const google::protobuf::MessageLite& message, zmq::message_t& frame,
                  std::string_view extra_payload = {});

// Parses a frame into `message`; returns an empty string on success, else why
// the frame was refused.
std::string decode_frame(const void* data, size_t size, google::protobuf::MessageLite& message);

}  // namespace cosim::transport
