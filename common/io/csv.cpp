#include "io/csv.h"

#include <stdexcept>

#include "io/atomic_file.h"
#include "io/number_format.h"

namespace cosim::io {

std::string csv_units_line(const std::vector<std::string>& columns,
                           const std::vector<std::string>& units) {
  if (units.size() != columns.size())
    throw std::invalid_argument("CSV units: " + std::to_string(units.size()) + " units for " +
                                std::to_string(columns.size()) + " columns");
  std::string line = "# units: ";
  for (size_t c = 0; c < columns.size(); ++c) {
    if (units[c].empty() || units[c].find_first_of(",=\n\r") != std::string::npos)
      throw std::invalid_argument("CSV units: unit of " + columns[c] +
                                  " is empty or holds , = or a line break");
    if (c) line += ',';
    line += columns[c];
    line += '=';
    line += units[c];
  }
  line += '\n';
  return line;
}

CsvTable::CsvTable(std::vector<std::string> columns, std::vector<std::string> units)
    : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("CsvTable: no columns");
  for (const auto& name : columns_) {
    // A comma, quote or line break would need quoting, which this writer does
    // not do; column names in this project are identifiers.
    if (name.find_first_of(",\"\n\r=") != std::string::npos)
      throw std::invalid_argument("CsvTable: column name needs quoting: " + name);
  }
  units_line_ = csv_units_line(columns_, units);
}

void CsvTable::add_row(std::span<const double> values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("CsvTable: row has " + std::to_string(values.size()) +
                                " values for " + std::to_string(columns_.size()) + " columns");
  values_.insert(values_.end(), values.begin(), values.end());
}

std::string CsvTable::to_string() const {
  std::string text;
  text.reserve(values_.size() * 20 + columns_.size() * 10);
  text += units_line_;
  for (size_t c = 0; c < columns_.size(); ++c) {
    if (c) text += ',';
    text += columns_[c];
  }
  text += '\n';
  const size_t width = columns_.size();
  for (size_t i = 0; i < values_.size(); ++i) {
    append_number(text, values_[i]);
    text += (i % width == width - 1) ? '\n' : ',';
  }
  return text;
}

bool CsvTable::write(const std::string& path, std::string* error) const {
  return write_file_atomic(path, to_string(), error);
}

}  // namespace cosim::io
