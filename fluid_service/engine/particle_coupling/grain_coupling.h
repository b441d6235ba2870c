// The state of the grain-fluid coupling beside the lattice (whose owner
// array maps each node to its grain), and the geometry of a grain's surface.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/lattice.h"

namespace cosim::fluid {

struct GrainCoupling {
  std::vector<GrainDisc> grains;
  // The owner map before the last mapping: all -1 between calls to
  // map_grains, where it holds the old map for a moment.
  std::vector<int32_t> previous_owner;
  std::vector<size_t> grain_cells;       // cells inside a grain, in mapping order
  std::vector<size_t> next_grain_cells;  // scratch of map_grains
  std::vector<GrainLoad> pending_loads;  // from covering and refilling, added at the next step
  std::vector<GrainLoad> loads;          // of the last step
  double wall_mass = 0;  // mass the grains' wall-velocity terms put into the fluid so far
};

// Offset from a grain's centre to lattice point (px, py), with periodic
// edges taken the short way round, and the grain surface's velocity there.
struct SurfacePoint {
  double rx, ry, ux, uy;
};

template <typename Real>
SurfacePoint grain_surface(const Lattice<Real>& lattice, const GrainDisc& d, double px, double py) {
  double rx = px - d.x, ry = py - d.y;
  if (lattice.periodic_x) rx -= lattice.nx * std::round(rx / lattice.nx);
  if (lattice.periodic_y) ry -= lattice.ny * std::round(ry / lattice.ny);
  return {rx, ry, d.vx - d.omega * ry, d.vy + d.omega * rx};
}

}  // namespace cosim::fluid
