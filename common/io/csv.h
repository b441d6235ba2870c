// A CSV table of doubles: one header line, then rows, written atomically.
//
// Numbers are written with round-trip precision (shortest text that parses
// back to the same double), non-finite values as nan / inf / -inf, which
// numpy, pandas and gnuplot all read.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace cosim::io {

class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns);

  // Throws std::invalid_argument unless values has one entry per column.
  void add_row(std::span<const double> values);
  void add_row(std::initializer_list<double> values) {
    add_row(std::span<const double>(values.begin(), values.size()));
  }

  const std::vector<std::string>& columns() const { return columns_; }
  size_t rows() const { return columns_.empty() ? 0 : values_.size() / columns_.size(); }
  void clear_rows() { values_.clear(); }

  std::string to_string() const;
  bool write(const std::string& path, std::string* error = nullptr) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  // row-major
};

}  // namespace cosim::io
