// Grain list files: CSV with the header `id,x,y,r` (metres), '#' comments;
// further columns (a final_state.csv's velocities) are ignored.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bad_input.h"

namespace cosim {

struct GrainRecord {
  int id = 0;
  double x = 0, y = 0, r = 0;  // m
};

// Throws BadInput naming the file and line of the first bad row: a file that
// is not a regular file or is too large, a cell that is not a plain finite
// number, an id that is not a whole number or is used twice, a radius <= 0.
std::vector<GrainRecord> read_grain_file(const std::string& path);

// The deepest overlap between two grains, as a fraction of the smaller
// radius; nothing when no two grains overlap.
struct GrainOverlap {
  int id_a = 0, id_b = 0;
  double relative_depth = 0;
};
std::optional<GrainOverlap> deepest_overlap(const std::vector<GrainRecord>& grains);

}  // namespace cosim
