// Number to text with round-trip precision, shared by the CSV, JSON and VTK
// writers.
//
// std::to_chars without a precision gives the shortest text that parses back
// to the same bits, so files stay small and lose nothing.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <system_error>

namespace cosim::io {

inline void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline void append_number(std::string& out, float value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline void append_number(std::string& out, int64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline std::string format_number(double value) {
  std::string text;
  append_number(text, value);
  return text;
}

}  // namespace cosim::io
