// Contact detection: the candidate contacts of a Verlet neighbour list with a
// skin, one function per contact kind, each appending sorted keys
// contact_key(disc, partner) of every pair closer than the skin.
//   disc-disc:       a cell list (counting sort by cell), cells of 2*r_max + skin;
//   disc-wall:       every active wall against every disc (walls are few);
//   disc-fixed disc: the fixed discs sorted by x, a window in x per disc.
#pragma once

#include <cstdint>
#include <vector>

#include "wall.h"

namespace cosim::grain::dem {

// Scratch of the cell list, kept between rebuilds to spare the allocations.
struct CellListScratch {
  std::vector<int32_t> cell_start, cell_order, cell_of;
};

// Pairs i < j of discs whose gap is below skin.
void find_disc_pairs(const std::vector<double>& x, const std::vector<double>& y,
                     const std::vector<double>& radius, double max_radius, double skin,
                     CellListScratch& cells, std::vector<uint64_t>& keys);

// (disc, wall) for every active wall within skin of a disc's surface.
void find_wall_candidates(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& radius, const std::vector<Wall>& walls,
                          double skin, std::vector<uint64_t>& keys);

// (disc, fixed disc) within skin; order lists the fixed discs by increasing x.
void find_fixed_disc_candidates(const std::vector<double>& x, const std::vector<double>& y,
                                const std::vector<double>& radius,
                                const std::vector<double>& fixed_x,
                                const std::vector<double>& fixed_y,
                                const std::vector<double>& fixed_r,
                                const std::vector<int32_t>& order, double fixed_max_radius,
                                double skin, std::vector<uint64_t>& keys);

}  // namespace cosim::grain::dem
