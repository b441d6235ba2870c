#include "contact_detection.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "contact_list.h"

namespace cosim::grain::dem {

void find_disc_pairs(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& radius, double max_radius, double skin,
                     CellListScratch& cells, std::vector<uint64_t>& keys) {
  const std::size_t n = x.size();
  if (n < 2) return;
  double xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  // A non-finite or overflowing position (the grains went unstable, or a
  // load from the wire was absurd) would become a cell index by an undefined
  // conversion: stop with the disc named instead.
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::runtime_error("the DEM's disc " + std::to_string(i) +
                               " has no finite position (x = " + std::to_string(x[i]) +
                               ", y = " + std::to_string(y[i]) + "): the grains went unstable");
    }
  }
  if (!std::isfinite(xmax - xmin) || !std::isfinite(ymax - ymin)) {
    throw std::runtime_error(
        "the DEM's discs spread beyond any finite extent: the grains went "
        "unstable");
  }
  double cell = 2.0 * max_radius + skin;
  // A few far-flung discs must not blow the grid up: cap the cell count.
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  while (((xmax - xmin) / cell + 1.0) * ((ymax - ymin) / cell + 1.0) > max_cells) cell *= 1.5;
  const int nx = static_cast<int>((xmax - xmin) / cell) + 1;
  const int ny = static_cast<int>((ymax - ymin) / cell) + 1;
  const std::size_t cell_count = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  auto& cell_start = cells.cell_start;
  auto& cell_order = cells.cell_order;
  auto& cell_of = cells.cell_of;
  cell_start.assign(cell_count + 1, 0);
  cell_of.resize(n);
  cell_order.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(nx - 1, static_cast<int>((x[i] - xmin) / cell));
    const int cy = std::min(ny - 1, static_cast<int>((y[i] - ymin) / cell));
    cell_of[i] = cy * nx + cx;
    ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<int32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      cell_order[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
          static_cast<int32_t>(i);
    }
  }
  const std::size_t first_key = keys.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell_of[i] % nx;
    const int cy = cell_of[i] / nx;
    for (int oy = std::max(0, cy - 1); oy <= std::min(ny - 1, cy + 1); ++oy) {
      for (int ox = std::max(0, cx - 1); ox <= std::min(nx - 1, cx + 1); ++ox) {
        const std::size_t c = static_cast<std::size_t>(oy * nx + ox);
        for (int32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
          const auto j = static_cast<std::size_t>(cell_order[static_cast<std::size_t>(k)]);
          if (j <= i) continue;
          const double dx = x[j] - x[i];
          const double dy = y[j] - y[i];
          const double reach = radius[i] + radius[j] + skin;
          if (dx * dx + dy * dy < reach * reach) {
            keys.push_back(contact_key(static_cast<int32_t>(i), static_cast<int32_t>(j)));
          }
        }
      }
    }
  }
  std::sort(keys.begin() + static_cast<std::ptrdiff_t>(first_key), keys.end());
}

void find_wall_candidates(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& radius, const std::vector<Wall>& walls,
                          double skin, std::vector<uint64_t>& keys) {
  // Disc-major, wall-minor: the keys come out sorted.
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const Wall& wall = walls[w];
      if (!wall.active) continue;
      const WallSegment& s = wall.segment;
      const double ex = s.bx - s.ax, ey = s.by - s.ay;
      double t = ((x[i] - s.ax) * ex + (y[i] - s.ay) * ey) / (ex * ex + ey * ey);
      t = std::clamp(t, 0.0, 1.0);
      const double dx = x[i] - (s.ax + t * ex);
      const double dy = y[i] - (s.ay + t * ey);
      const double reach = radius[i] + skin;
      if (dx * dx + dy * dy < reach * reach) {
        keys.push_back(contact_key(static_cast<int32_t>(i), static_cast<int32_t>(w)));
      }
    }
  }
}

void find_fixed_disc_candidates(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& radius,
                                const std::vector<double>& fixed_x,
                                const std::vector<double>& fixed_y,
                                const std::vector<double>& fixed_r,
                                const std::vector<int32_t>& order, double fixed_max_radius,
                                double skin, std::vector<uint64_t>& keys) {
  if (fixed_x.empty()) return;
  const std::size_t first_key = keys.size();
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double reach_x = radius[i] + fixed_max_radius + skin;
    auto first = std::lower_bound(
        order.begin(), order.end(), x[i] - reach_x,
        [&](int32_t k, double value) { return fixed_x[static_cast<std::size_t>(k)] < value; });
    for (auto it = first; it != order.end(); ++it) {
      const auto k = static_cast<std::size_t>(*it);
      if (fixed_x[k] > x[i] + reach_x) break;
      const double dx = x[i] - fixed_x[k];
      const double dy = y[i] - fixed_y[k];
      const double reach = radius[i] + fixed_r[k] + skin;
      if (dx * dx + dy * dy < reach * reach) {
        keys.push_back(contact_key(static_cast<int32_t>(i), static_cast<int32_t>(k)));
      }
    }
  }
  std::sort(keys.begin() + static_cast<std::ptrdiff_t>(first_key), keys.end());
}

}  // namespace cosim::grain::dem
