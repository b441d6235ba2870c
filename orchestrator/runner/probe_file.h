// probes.csv: one row per probe step (step, t, T, then the fluid's probes and
// the grains'), one complete line per write and flushed, so that a run that
// stops part-way leaves every row written so far intact.
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "cosim.pb.h"

namespace cosim {

class ProbeFile {
 public:
  explicit ProbeFile(const std::string& path);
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
  bool header_written_ = false;
  size_t column_count_ = 0;
  uint64_t bytes_ = 0;  // written so far (checkpoints)
  uint64_t rows_ = 0;
};

}  // namespace cosim
