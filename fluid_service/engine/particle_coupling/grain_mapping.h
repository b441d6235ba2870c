// Mapping of the grains onto the lattice: cells whose centre lies inside a
// disc become grain cells, cells a grain leaves are refilled (refill.h).
//
// Mass of cells a grain covers and creates where it leaves: both go through
// the ledger. The wall-velocity term of the moving bounce-back is what
// pushes the displaced water aside (it adds, per step, the mass of the
// volume the grain sweeps in front of it and removes the same behind), so
// covered water is removed rather than handed to neighbours, which would
// count the displacement twice. Fluid cells covered give the grain their
// momentum (Aidun et al. 1998).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"
#include "particle_coupling/refill.h"

namespace cosim::fluid {

// Moves the grains to these states (see LbmEngine::set_grains).
template <typename Real>
void map_grains(Lattice<Real>& lattice, GrainCoupling& coupling, double& ledger,
                double atmospheric_density, const std::vector<GrainDisc>& grains,
                bool initial_placement) {
  if (!initial_placement && grains.size() != coupling.grains.size())
    throw std::invalid_argument("the number of grains changed between steps");
  const int b = lattice.cur;
  const int nx = lattice.nx, ny = lattice.ny;
  coupling.grains = grains;
  coupling.pending_loads.assign(coupling.grains.size(), GrainLoad{});
  if (coupling.loads.size() != coupling.grains.size())
    coupling.loads.assign(coupling.grains.size(), GrainLoad{});

  // New owner map in previous_owner (all -1 here), then swap.
  std::vector<int32_t>& next = coupling.previous_owner;
  coupling.next_grain_cells.clear();
  for (size_t g = 0; g < coupling.grains.size(); ++g) {
    const GrainDisc& d = coupling.grains[g];
    if (!(d.radius > 0) || !std::isfinite(d.x) || !std::isfinite(d.y))
      throw std::invalid_argument("grain " + std::to_string(g) +
                                  " has no finite position or radius");
    // The disc's box, clipped to one lattice on either side before it is
    // held in an int: a disc far outside or larger than the lattice (a
    // corrupt state) then costs at most nine lattices of work, and a disc
    // inside keeps its box.
    auto clip = [](double cell, int n) {
      return static_cast<int>(std::clamp(cell, -static_cast<double>(n), 2.0 * n - 1));
    };
    const int x0 = clip(std::floor(d.x - d.radius), nx);
    const int x1 = clip(std::ceil(d.x + d.radius), nx);
    const int y0 = clip(std::floor(d.y - d.radius), ny);
    const int y1 = clip(std::ceil(d.y + d.radius), ny);
    const double r2 = d.radius * d.radius;
    for (int y = y0; y <= y1; ++y) {
      int yy = y;
      if (y < 0 || y >= ny) {
        if (!lattice.periodic_y) continue;
        yy = ((y % ny) + ny) % ny;
      }
      const double dy = y + 0.5 - d.y;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - d.x;
        if (dx * dx + dy * dy >= r2) continue;
        int xx = x;
        if (x < 0 || x >= nx) {
          if (!lattice.periodic_x) continue;
          xx = ((x % nx) + nx) % nx;
        }
        const size_t c = lattice.index(xx, yy);
        if (lattice.kind(c) == kNodeObstacle) continue;
        if (next[c] < 0) coupling.next_grain_cells.push_back(c);
        next[c] = static_cast<int32_t>(g);
      }
    }
  }
  // owner: the new map; previous_owner: the old one.
  lattice.owner.swap(coupling.previous_owner);
  // next_grain_cells: the old list.
  coupling.grain_cells.swap(coupling.next_grain_cells);

  for (const size_t c : coupling.grain_cells) {
    if (coupling.previous_owner[c] >= 0) continue;  // was grain already
    const uint8_t k = lattice.kind(c);
    if (k == kNodeFluid || k == kNodeInterface) {
      const CellMoments m = lattice.moments(b, c);
      const double mass = k == kNodeFluid ? m.rho : lattice.mass[c];
      if (!initial_placement) {
        ledger += mass;
        const int32_t g = lattice.owner[c];
        GrainLoad& load = coupling.pending_loads[static_cast<size_t>(g)];
        const SurfacePoint w = grain_surface(lattice, coupling.grains[static_cast<size_t>(g)],
                                             lattice.cell_x(c) + 0.5, lattice.cell_y(c) + 0.5);
        load.fx += mass * m.ux;
        load.fy += mass * m.uy;
        load.torque += mass * (w.rx * m.uy - w.ry * m.ux);
      }
    }
    lattice.mass[c] = 0;
    lattice.fill[b][c] = 0;
    lattice.set_kind(c, kNodeGrain);
  }
  for (const size_t c : coupling.next_grain_cells) {
    if (lattice.owner[c] < 0)
      refill_cell(lattice, coupling, ledger, atmospheric_density, c, coupling.previous_owner[c]);
  }
  for (const size_t c : coupling.next_grain_cells) coupling.previous_owner[c] = -1;

  lattice.refresh_changed_flags();
}

}  // namespace cosim::fluid
