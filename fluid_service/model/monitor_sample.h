// Down-sampled views of the fluid for live monitoring.
#pragma once

#include <cstdint>
#include <vector>

#include "free_surface_lbm.h"
#include "shallow_water.h"
#include "units.h"

namespace cosim::fluid {

// A down-sampled view of the fluid for live monitoring: blocks of stride x
// stride cells, row 0 at the bed, x fastest. Type codes are CellType's
// (gas 0, interface 1, fluid 2, obstacle 3, grain 4).
struct MonitorSample {
  int nx = 0, ny = 0;
  double dx = 0;              // m between samples
  std::vector<uint8_t> fill;  // mean fill fraction of the block * 255
  std::vector<uint8_t> type;
};

// Block averages of a full field (x fastest, nx*ny cells of size dx metres).
// A block is grain, else obstacle, if any of its cells is; fluid only if all
// its cells are; gas only if all are; interface otherwise, so that the free
// surface stays visible however coarse the stride.
void downsample_cells(const std::vector<double>& fill, const std::vector<uint8_t>& type_codes,
                      int nx, int ny, double dx, int stride, MonitorSample& out);

// The LBM's fill fraction and cell types, down-sampled by stride (>= 1).
void sample_lbm_fields(const LbmEngine& engine, const LatticeUnits& units, int stride,
                       MonitorSample& out);

// The 1D depth as a side view: each sample column holds the mean depth of
// its stride cells, filling the samples below the surface, over the domain
// height (or the water, if deeper).
void sample_shallow_water_fields(const ShallowWater1D& solver, double domain_height, int stride,
                                 MonitorSample& out);

}  // namespace cosim::fluid
