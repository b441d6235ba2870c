// A CSV table of doubles: a units comment line, one header line, then rows,
// written atomically.
//
// The units line is "# units: " and column=unit for every column, in column
// order, comma-separated ("1" for a pure number); readers skip it as a
// comment (numpy comments="#", pandas comment="#"). docs/outputs.md.
//
// Numbers are written with round-trip precision (shortest text that parses
// back to the same double), non-finite values as nan / inf / -inf, which
// numpy, pandas and gnuplot all read.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace cosim::io {

// "# units: a=m,b=s\n". Throws std::invalid_argument unless there is one
// unit per column and no unit holds a comma, '=' or a line break.
std::string csv_units_line(const std::vector<std::string>& columns,
                           const std::vector<std::string>& units);

class CsvTable {
 public:
  // units: one per column.
  CsvTable(std::vector<std::string> columns, std::vector<std::string> units);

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
  std::string units_line_;
  std::vector<double> values_;  // row-major
};

}  // namespace cosim::io
