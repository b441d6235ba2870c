// probes.csv: the units line, the header, then one row per probe step (step,
// t, T, then the fluid's probes and the grains'), one complete line per write
// and flushed, so that a run that stops part-way leaves every row written so
// far intact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cosim.pb.h"
#include "scene.pb.h"

namespace cosim {

// The unit of every column the scene's probes give (step, t, T, each probe's
// column and its derived ones, the grains' columns), by column name.
std::map<std::string, std::string> probe_column_units(const scene::Scene& scene);

class ProbeFile {
 public:
  // units: by column name (probe_column_units); a column without one is
  // written as "unknown".
  ProbeFile(const std::string& path, std::map<std::string, std::string> units);
  // Continues a file already cut back to a checkpoint's `bytes` and `rows`.
  ProbeFile(const std::string& path, uint64_t bytes, uint64_t rows, size_t columns);
  uint64_t bytes() const { return bytes_; }
  uint64_t rows() const { return rows_; }
  size_t columns() const { return column_count_; }
  // The header comes with the first row. Throws RunFailure when the columns
  // change during the run or the write fails.
  void write_row(int64_t step, double t, double T, const std::vector<wire::ProbeValue>& columns);

 private:
  std::string path_;
  std::ofstream out_;
  std::map<std::string, std::string> units_;
  bool header_written_ = false;
  size_t column_count_ = 0;
  uint64_t bytes_ = 0;  // written so far (checkpoints)
  uint64_t rows_ = 0;
};

}  // namespace cosim
