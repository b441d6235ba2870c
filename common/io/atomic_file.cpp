#include "io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace cosim::io {

namespace {

std::atomic<unsigned long> temporary_counter{0};

void set_error(std::string* error, const std::string& message) {
  if (error) *error = message;
}

}  // namespace

std::string temporary_path_for(const std::string& path) {
  const unsigned long serial = temporary_counter.fetch_add(1, std::memory_order_relaxed);
  return path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." +
         std::to_string(serial);
}

bool write_file_atomic(const std::string& path, std::string_view content, std::string* error) {
  if (path.empty()) {
    set_error(error, "write_file_atomic: empty path");
    return false;
  }
  const std::string temporary = temporary_path_for(path);
  std::FILE* file = std::fopen(temporary.c_str(), "wb");
  if (!file) {
    set_error(error, "cannot create " + temporary + ": " + std::strerror(errno));
    return false;
  }
  const size_t written = content.empty() ? 0 : std::fwrite(content.data(), 1, content.size(), file);
  const int write_errno = errno;
  const bool write_ok = written == content.size();
  // fclose flushes the stdio buffer, so its failure is a write failure too.
  const bool close_ok = std::fclose(file) == 0;
  if (!write_ok || !close_ok) {
    const int cause = write_ok ? errno : write_errno;
    std::remove(temporary.c_str());
    set_error(error, "cannot write " + temporary + ": " + std::strerror(cause));
    return false;
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const int cause = errno;
    std::remove(temporary.c_str());
    set_error(error, "cannot rename " + temporary + " to " + path + ": " + std::strerror(cause));
    return false;
  }
  return true;
}

}  // namespace cosim::io
