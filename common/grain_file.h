// Grain list files: CSV with the header `id,x,y,r` (metres), '#' comments.
#pragma once

#include <string>
#include <vector>

#include "bad_input.h"

namespace cosim {

struct GrainRecord {
  int id = 0;
  double x = 0, y = 0, r = 0;  // m
};

// Throws BadInput naming the file and line of the first bad row.
std::vector<GrainRecord> read_grain_file(const std::string& path);

}  // namespace cosim
