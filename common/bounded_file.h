// The one check before reading a file named by the user: it exists, it is a
// regular file (a device, a pipe or a socket could stream for ever) and it
// is no larger than its ceiling (input_limits.h). Throws BadInput naming the
// file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "bad_input.h"

namespace cosim {

inline void require_bounded_regular_file(const std::string& path, const std::string& what,
                                         std::uint64_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw BadInput(path + ": " + what + " not found");
  if (!std::filesystem::is_regular_file(status)) {
    throw BadInput(path + ": a " + what + " must be a regular file");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > max_bytes) {
    throw BadInput(path + ": " + what + " of " + std::to_string(bytes) +
                   " bytes is larger than the " + std::to_string(max_bytes) +
                   " this product reads");
  }
}

}  // namespace cosim
