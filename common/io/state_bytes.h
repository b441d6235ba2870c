// Raw byte streams for checkpoints: scalars and vectors of trivially copyable
// values are copied bit for bit (doubles as IEEE bits), which is what makes a
// restored state bit-identical to the saved one. Same-machine format (host
// byte order, no versioning beyond what the caller writes first).
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cosim::io {

class StateWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <typename T>
  void put(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<uint64_t>(values.size());
    if (!values.empty()) {
      bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
    }
  }
  void put(const std::string& text) {
    put<uint64_t>(text.size());
    bytes_.append(text);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Throws std::invalid_argument naming `what` on a truncated stream.
class StateReader {
 public:
  StateReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <typename T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    require(sizeof(T));
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
  }
  template <typename T>
  void get(std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    uint64_t n = 0;
    get(n);
    if (n > (bytes_.size() - offset_) / (sizeof(T) > 0 ? sizeof(T) : 1)) fail("truncated");
    values.resize(n);
    if (n > 0) std::memcpy(values.data(), bytes_.data() + offset_, n * sizeof(T));
    offset_ += n * sizeof(T);
  }
  void get(std::string& text) {
    uint64_t n = 0;
    get(n);
    require(n);
    text.assign(bytes_, offset_, n);
    offset_ += n;
  }
  template <typename T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  bool done() const { return offset_ == bytes_.size(); }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(what_ + ": " + why + " checkpoint");
  }

 private:
  void require(std::size_t n) const {
    if (n > bytes_.size() - offset_) fail("truncated");
  }
  const std::string& bytes_;
  std::string what_;
  std::size_t offset_ = 0;
};

}  // namespace cosim::io
