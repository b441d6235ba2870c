// The lattice: storage and addressing of the free-surface D2Q9 engine.
//
// A layer of ghost nodes surrounds the nx x ny real cells; node index
// c = (y + 1) * width + (x + 1). The distributions are nine
// structure-of-arrays planes, one copy streamed in place (the esoteric pull
// of FluidX3D, see location()); each node also has its fill fraction (per
// state parity), its mass, its node byte (kind and neighbourhood flags,
// node_flags.h) and the grain that owns it. Tiles of kTileX x kTileY cells count their liquid
// cells so that the step skips tiles of pure gas.
//
// Every room of the engine works on these arrays through the helpers here;
// none of them owns storage.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/collision.h"
#include "lattice/d2q9.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// Tiles of the activity map. Wide tiles keep the streams of the pull kernel long.
inline constexpr int kTileX = 128;
inline constexpr int kTileY = 8;

template <typename Real>
struct Lattice {
  Lattice(int nx_cells, int ny_cells, bool periodic_along_x, bool periodic_along_y)
      : nx(nx_cells), ny(ny_cells), periodic_x(periodic_along_x), periodic_y(periodic_along_y) {
    using namespace d2q9;
    width = static_cast<size_t>(nx) + 2;
    height = static_cast<size_t>(ny) + 2;
    cells = width * height;
    // Planes a whole number of 64-byte lines apart share one alignment, so the
    // bulk kernel's vector stores to all nine can be aligned at once; a plane
    // of a multiple of 4 KiB would alias the planes' addresses in the caches.
    const size_t per_line = 64 / sizeof(Real);
    plane = (cells + per_line - 1) / per_line * per_line;
    if (plane * sizeof(Real) % 4096 == 0) plane += per_line;
    tiles_x = (nx + kTileX - 1) / kTileX;
    tiles_y = (ny + kTileY - 1) / kTileY;
    for (int i = 0; i < kQ; ++i) offset[i] = kCx[i] + kCy[i] * static_cast<int64_t>(width);
    for (int b = 0; b < 2; ++b)
      for (int q = 0; q < kQ; ++q)
        place[b * kQ + q] =
            slot(b, q) * static_cast<int64_t>(plane) + (pushed(q) ? offset[q] : int64_t{0});

    f.assign(kQ * plane, Real(0));
    for (auto& buffer : fill) buffer.assign(cells, 0.0);
    mass.assign(cells, 0.0);
    node.assign(cells, kNodeGas);
    owner.assign(cells, -1);
    tile_liquid.assign(static_cast<size_t>(tiles_x) * tiles_y, 0);
  }

  size_t index(int x, int y) const { return static_cast<size_t>(y + 1) * width + (x + 1); }
  int cell_x(size_t c) const { return static_cast<int>(c % width) - 1; }
  int cell_y(size_t c) const { return static_cast<int>(c / width) - 1; }
  size_t tile_of(size_t c) const {
    return static_cast<size_t>(cell_y(c) / kTileY) * tiles_x + cell_x(c) / kTileX;
  }
  // Real cell behind an index, following periodic edges; -1 for a wall ghost.
  int64_t resolve(size_t c) const;
  uint8_t kind(size_t c) const { return node[c] & kKindMask; }

  // In-place streaming (esoteric pull). State b's post-collision
  // distribution q of node c lives at location(b, q, c): the rest one in
  // the node's own plane 0; those of the four directions pointing up or
  // right ("pushed": +x, +y, (1,1), (-1,1)) at the neighbour c + c_q, the
  // other four at c itself; in plane q for b = 0 and in plane opposite(q)
  // for b = 1. A step from state b reads, for every updated node, the nine
  // values arriving at it, and writes its nine new ones (state 1 - b) to the
  // same nine places: each place belongs to one node in a step, so nodes can
  // be updated in any order and on any thread, and every cache line the
  // step writes it has just read (no write-allocate, no second copy). The
  // bulk kernel touches only the node and its neighbours up and to the right.
  // Behind a periodic edge a pushed value lands in a ghost and stays there
  // until the next sweep hands it to the partner (sync_periodic_ghosts).
  static constexpr bool pushed(int q) { return q == 1 || q == 2 || q == 5 || q == 6; }
  static constexpr int slot(int b, int q) { return b == 0 ? q : d2q9::kOpposite[q]; }
  size_t location(int b, int q, size_t c) const {
    return static_cast<size_t>(static_cast<int64_t>(c) + place[b * d2q9::kQ + q]);
  }

  // Distribution q of node c in state b, as stored: the deviation f - w
  // from the rest state (better resolved in float, and all arithmetic stays
  // on deviations so that round-off scales with them).
  double load_shifted(int b, int q, size_t c) const {
    return static_cast<double>(f[location(b, q, c)]);
  }
  void store_shifted(int b, int q, size_t c, double value) {
    f[location(b, q, c)] = static_cast<Real>(value);
  }

  // Density and physical velocity of node c in buffer b.
  CellMoments moments(int b, size_t c) const;
  void set_equilibrium(int b, size_t c, double rho, double ux, double uy, bool at_rest_under_force);
  // Changes a cell's kind, keeps the tile's liquid count and queues the
  // cell for refresh_changed_flags.
  void set_kind(size_t c, uint8_t new_kind);
  // Recomputes the neighbourhood flags of one real cell from its neighbours' kinds.
  void refresh_flags(size_t c);
  // Flags in the 3x3 neighbourhood of every cell whose kind changed.
  void refresh_changed_flags();
  // Every cell's flags and every tile's liquid count from the kinds alone.
  void refresh_all_flags();

  int nx, ny;
  // Ghost columns that mirror the edge columns of a neighbouring block (a
  // lattice decomposed along x, lattice/halo.h): resolve() takes them for
  // real cells, as the cells they mirror are.
  bool halo_low = false, halo_high = false;
  size_t width = 0, height = 0, cells = 0;
  size_t plane = 0;  // stride between the distributions' planes (cells padded)
  int tiles_x = 0, tiles_y = 0;
  bool periodic_x, periodic_y;
  std::array<int64_t, d2q9::kQ> offset{};
  std::array<int64_t, 2 * d2q9::kQ> place{};  // location(b, q, c) - c
  // Body acceleration (Guo forcing): the stored momentum includes half of it.
  double accel_x = 0, accel_y = 0;

  std::vector<Real> f;  // nine planes of `plane` values, streamed in place
  std::vector<double> fill[2];
  std::vector<double> mass;
  std::vector<uint8_t> node;
  // Grain owning each node (-1 outside grains; periodic ghosts mirror their partner).
  std::vector<int32_t> owner;
  std::vector<int> tile_liquid;
  std::vector<size_t> changed;  // cells whose kind changed since the last flag refresh
  int cur = 0;                  // parity of the current state (location, fill)
};

template <typename Real>
int64_t Lattice<Real>::resolve(size_t c) const {
  int x = cell_x(c);
  int y = cell_y(c);
  if ((x < 0 && !halo_low) || (x >= nx && !halo_high)) {
    if (!periodic_x) return -1;
    x = (x + nx) % nx;
  }
  if (y < 0 || y >= ny) {
    if (!periodic_y) return -1;
    y = (y + ny) % ny;
  }
  return static_cast<int64_t>(index(x, y));
}

template <typename Real>
CellMoments Lattice<Real>::moments(int b, size_t c) const {
  using namespace d2q9;
  double delta_rho = 0, jx = 0, jy = 0;
  for (int q = 0; q < kQ; ++q) {
    const double fq = load_shifted(b, q, c);
    delta_rho += fq;
    jx += kCx[q] * fq;
    jy += kCy[q] * fq;
  }
  const double rho = 1.0 + delta_rho;
  // Stored distributions are post-collision: Guo's collision adds the whole
  // force to the momentum, so the physical velocity is (j - F/2)/rho.
  if (rho <= 0) return {rho, 0, 0};
  return {rho, jx / rho - 0.5 * accel_x, jy / rho - 0.5 * accel_y};
}

template <typename Real>
void Lattice<Real>::set_equilibrium(int b, size_t c, double rho, double ux, double uy,
                                    bool at_rest_under_force) {
  using namespace d2q9;
  const double fx = rho * accel_x;
  const double fy = rho * accel_y;
  for (int q = 0; q < kQ; ++q) {
    const double cu = kCx[q] * ux + kCy[q] * uy;
    double fq =
        kWeight[q] * ((rho - 1.0) + rho * (3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy)));
    // Post-collision state of a fluid at rest under Guo forcing: feq + S/2,
    // whose pre-collision partner has momentum -F/2 and so velocity 0.
    if (at_rest_under_force) fq += 1.5 * kWeight[q] * (kCx[q] * fx + kCy[q] * fy);
    store_shifted(b, q, c, fq);
  }
}

template <typename Real>
void Lattice<Real>::set_kind(size_t c, uint8_t new_kind) {
  const bool was_liquid = is_liquid(node[c]);
  node[c] = new_kind;
  const bool now_liquid = is_liquid(new_kind);
  if (was_liquid != now_liquid) tile_liquid[tile_of(c)] += now_liquid ? 1 : -1;
  changed.push_back(c);
}

template <typename Real>
void Lattice<Real>::refresh_flags(size_t c) {
  using namespace d2q9;
  const uint8_t k = kind(c);
  if (k != kNodeFluid && k != kNodeInterface) {
    node[c] = k;
    return;
  }
  int fluid = 0, gas = 0, interface = 0;
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = resolve(c + offset[i]);
    if (n < 0) continue;
    const uint8_t nk = kind(static_cast<size_t>(n));
    fluid += nk == kNodeFluid;
    gas += nk == kNodeGas;
    interface += nk == kNodeInterface;
  }
  uint8_t flags = k;
  if (k == kNodeFluid) {
    bool all_fluid = fluid == kQ - 1;
    // A wall ghost next to the cell also needs the general kernel.
    for (int i = 1; i < kQ && all_fluid; ++i)
      if (resolve(c + offset[i]) < 0) all_fluid = false;
    if (all_fluid) flags |= kBulkBit;
  } else {
    if (fluid == 0) flags |= kNoFluidNeighboursBit;
    if (gas == 0) flags |= kNoGasNeighboursBit;
    if (fluid == 0 && interface == 0) flags |= kIsolatedBit;
  }
  node[c] = flags;
}

template <typename Real>
void Lattice<Real>::refresh_changed_flags() {
  for (const size_t c : changed) {
    for (int i = 0; i < d2q9::kQ; ++i) {
      const int64_t n = resolve(c + offset[i]);
      if (n >= 0) refresh_flags(static_cast<size_t>(n));
    }
  }
  changed.clear();
}

template <typename Real>
void Lattice<Real>::refresh_all_flags() {
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) refresh_flags(index(x, y));
  std::fill(tile_liquid.begin(), tile_liquid.end(), 0);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (is_liquid(node[index(x, y)])) ++tile_liquid[tile_of(index(x, y))];
}

}  // namespace cosim::fluid
