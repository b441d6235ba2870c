// Cell conversions of the free surface: which interface cells fill or empty
// after their mass exchange, and the conversions themselves, serially in a
// fixed order (deterministic): filled cells turn their gas neighbours into
// new interface cells, emptied cells turn their fluid neighbours into
// interface cells, and the excess or missing mass goes to the interface
// neighbours (excess_mass.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "free_surface/excess_mass.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

enum class Conversion { kNone, kToFluid, kToGas };

// What interface cell `node` (its node byte) of new mass `mass` and density
// rho turns into, with the hysteresis h: fluid above (1 + h) rho, gas below
// -h rho (Thuerey 2007).
inline Conversion interface_conversion(uint8_t node, double mass, double rho, double h) {
  const bool no_fluid = (node & kNoFluidNeighboursBit) != 0;
  const bool no_gas = (node & kNoGasNeighboursBit) != 0;
  // Thuerey (2007): besides the hysteresis thresholds, lonely interface
  // cells are emptied (no fluid neighbour, under 10%) so that no stray
  // interface layer survives.
  // A one-cell droplet is below the lattice's resolution: every incoming
  // distribution is rebuilt from the atmosphere, nothing damps it, and at
  // tau near 1/2 its density oscillation grows until it blows up. It turns
  // to gas, and its mass goes to the ledger (it has no interface neighbour
  // to receive it) to be placed with the next conversion.
  // An interface cell with no gas neighbour but a fluid one lies inside the
  // liquid: under a surface smeared over two layers of interface cells, or
  // left behind where a grain went through the surface. It takes no
  // atmospheric link, so its fluid is already full; only its mass says
  // otherwise, and that missing mass would stay as empty volume that floats
  // the surface (+1.7% to +2.8% of a disc's volume pushed into a tank,
  // tests/fluid/test_grain_moving.cpp). It becomes fluid at any fill (Thuerey
  // fills such cells from 90%), the deficit going to the ledger.
  const bool enclosed = no_gas && !no_fluid;
  const bool isolated = (node & kIsolatedBit) != 0;
  if (mass > (1.0 + h) * rho || enclosed) return Conversion::kToFluid;
  if (isolated || mass < -h * rho || (no_fluid && !no_gas && mass < 0.1 * rho))
    return Conversion::kToGas;
  return Conversion::kNone;
}

// Converts the cells listed (in that order) in the new buffer 1 - cur.
// marks is per node scratch, all zero before and after; ledger is the
// excess-mass ledger and atmospheric_density the density of new interface
// cells without liquid neighbours and of a full surface cell.
template <typename Real>
void convert_cells(Lattice<Real>& lattice, const std::vector<size_t>& to_fluid,
                   const std::vector<size_t>& to_gas, std::vector<uint8_t>& marks, double& ledger,
                   double atmospheric_density) {
  using namespace d2q9;
  if (to_fluid.empty() && to_gas.empty()) return;
  const int nb = 1 - lattice.cur;
  constexpr uint8_t kMarkFluid = 1, kMarkGas = 2, kMarkNew = 4;
  for (const size_t c : to_fluid) marks[c] = kMarkFluid;
  for (const size_t c : to_gas) marks[c] = kMarkGas;

  // Filled cells: gas neighbours become interface cells, and neighbours about
  // to empty stay interface so that fluid never touches gas.
  std::vector<size_t> created;
  for (const size_t c : to_fluid) {
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = lattice.resolve(c + lattice.offset[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (marks[nn] == kMarkGas) {
        marks[nn] = 0;
      } else if (lattice.kind(nn) == kNodeGas && !(marks[nn] & kMarkNew)) {
        marks[nn] = kMarkNew;
        created.push_back(nn);
      }
    }
  }
  for (const size_t c : to_fluid) lattice.set_kind(c, kNodeFluid);
  // New interface cells start at the equilibrium of their liquid neighbours'
  // mean density and velocity, with no mass.
  for (const size_t z : created) {
    double rho = 0, ux = 0, uy = 0;
    int count = 0;
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = lattice.resolve(z + lattice.offset[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (!is_liquid(lattice.node[nn]) || (marks[nn] & kMarkNew)) continue;
      const CellMoments m = lattice.moments(nb, nn);
      rho += m.rho;
      ux += m.ux;
      uy += m.uy;
      ++count;
    }
    if (count > 0) {
      rho /= count;
      ux /= count;
      uy /= count;
    } else {
      rho = atmospheric_density;
    }
    lattice.set_equilibrium(nb, z, rho, ux, uy, false);
    lattice.mass[z] = 0;
    lattice.fill[nb][z] = 0;
    lattice.set_kind(z, kNodeInterface);
  }
  // Emptied cells: fluid neighbours become interface cells holding their density.
  std::vector<size_t> emptied;
  for (const size_t c : to_gas) {
    if (marks[c] != kMarkGas) continue;  // kept by a filling neighbour
    emptied.push_back(c);
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = lattice.resolve(c + lattice.offset[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (lattice.kind(nn) != kNodeFluid || marks[nn] == kMarkFluid) continue;
      lattice.mass[nn] = lattice.moments(nb, nn).rho;
      lattice.fill[nb][nn] = 1.0;
      lattice.set_kind(nn, kNodeInterface);
    }
  }
  for (const size_t c : emptied) lattice.set_kind(c, kNodeGas);

  // Excess and missing mass, in list order (deterministic).
  for (const size_t c : to_fluid) {
    const double rho = lattice.moments(nb, c).rho;
    const double excess = lattice.mass[c] - rho;
    lattice.mass[c] = rho;
    lattice.fill[nb][c] = 1.0;
    distribute_excess(lattice, ledger, atmospheric_density, c, excess, true);
  }
  for (const size_t c : emptied) {
    const double excess = lattice.mass[c];
    lattice.mass[c] = 0;
    lattice.fill[nb][c] = 0;
    distribute_excess(lattice, ledger, atmospheric_density, c, excess, false);
  }
  for (const size_t c : to_fluid) marks[c] = 0;
  for (const size_t c : to_gas) marks[c] = 0;
  for (const size_t z : created) marks[z] = 0;

  lattice.refresh_changed_flags();
}

}  // namespace cosim::fluid
