#include "frame.h"

#include <cstring>
#include <limits>

namespace cosim::transport {

namespace {

void put_u32(unsigned char* out, uint32_t value) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<unsigned char>(value >> (8 * i));
}

uint32_t get_u32(const unsigned char* in) {
  uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<uint32_t>(in[i]) << (8 * i);
  return value;
}

}  // namespace

void encode_frame(const google::protobuf::MessageLite& message, zmq::message_t& frame,
                  std::string_view extra_payload) {
  const size_t size = message.ByteSizeLong();
  const size_t payload = size + extra_payload.size();
  if (payload > std::numeric_limits<uint32_t>::max()) {
    throw std::length_error("message of " + std::to_string(payload) + " bytes is too large");
  }
  frame.rebuild(kFrameHeaderBytes + payload);
  auto* bytes = static_cast<unsigned char*>(frame.data());
  put_u32(bytes, kFrameMagic);
  put_u32(bytes + 4, static_cast<uint32_t>(payload));
  message.SerializeWithCachedSizesToArray(bytes + kFrameHeaderBytes);
  if (!extra_payload.empty()) {
    std::memcpy(bytes + kFrameHeaderBytes + size, extra_payload.data(), extra_payload.size());
  }
}

std::string decode_frame(const void* data, size_t size, google::protobuf::MessageLite& message) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  if (size < kFrameHeaderBytes || get_u32(bytes) != kFrameMagic) {
    return "not a cosim frame (" + std::to_string(size) + " bytes without the frame header)";
  }
  const uint32_t payload = get_u32(bytes + 4);
  if (payload != size - kFrameHeaderBytes) {
    return "truncated or padded frame: the header announces " + std::to_string(payload) +
           " bytes, " + std::to_string(size - kFrameHeaderBytes) + " arrived";
  }
  if (payload > static_cast<uint32_t>(std::numeric_limits<int>::max())) {
    return "frame of " + std::to_string(payload) + " bytes is larger than a message can be";
  }
  if (!message.ParseFromArray(bytes + kFrameHeaderBytes, static_cast<int>(payload))) {
    return "the " + std::to_string(payload) + " bytes do not parse as a " + message.GetTypeName();
  }
  return "";
}

}  // namespace cosim::transport
