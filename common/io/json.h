// A small JSON object writer for summary files: nested objects, strings,
// booleans, integers, doubles with round-trip precision, and arrays of
// numbers or strings. Keys keep their insertion order; setting a key again
// replaces its value in place.
//
// JSON has no NaN or infinity: a non-finite double is written as null, so the
// file stays valid and the missing value is visible.
#pragma once

#include <concepts>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace cosim::io {

// s as a JSON string literal, with quotes: escapes ", \ and control
// characters; other bytes (UTF-8) pass through.
std::string json_quote(std::string_view s);

class JsonObject {
 public:
  JsonObject();
  ~JsonObject();
  JsonObject(const JsonObject& other);
  JsonObject& operator=(const JsonObject& other);
  JsonObject(JsonObject&&) noexcept;
  JsonObject& operator=(JsonObject&&) noexcept;

  JsonObject& set(std::string_view key, double value);
  JsonObject& set(std::string_view key, bool value);
  // Any integer type (int, int64_t, size_t...), written exactly; an unsigned
  // value above INT64_MAX is written as a double.
  template <std::integral T>
  requires(!std::same_as<T, bool>) JsonObject& set(std::string_view key, T value) {
    if constexpr (std::is_unsigned_v<T>) {
      if (static_cast<uint64_t>(value) > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
        return set(key, static_cast<double>(value));
    }
    return set_integer(key, static_cast<int64_t>(value));
  }
  JsonObject& set(std::string_view key, std::string_view value);
  JsonObject& set(std::string_view key, const char* value) {
    return set(key, std::string_view(value));
  }
  JsonObject& set(std::string_view key, const JsonObject& value);
  JsonObject& set_null(std::string_view key);
  JsonObject& set_numbers(std::string_view key, std::span<const double> values);
  JsonObject& set_strings(std::string_view key, std::span<const std::string> values);

  // The nested object under key, created empty if absent (or if key held
  // something else), for building in place: summary.object("lattice").set(...).
  JsonObject& object(std::string_view key);

  bool contains(std::string_view key) const;
  size_t size() const;

  // indent 0: one line; otherwise pretty-printed with that many spaces.
  std::string dump(int indent = 2) const;
  bool write(const std::string& path, std::string* error = nullptr) const;

 private:
  struct Entry;
  JsonObject& set_integer(std::string_view key, int64_t value);
  Entry& entry_for(std::string_view key);
  void dump_to(std::string& out, int indent, int depth) const;
  std::vector<Entry> entries_;
};

}  // namespace cosim::io
