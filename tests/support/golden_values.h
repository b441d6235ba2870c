// Golden values for the regression tests: CSV files under
// tests/regression/golden/ that this code wrote, each opening with comment
// lines (# ...) that say what it holds and the commit that wrote it, then a
// header row and the rows.
//
// tests/regression/regenerate_golden.sh runs the regression tests with
// COSIM_REGENERATE_GOLDEN set to the commit (git rev-parse HEAD): each test then
// writes its file from the values it computes instead of comparing with it.
#pragma once

#include <gtest/gtest.h>

#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cosim::golden {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  int column(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return -1;
  }
};

inline std::string path(const std::string& name) {
  return std::string(COSIM_SOURCE_DIR) + "/tests/regression/golden/" + name;
}

// The commit to record when regenerating, or empty when comparing.
inline std::string regenerating_at_commit() {
  const char* commit = std::getenv("COSIM_REGENERATE_GOLDEN");
  return commit ? commit : "";
}

inline std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ls(line);
  std::string cell;
  while (std::getline(ls, cell, ',')) cells.push_back(cell);
  return cells;
}

inline Table read(const std::string& name) {
  Table table;
  std::ifstream in(path(name));
  EXPECT_TRUE(in.good()) << path(name) << " is missing: tests/regression/regenerate_golden.sh";
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (table.columns.empty())
      table.columns = split(line);
    else
      table.rows.push_back(split(line));
  }
  return table;
}

// description: one or more lines saying what the values are and how they were made.
inline void write(const std::string& name, const std::string& description, const Table& table) {
  std::ofstream out(path(name));
  ASSERT_TRUE(out.good()) << path(name);
  std::stringstream lines(description);
  std::string line;
  while (std::getline(lines, line)) out << "# " << line << "\n";
  out << "# written by tests/regression/regenerate_golden.sh at commit " << regenerating_at_commit()
      << "\n";
  auto write_row = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
    out << "\n";
  };
  write_row(table.columns);
  for (const auto& row : table.rows) write_row(row);
}

// A double as the shortest text that reads back to the same bits.
inline std::string exact(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace cosim::golden
