// Refill of a cell a grain has left. With liquid around: the equilibrium at
// the grain surface's velocity there, at the mean density of its liquid
// neighbours, plus the non-equilibrium part of the liquid neighbour that
// lies furthest out from the grain (Caiazzo 2008 calls this the
// "equilibrium plus non-equilibrium" refill); fluid if it has no gas
// neighbour, its mass taken from the ledger and its momentum from the
// grain, else an empty interface cell that the exchange then fills. With no
// liquid around: gas.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "free_surface_lbm.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"

namespace cosim::fluid {

template <typename Real>
void refill_cell(Lattice<Real>& lattice, GrainCoupling& coupling, double& ledger,
                 double atmospheric_density, size_t c, int32_t grain) {
  using namespace d2q9;
  const int b = lattice.cur;
  double rho = 0;
  int liquid = 0, gas = 0;
  size_t donor = 0;
  double donor_score = -HUGE_VAL;
  const SurfacePoint w = grain_surface(lattice, coupling.grains[static_cast<size_t>(grain)],
                                       lattice.cell_x(c) + 0.5, lattice.cell_y(c) + 0.5);
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = lattice.resolve(c + lattice.offset[i]);
    if (n < 0) continue;
    const size_t nn = static_cast<size_t>(n);
    const uint8_t k = lattice.kind(nn);
    if (k == kNodeGas) ++gas;
    if (k != kNodeFluid && k != kNodeInterface) continue;
    ++liquid;
    rho += lattice.moments(b, nn).rho;
    // Outward from the grain, fluid before interface.
    const double score =
        (kCx[i] * w.rx + kCy[i] * w.ry) / std::sqrt(kCx[i] * kCx[i] + kCy[i] * kCy[i]) +
        (k == kNodeFluid ? 1e3 : 0.0);
    if (score > donor_score) {
      donor_score = score;
      donor = nn;
    }
  }
  if (liquid == 0) {
    lattice.set_equilibrium(b, c, atmospheric_density, 0, 0, false);
    lattice.mass[c] = 0;
    lattice.fill[b][c] = 0;
    lattice.set_kind(c, kNodeGas);
    return;
  }
  rho /= liquid;
  const CellMoments dm = lattice.moments(b, donor);
  for (int q = 0; q < kQ; ++q) {
    const double neq =
        lattice.load_shifted(b, q, donor) - (equilibrium(q, dm.rho, dm.ux, dm.uy) - kWeight[q]);
    lattice.store_shifted(b, q, c, equilibrium(q, rho, w.ux, w.uy) - kWeight[q] + neq);
  }
  if (gas == 0) {
    // New fluid: its mass comes from the ledger, and the grain gives it its momentum.
    const double refilled = lattice.moments(b, c).rho;
    ledger -= refilled;
    lattice.mass[c] = refilled;
    lattice.fill[b][c] = 1.0;
    GrainLoad& load = coupling.pending_loads[static_cast<size_t>(grain)];
    load.fx -= refilled * w.ux;
    load.fy -= refilled * w.uy;
    load.torque -= refilled * (w.rx * w.uy - w.ry * w.ux);
    lattice.set_kind(c, kNodeFluid);
  } else {
    lattice.mass[c] = 0;
    lattice.fill[b][c] = 0;
    lattice.set_kind(c, kNodeInterface);
  }
}

}  // namespace cosim::fluid
