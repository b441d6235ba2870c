// Shared pieces of the libFuzzer harnesses: a private scratch folder, the
// split of one input into several messages, and the seed writer.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cosim::fuzz {

// A folder of this process's own under TMPDIR, made once: harnesses that
// must go through a file (the grain-file reader, checkpoints) write there
// and nowhere else.
inline const std::filesystem::path& scratch_folder() {
  static const std::filesystem::path folder = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path base = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
    auto path = base / ("cosim_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// One input as a sequence of messages, each a 2-byte little-endian length
// and that many bytes (a short last one is taken as it is), so that the
// mutator can reorder, grow and splice whole requests.
inline std::vector<std::string_view> split_messages(const uint8_t* data, size_t size,
                                                    size_t max_messages) {
  std::vector<std::string_view> messages;
  size_t at = 0;
  while (at + 2 <= size && messages.size() < max_messages) {
    const size_t length = size_t{data[at]} | (size_t{data[at + 1]} << 8);
    at += 2;
    const size_t take = length < size - at ? length : size - at;
    messages.emplace_back(reinterpret_cast<const char*>(data + at), take);
    at += take;
  }
  return messages;
}

inline std::string join_messages(const std::vector<std::string>& messages) {
  std::string out;
  for (const auto& m : messages) {
    const size_t n = m.size() < 0xffff ? m.size() : 0xffff;
    out.push_back(static_cast<char>(n & 0xff));
    out.push_back(static_cast<char>(n >> 8));
    out.append(m, 0, n);
  }
  return out;
}

// COSIM_FUZZ_WRITE_SEEDS=DIR: a harness writes its built-in seeds into DIR
// and exits, for the harnesses whose inputs are binary messages.
inline const char* seed_folder() {
  return std::getenv("COSIM_FUZZ_WRITE_SEEDS");
}

}  // namespace cosim::fuzz
