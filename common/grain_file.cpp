#include "grain_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "bounded_file.h"
#include "input_limits.h"

namespace cosim {

namespace {

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

// A plain decimal number and nothing else: "0.002 mm" or "1e-3m" is refused
// rather than read as metres.
std::optional<double> plain_number(const std::string& cell) {
  const std::string text = trim(cell);
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

}  // namespace

std::vector<GrainRecord> read_grain_file(const std::string& path) {
  require_bounded_regular_file(path, "grain file", limits::kGrainFileBytes);
  std::ifstream in(path);
  if (!in) throw BadInput(path + ": grain file not found or unreadable");
  std::vector<GrainRecord> grains;
  std::unordered_map<int, int> line_of_id;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number);
    if (line.empty() || line[0] == '#' || trim(line).empty()) continue;
    if (!header_seen) {
      header_seen = true;
      if (line.rfind("id,x,y,r", 0) != 0) {
        throw BadInput(where + ": expected the header 'id,x,y,r', found '" + line.substr(0, 80) +
                       "'");
      }
      continue;
    }
    double values[4];
    size_t start = 0;
    for (int column = 0; column < 4; ++column) {
      if (start > line.size()) {
        throw BadInput(where + ": expected 4 columns id,x,y,r (metres)");
      }
      const size_t comma = line.find(',', start);
      const std::string cell =
          line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto value = plain_number(cell);
      static const char* const names[] = {"id", "x", "y", "r"};
      if (!value) {
        throw BadInput(where + ": column " + std::to_string(column + 1) + " (" + names[column] +
                       ") is not a plain number (metres, no unit): '" + trim(cell).substr(0, 40) +
                       "'");
      }
      if (!std::isfinite(*value)) {
        throw BadInput(where + ": column " + std::to_string(column + 1) + " (" + names[column] +
                       ") must be finite, got '" + trim(cell) + "'");
      }
      values[column] = *value;
      start = comma == std::string::npos ? line.size() + 1 : comma + 1;
    }
    const double id = values[0];
    if (id != std::floor(id) || id < 0 || id > std::numeric_limits<int>::max()) {
      throw BadInput(where + ": id must be a whole number from 0 to " +
                     std::to_string(std::numeric_limits<int>::max()) + ", got " +
                     std::to_string(id));
    }
    const int whole_id = static_cast<int>(id);
    const auto [previous, fresh] = line_of_id.emplace(whole_id, line_number);
    if (!fresh) {
      throw BadInput(where + ": id " + std::to_string(whole_id) + " is also used on line " +
                     std::to_string(previous->second));
    }
    if (!(values[3] > 0)) throw BadInput(where + ": radius must be positive");
    if (static_cast<std::int64_t>(grains.size()) >= limits::kGrains) {
      throw BadInput(where + ": more than " + std::to_string(limits::kGrains) +
                     " grains, the most this product accepts");
    }
    grains.push_back({whole_id, values[1], values[2], values[3]});
  }
  if (grains.empty()) throw BadInput(path + ": grain file holds no grains");
  return grains;
}

std::optional<GrainOverlap> deepest_overlap(const std::vector<GrainRecord>& grains) {
  if (grains.size() < 2) return std::nullopt;
  double largest = 0, x_min = grains[0].x, y_min = grains[0].y, x_max = x_min, y_max = y_min;
  for (const auto& g : grains) {
    largest = std::max(largest, g.r);
    x_min = std::min(x_min, g.x);
    x_max = std::max(x_max, g.x);
    y_min = std::min(y_min, g.y);
    y_max = std::max(y_max, g.y);
  }
  // Cells at least one largest diameter wide, so that overlapping discs sit
  // in neighbouring cells, and at most a million along a side, so that any
  // finite coordinates give indices that fit an integer.
  const double cell = std::max(2 * largest, std::max(x_max - x_min, y_max - y_min) * 1e-6);
  auto cell_of = [&](const GrainRecord& g) {
    const auto i = static_cast<std::int64_t>((g.x - x_min) / cell);
    const auto j = static_cast<std::int64_t>((g.y - y_min) / cell);
    return std::pair{i, j};
  };
  auto key = [](std::int64_t i, std::int64_t j) { return (i << 32) ^ (j & 0xffffffff); };
  std::unordered_map<std::int64_t, std::vector<size_t>> cells;
  cells.reserve(grains.size());
  for (size_t k = 0; k < grains.size(); ++k) {
    const auto [i, j] = cell_of(grains[k]);
    cells[key(i, j)].push_back(k);
  }
  std::optional<GrainOverlap> deepest;
  for (size_t a = 0; a < grains.size(); ++a) {
    const auto [i, j] = cell_of(grains[a]);
    for (std::int64_t di = -1; di <= 1; ++di) {
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        const auto found = cells.find(key(i + di, j + dj));
        if (found == cells.end()) continue;
        for (const size_t b : found->second) {
          if (b <= a) continue;
          const double dx = grains[b].x - grains[a].x, dy = grains[b].y - grains[a].y;
          const double depth = grains[a].r + grains[b].r - std::sqrt(dx * dx + dy * dy);
          const double relative = depth / std::min(grains[a].r, grains[b].r);
          if (relative > 0 && (!deepest || relative > deepest->relative_depth)) {
            deepest = GrainOverlap{grains[a].id, grains[b].id, relative};
          }
        }
      }
    }
  }
  return deepest;
}

}  // namespace cosim
