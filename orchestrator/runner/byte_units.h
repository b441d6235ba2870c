// Byte counts as people read them, in decimal units: "999 B", "410.0 kB",
// "1.4 GB". One formatter for every size the runner prints (the results
// line, the disk estimate), so that they agree.
#pragma once

#include <cstdio>
#include <string>

namespace cosim {

inline std::string format_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB"};
  int unit = 0;
  while (bytes >= 1000 && unit < 4) {
    bytes /= 1000;
    ++unit;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, unit == 0 ? "%.0f %s" : "%.1f %s", bytes, units[unit]);
  return buffer;
}

}  // namespace cosim
