// Excess-mass distribution: a converted interface cell hands the mass it
// has beyond a full cell (filled) or below an empty one (emptied) to its
// interface neighbours, weighted by the surface normal (Thuerey 2007): a
// filled cell pushes its excess outwards, an emptied one takes its deficit
// from inwards. Mass that finds no interface neighbour waits in the ledger
// and joins the next distribution that can place it.
//
// Runs during the conversions, after the stream-collide sweep: the new
// state is in buffer 1 - cur.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// Liquid fraction of node c in the new buffer: 1 for fluid, the clamped
// fill for interface cells, 0 otherwise.
template <typename Real>
double liquid_fraction(const Lattice<Real>& lattice, size_t c) {
  switch (lattice.kind(c)) {
    case kNodeFluid:
      return 1.0;
    case kNodeInterface:
      return std::clamp(lattice.fill[1 - lattice.cur][c], 0.0, 1.0);
    default:
      return 0.0;
  }
}

// Places `excess` (negative: a deficit) of converted cell c on its interface
// neighbours, with what the ledger can add; the ledger keeps what finds no
// receiver. cell_mass is the mass of a full cell at the surface (the
// atmospheric density), which bounds what the ledger gives per receiver.
template <typename Real>
void distribute_excess(Lattice<Real>& lattice, double& ledger, double cell_mass, size_t c,
                       double excess, bool filled) {
  using namespace d2q9;
  const int nb = 1 - lattice.cur;
  auto fraction_at = [&](int64_t offset) {
    const int64_t n = lattice.resolve(c + offset);
    return n < 0 ? liquid_fraction(lattice, c) : liquid_fraction(lattice, static_cast<size_t>(n));
  };
  const int64_t w = static_cast<int64_t>(lattice.width);
  const double normal_x = 0.5 * (fraction_at(-1) - fraction_at(1));
  const double normal_y = 0.5 * (fraction_at(-w) - fraction_at(w));

  int64_t receivers[kQ];
  double weights[kQ];
  int count = 0;
  double weight_sum = 0;
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = lattice.resolve(c + lattice.offset[i]);
    if (n < 0) continue;
    const size_t nn = static_cast<size_t>(n);
    // Converted cells are fluid or gas by now; new interface cells do receive.
    if (lattice.kind(nn) != kNodeInterface) continue;
    const double along = kCx[i] * normal_x + kCy[i] * normal_y;
    receivers[count] = n;
    weights[count] = std::max(0.0, filled ? along : -along);
    weight_sum += weights[count];
    ++count;
  }
  if (count == 0) {
    ledger += excess;
    return;
  }
  // Each placement takes at most a tenth of a cell's mass per receiver from
  // the ledger, so a removed droplet returns spread over many conversions
  // instead of flooding one neighbourhood (and triggering conversions there).
  const double limit = 0.1 * cell_mass * count;
  const double taken = std::clamp(ledger, -limit, limit);
  excess += taken;
  ledger -= taken;
  if (weight_sum <= 0) {
    for (int k = 0; k < count; ++k) weights[k] = 1.0;
    weight_sum = count;
  }
  double given = 0;
  for (int k = 0; k < count; ++k) {
    const size_t r = static_cast<size_t>(receivers[k]);
    // The last receiver takes the remainder, so the sum is exact.
    const double share = k + 1 == count ? excess - given : excess * weights[k] / weight_sum;
    given += share;
    lattice.mass[r] += share;
    lattice.fill[nb][r] = lattice.mass[r] / lattice.moments(nb, r).rho;
  }
}

}  // namespace cosim::fluid
