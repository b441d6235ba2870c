#include "grain_file.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace cosim {

std::vector<GrainRecord> read_grain_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw BadInput(path + ": grain file not found or unreadable");
  std::vector<GrainRecord> grains;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      header_seen = true;
      if (line.rfind("id,x,y,r", 0) != 0) {
        throw BadInput(path + ":" + std::to_string(line_number) +
                       ": expected the header 'id,x,y,r', found '" + line + "'");
      }
      continue;
    }
    std::stringstream row(line);
    std::string cell;
    double values[4];
    int column = 0;
    while (std::getline(row, cell, ',') && column < 4) {
      char* end = nullptr;
      values[column] = std::strtod(cell.c_str(), &end);
      if (cell.empty() || (*end != '\0' && *end != '\r' && *end != ' ')) {
        throw BadInput(path + ":" + std::to_string(line_number) + ": column " +
                       std::to_string(column + 1) + " is not a number: '" + cell + "'");
      }
      ++column;
    }
    if (column < 4) {
      throw BadInput(path + ":" + std::to_string(line_number) + ": expected 4 columns id,x,y,r");
    }
    if (!(values[3] > 0)) {
      throw BadInput(path + ":" + std::to_string(line_number) + ": radius must be positive");
    }
    grains.push_back({static_cast<int>(values[0]), values[1], values[2], values[3]});
  }
  if (grains.empty()) throw BadInput(path + ": grain file holds no grains");
  return grains;
}

}  // namespace cosim
