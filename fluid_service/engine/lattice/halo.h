// The halo of a block of a lattice decomposed along x: what the in-place
// sweep (stream_collide.h) reads or writes across an x edge that another
// block owns, packed into bytes and unpacked on the other side. No MPI here:
// decomposition/ moves the bytes.
//
// In the in-place layout (lattice.h) a cell keeps the values it sends in the
// four directions pointing down or left and pushes those pointing up or
// right into its neighbour. So of the three directions pointing across an
// edge, each step:
// - the pushed ones (+x and (1,1) across the high edge, (-1,1) across the
//   low one) landed in this block's ghost column and go to their homes in
//   the neighbour's edge column (the "pushed" message);
// - the others, read where the neighbour's edge cell keeps them, are copied
//   into this block's ghost column with the edge cells' node bytes (kind and
//   flags), fill and mass (the "copies" message).
// Each direction carries the ny rows whose value a real cell sent and a real
// cell reads (a pushed diagonal from the top row lands in the top ghost row,
// which a periodic edge along y hands to row 0; a copied diagonal pointing
// down adds row 0 for the mirror of a free-slip bed): 3 ny + 1 values each
// way. Node bytes, fill and mass carry the ghost rows too (a corner's kind
// closes links of the edge cells).
// The sizes are HaloContents' in decomposition/slab_plan.h.
//
// A step from state b: the pushed values both ways, then the local periodic
// ghosts (edges.h: a top ghost row must hold its partner's values once
// those have arrived), then the copies both ways, then the sweep.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "lattice/d2q9.h"
#include "lattice/lattice.h"

namespace cosim::fluid {

enum class HaloSide { kLow, kHigh };  // the edge at x = -1, at x = nx

inline HaloSide opposite(HaloSide side) {
  return side == HaloSide::kLow ? HaloSide::kHigh : HaloSide::kLow;
}

// Directions pointing across `side`, the pushed ones or the others.
inline std::vector<int> directions_toward(HaloSide side, bool pushed_ones) {
  std::vector<int> directions;
  const int cx = side == HaloSide::kLow ? -1 : 1;
  for (int q = 1; q < d2q9::kQ; ++q) {
    const bool pushed = q == 1 || q == 2 || q == 5 || q == 6;  // Lattice::pushed
    if (d2q9::kCx[q] == cx && pushed == pushed_ones) directions.push_back(q);
  }
  return directions;
}

template <typename Real>
class LatticeHalo {
 public:
  using Byte = unsigned char;

  static int edge_column(const Lattice<Real>& lattice, HaloSide side) {
    return side == HaloSide::kLow ? 0 : lattice.nx - 1;
  }
  static int ghost_column(const Lattice<Real>& lattice, HaloSide side) {
    return side == HaloSide::kLow ? -1 : lattice.nx;
  }
  // Rows [first, last) of the column that direction q's values are taken
  // from. Pushed: the ny rows a real cell pushed into. Copies: the ny rows a
  // real cell of the neighbour reads along q, and for a diagonal pointing
  // down also row 0, which a cell beside a free-slip bed reads as the
  // mirror of the link from the bed ghost.
  static std::pair<int, int> rows(int q, bool pushed, int ny) {
    const int cy = d2q9::kCy[q];
    if (pushed) return {std::max(0, cy), std::max(0, cy) + ny};
    return {0, cy < 0 ? ny + 1 : ny};
  }
  static size_t distribution_values(int ny, HaloSide side, bool pushed) {
    size_t values = 0;
    for (const int q : directions_toward(side, pushed)) {
      const auto [first, last] = rows(q, pushed, ny);
      values += static_cast<size_t>(last - first);
    }
    return values;
  }
  static size_t pushed_bytes(int ny, HaloSide side) {
    return distribution_values(ny, side, true) * sizeof(Real);
  }
  static size_t copies_bytes(int ny, HaloSide side) {
    return distribution_values(ny, side, false) * sizeof(Real) +
           (static_cast<size_t>(ny) + 2) * (sizeof(uint8_t) + 2 * sizeof(double));
  }

  // The values of state b this block's edge cells pushed across `side`.
  static void pack_pushed(const Lattice<Real>& lattice, HaloSide side, int b,
                          std::vector<Byte>& out) {
    out.resize(pushed_bytes(lattice.ny, side));
    Byte* p = out.data();
    const int x = ghost_column(lattice, side);
    for (const int q : directions_toward(side, true)) {
      const size_t plane = static_cast<size_t>(Lattice<Real>::slot(b, q)) * lattice.plane;
      const auto [first, last] = rows(q, true, lattice.ny);
      for (int y = first; y < last; ++y) put(p, lattice.f[plane + lattice.index(x, y)]);
    }
  }

  // The values the neighbour beyond `side` pushed into this block: each to
  // its home, the cell of this block's edge column it landed on or, in the
  // top ghost row, that row's partner (a wall ghost keeps its own).
  static void unpack_pushed(Lattice<Real>& lattice, HaloSide side, int b, const Byte* in) {
    const int x = edge_column(lattice, side);
    for (const int q : directions_toward(opposite(side), true)) {
      const size_t plane = static_cast<size_t>(Lattice<Real>::slot(b, q)) * lattice.plane;
      const auto [first, last] = rows(q, true, lattice.ny);
      for (int y = first; y < last; ++y) {
        const size_t n = lattice.index(x, y);
        const int64_t home = lattice.resolve(n);
        get(in, lattice.f[plane + (home >= 0 ? static_cast<size_t>(home) : n)]);
      }
    }
  }

  // What the neighbour beyond `side` reads of this block's edge column.
  static void pack_copies(const Lattice<Real>& lattice, HaloSide side, int b,
                          std::vector<Byte>& out) {
    out.resize(copies_bytes(lattice.ny, side));
    Byte* p = out.data();
    const int x = edge_column(lattice, side);
    for (const int q : directions_toward(side, false)) {
      const size_t plane = static_cast<size_t>(Lattice<Real>::slot(b, q)) * lattice.plane;
      const auto [first, last] = rows(q, false, lattice.ny);
      for (int y = first; y < last; ++y) put(p, lattice.f[plane + lattice.index(x, y)]);
    }
    for (int y = -1; y <= lattice.ny; ++y) {
      const size_t c = lattice.index(x, y);
      put(p, lattice.node[c]);
      put(p, lattice.fill[b][c]);
      put(p, lattice.mass[c]);
    }
  }

  // The neighbour's edge column into this block's ghost column on `side`.
  static void unpack_copies(Lattice<Real>& lattice, HaloSide side, int b, const Byte* in) {
    const int x = ghost_column(lattice, side);
    for (const int q : directions_toward(opposite(side), false)) {
      const size_t plane = static_cast<size_t>(Lattice<Real>::slot(b, q)) * lattice.plane;
      const auto [first, last] = rows(q, false, lattice.ny);
      for (int y = first; y < last; ++y) get(in, lattice.f[plane + lattice.index(x, y)]);
    }
    for (int y = -1; y <= lattice.ny; ++y) {
      const size_t c = lattice.index(x, y);
      get(in, lattice.node[c]);
      get(in, lattice.fill[b][c]);
      get(in, lattice.mass[c]);
    }
  }

 private:
  template <typename T>
  static void put(Byte*& p, const T& value) {
    std::memcpy(p, &value, sizeof value);
    p += sizeof value;
  }
  template <typename T>
  static void get(const Byte*& p, T& value) {
    std::memcpy(&value, p, sizeof value);
    p += sizeof value;
  }
};

}  // namespace cosim::fluid
