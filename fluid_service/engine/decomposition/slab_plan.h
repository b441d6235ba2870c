// Decomposition of the lattice into slabs along x, one per MPI rank, sized
// by the liquid and interface cells of the initial state rather than by
// width: with a free surface most of a tank is gas, which the step skips
// tile by tile, so equal widths would leave the ranks holding the column of
// water with most of the work.
//
// Pure and dependency-free: `cosim check --fluid-ranks N` and the
// decomposed engine plan from the same numbers, and the halo exchange sends
// exactly the bytes counted here (halo_exchange.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosim::fluid::decomposition {

// What one step moves across one slab edge in one direction. The in-place
// layout (lattice/lattice.h) pushes the values of +x, (1,1) and (-1,1) into
// the neighbour's column, so of the three distributions that cross an edge
// each way per row, some travel as pushed values handed to their home and
// the others as copies of the neighbour's edge column: three per row and
// direction either way, over the ny rows a real cell sends from and a real
// cell reads, plus one (row 0 of the copied diagonal pointing down, which a
// cell beside a free-slip bed reads as a mirrored link). Node bytes, fill
// and mass carry both ghost rows too (the corners' kinds close the edge
// cells' links).
struct HaloContents {
  static constexpr int kNodeBytes = 1;  // kind and neighbourhood flags
  static constexpr int kFillBytes = 8;  // fill fraction of the current state
  static constexpr int kMassBytes = 8;  // interface mass

  static int64_t distribution_values(int ny) { return 3 * static_cast<int64_t>(ny) + 1; }
  static int64_t scalar_rows(int ny) { return static_cast<int64_t>(ny) + 2; }
  // Bytes one side of an edge sends in one step (the other side sends as many).
  static int64_t bytes_per_edge_direction(int ny, int real_bytes) {
    return distribution_values(ny) * real_bytes +
           scalar_rows(ny) * (kNodeBytes + kFillBytes + kMassBytes);
  }
  // Messages per edge and direction in one step: the pushed values, then the
  // copies (which must follow the pushed values' arrival at their homes).
  static constexpr int kMessagesPerEdgeDirection = 2;
};

struct SlabBlock {
  int x_begin = 0, x_end = 0;  // columns [x_begin, x_end) of the global lattice
  int64_t cells = 0;           // real cells of the block
  int64_t liquid_cells = 0;    // liquid and interface cells of the initial state
  int neighbours = 0;          // slab edges of this block (0, 1 or 2)
  double memory_bytes = 0;     // its cells plus one halo column per edge
  int64_t halo_bytes_sent_per_step = 0;
  int64_t halo_messages_sent_per_step = 0;
  int width() const { return x_end - x_begin; }
};

struct SlabPlan {
  int nx = 0, ny = 0;
  bool periodic_x = false;  // the first and last slabs are neighbours too
  std::vector<SlabBlock> blocks;
  int64_t halo_bytes_per_step = 0;  // summed over every block's sends
  int64_t halo_messages_per_step = 0;
  // Largest block's liquid cells over the mean (1 is perfect balance).
  double liquid_imbalance = 1;
};

// liquid_per_column[x]: liquid and interface cells of column x in the initial
// state. Each of the `ranks` slabs gets at least one column; its cut is where
// the running sum of liquid cells is nearest to an equal share, and where a
// run of gas columns makes several cuts equally near, the middle of the run
// (which evens the memory of the two slabs). A lattice with no liquid at all
// is cut by width. bytes_per_cell: the engine's storage per cell (as `cosim
// check` estimates it); real_bytes: 8 in double, 4 in float. Throws
// std::invalid_argument for fewer columns than ranks.
inline SlabPlan plan_slabs(const std::vector<int64_t>& liquid_per_column, int ny, int ranks,
                           bool periodic_x, double bytes_per_cell, int real_bytes) {
  const int nx = static_cast<int>(liquid_per_column.size());
  if (ranks < 1) throw std::invalid_argument("a decomposition needs at least one rank");
  if (nx < ranks) {
    throw std::invalid_argument("the lattice has " + std::to_string(nx) + " columns, fewer than " +
                                std::to_string(ranks) + " ranks (each slab needs one at least)");
  }
  std::vector<int64_t> prefix(static_cast<size_t>(nx) + 1, 0);
  for (int x = 0; x < nx; ++x) {
    if (liquid_per_column[static_cast<size_t>(x)] < 0)
      throw std::invalid_argument("a negative count of liquid cells");
    prefix[static_cast<size_t>(x) + 1] = prefix[static_cast<size_t>(x)] + liquid_per_column[x];
  }
  const bool by_width = prefix.back() == 0;
  auto weight_before = [&](int p) -> int64_t {
    return by_width ? p : prefix[static_cast<size_t>(p)];
  };
  const int64_t total = weight_before(nx);

  // cut[k] is the first column of slab k; cut[ranks] = nx.
  std::vector<int> cut(static_cast<size_t>(ranks) + 1, 0);
  cut[static_cast<size_t>(ranks)] = nx;
  for (int k = 1; k < ranks; ++k) {
    // Compared in integers: k * total / ranks scaled by ranks.
    const int64_t target = static_cast<int64_t>(k) * total;
    auto distance = [&](int p) {
      const int64_t d = weight_before(p) * ranks - target;
      return d < 0 ? -d : d;
    };
    int best = 0;
    for (int p = 1; p <= nx; ++p)
      if (distance(p) < distance(best)) best = p;
    // The run of positions sharing the best one's running sum.
    int first = best, last = best;
    while (first > 0 && weight_before(first - 1) == weight_before(best)) --first;
    while (last < nx && weight_before(last + 1) == weight_before(best)) ++last;
    cut[static_cast<size_t>(k)] = first + (last - first) / 2;
  }
  // At least one column per slab, in order.
  for (int k = 1; k < ranks; ++k)
    cut[static_cast<size_t>(k)] =
        std::max(cut[static_cast<size_t>(k)], cut[static_cast<size_t>(k) - 1] + 1);
  for (int k = ranks - 1; k >= 1; --k)
    cut[static_cast<size_t>(k)] =
        std::min(cut[static_cast<size_t>(k)], cut[static_cast<size_t>(k) + 1] - 1);

  SlabPlan plan;
  plan.nx = nx;
  plan.ny = ny;
  plan.periodic_x = periodic_x && ranks > 1;
  const int64_t per_edge = HaloContents::bytes_per_edge_direction(ny, real_bytes);
  int64_t most_liquid = 0;
  for (int k = 0; k < ranks; ++k) {
    SlabBlock block;
    block.x_begin = cut[static_cast<size_t>(k)];
    block.x_end = cut[static_cast<size_t>(k) + 1];
    block.cells = static_cast<int64_t>(block.width()) * ny;
    block.liquid_cells =
        prefix[static_cast<size_t>(block.x_end)] - prefix[static_cast<size_t>(block.x_begin)];
    if (ranks > 1) block.neighbours = plan.periodic_x ? 2 : (k == 0 || k == ranks - 1 ? 1 : 2);
    block.memory_bytes =
        bytes_per_cell * static_cast<double>(block.width() + block.neighbours) * ny;
    block.halo_bytes_sent_per_step = block.neighbours * per_edge;
    block.halo_messages_sent_per_step = block.neighbours * HaloContents::kMessagesPerEdgeDirection;
    plan.halo_bytes_per_step += block.halo_bytes_sent_per_step;
    plan.halo_messages_per_step += block.halo_messages_sent_per_step;
    most_liquid = std::max(most_liquid, block.liquid_cells);
    plan.blocks.push_back(block);
  }
  if (prefix.back() > 0)
    plan.liquid_imbalance =
        static_cast<double>(most_liquid) * ranks / static_cast<double>(prefix.back());
  return plan;
}

}  // namespace cosim::fluid::decomposition
