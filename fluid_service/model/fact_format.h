// Numbers in the LBM model's texts (summary facts, the runtime detector's
// messages): ten significant digits.
#pragma once

#include <cstdio>
#include <string>

namespace cosim::fluid {

inline std::string format_fact(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

}  // namespace cosim::fluid
