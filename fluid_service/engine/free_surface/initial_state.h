// Initial states: liquid at rest in hydrostatic balance from a fill field,
// or a uniform flow without a free surface.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// fill and obstacle per cell, x fastest (obstacle may be empty). Cells with
// fill >= 1 become fluid, 0 < fill < 1 interface; the density is
// hydrostatic in each column from the atmospheric density at the surface.
template <typename Real>
void initialise_hydrostatic(Lattice<Real>& lattice, const std::vector<double>& fill,
                            const std::vector<uint8_t>& obstacle, double atmospheric_density,
                            double gravity) {
  using namespace d2q9;
  const int nx = lattice.nx, ny = lattice.ny;
  const int b = lattice.cur;
  const size_t n = static_cast<size_t>(nx) * ny;
  if (fill.size() != n || (!obstacle.empty() && obstacle.size() != n))
    throw std::invalid_argument("initial fill and obstacle fields must have nx*ny values");
  const double rho_a = atmospheric_density;
  for (int x = 0; x < nx; ++x) {
    double depth_above = 0;  // liquid height above the current cell, cells
    for (int y = ny - 1; y >= 0; --y) {
      const size_t k = static_cast<size_t>(y) * nx + x;
      const size_t c = lattice.index(x, y);
      if (!obstacle.empty() && obstacle[k]) {
        lattice.node[c] = kNodeObstacle;
        lattice.set_equilibrium(b, c, rho_a, 0, 0, false);
        continue;
      }
      const double eps = std::clamp(fill[k], 0.0, 1.0);
      // Hydrostatic: c_s^2 d(rho)/dy = -rho g, so rho = rho_A exp(3 g d).
      const double rho = rho_a * std::exp(3.0 * gravity * (depth_above + 0.5 * eps));
      depth_above += eps;
      if (eps <= 0) {
        lattice.node[c] = kNodeGas;
        lattice.set_equilibrium(b, c, rho_a, 0, 0, false);
        lattice.mass[c] = 0;
        lattice.fill[b][c] = 0;
      } else {
        lattice.node[c] = eps >= 1 ? kNodeFluid : kNodeInterface;
        lattice.set_equilibrium(b, c, rho, 0, 0, true);
        lattice.mass[c] = eps * rho;
        lattice.fill[b][c] = eps;
      }
    }
  }
  // A fluid cell must not touch gas: such cells become full interface cells.
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t c = lattice.index(x, y);
      if (lattice.kind(c) != kNodeFluid) continue;
      for (int i = 1; i < kQ; ++i) {
        const int64_t nb = lattice.resolve(c + lattice.offset[i]);
        if (nb >= 0 && lattice.kind(static_cast<size_t>(nb)) == kNodeGas) {
          lattice.node[c] = kNodeInterface;
          lattice.fill[b][c] = 1.0;
          lattice.mass[c] = lattice.moments(b, c).rho;
          break;
        }
      }
    }
  }
  lattice.refresh_all_flags();
  lattice.changed.clear();
}

template <typename Real>
void initialise_uniform(Lattice<Real>& lattice, double density, double ux, double uy) {
  const int b = lattice.cur;
  for (int y = 0; y < lattice.ny; ++y) {
    for (int x = 0; x < lattice.nx; ++x) {
      const size_t c = lattice.index(x, y);
      lattice.node[c] = kNodeFluid;
      lattice.set_equilibrium(b, c, density, ux, uy, false);
      lattice.mass[c] = density;
      lattice.fill[b][c] = 1.0;
    }
  }
  lattice.refresh_all_flags();
  lattice.changed.clear();
}

}  // namespace cosim::fluid
