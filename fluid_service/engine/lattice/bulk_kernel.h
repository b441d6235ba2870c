// The branch-free fused stream-collide kernel for bulk fluid: runs of fluid
// cells whose eight neighbours are all fluid, streamed in place. Every other liquid cell goes
// through the general kernel (stream_collide.h), which closes each link by the kind of its source.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "free_surface_lbm.h"
#include "lattice/collision.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// First cell from c (at most end) that is not bulk fluid.
template <typename Real>
size_t end_of_bulk(const Lattice<Real>& lattice, size_t c, size_t end) {
  // Eight node bytes at a time: byte by byte, this scan is a visible share
  // of a pure-fluid step.
  constexpr uint64_t kEightBulk = 0x0101010101010101ull * kBulkFluid;
  const uint8_t* node = lattice.node.data();
  for (uint64_t word; c + 8 <= end; c += 8) {
    std::memcpy(&word, &node[c], sizeof word);
    if (word != kEightBulk) break;
  }
  while (c < end && node[c] == kBulkFluid) ++c;
  return c;
}

// Streams and collides the bulk cells [begin, end) in place, from state cur
// to 1 - cur (Lattice::location); returns the largest squared speed of the
// run. The arithmetic is in the storage precision (collision.h). Each cell's nine new values go
// where the nine it read came from: the value leaving along q where the one arriving along
// opposite(q) was.
template <CollisionKind Op, bool Smag, typename Real>
double bulk_run(Lattice<Real>& lattice, const RelaxationParameters& relaxation, size_t begin,
                size_t end) {
  using d2q9::kQ;
  using L = Lattice<Real>;
  Real* const base = lattice.f.data();
  const int b = lattice.cur;
  const size_t n = lattice.plane;
  Real* const p0 = base + static_cast<size_t>(L::slot(b, 0)) * n;
  Real* const p1 = base + static_cast<size_t>(L::slot(b, 1)) * n;
  Real* const p2 = base + static_cast<size_t>(L::slot(b, 2)) * n;
  Real* const p3 = base + static_cast<size_t>(L::slot(b, 3)) * n;
  Real* const p4 = base + static_cast<size_t>(L::slot(b, 4)) * n;
  Real* const p5 = base + static_cast<size_t>(L::slot(b, 5)) * n;
  Real* const p6 = base + static_cast<size_t>(L::slot(b, 6)) * n;
  Real* const p7 = base + static_cast<size_t>(L::slot(b, 7)) * n;
  Real* const p8 = base + static_cast<size_t>(L::slot(b, 8)) * n;
  const size_t w = lattice.width;
  const RelaxationParameters p = relaxation;
  double peak2 = 0;
  // Every place a cell reads and writes belongs to that cell alone in the
  // step, so the iterations are independent although the planes overlap.
#pragma omp simd reduction(max : peak2)
  for (size_t c = begin; c < end; ++c) {
    Real f[kQ];
    f[0] = p0[c];
    f[1] = p1[c];
    f[2] = p2[c];
    f[3] = p3[c + 1];
    f[4] = p4[c + w];
    f[5] = p5[c];
    f[6] = p6[c];
    f[7] = p7[c + w + 1];
    f[8] = p8[c + w - 1];
    const CellMoments m = collide<Op, Smag, Real>(f, p);
    p0[c] = f[0];
    p3[c + 1] = f[1];
    p4[c + w] = f[2];
    p1[c] = f[3];
    p2[c] = f[4];
    p7[c + w + 1] = f[5];
    p8[c + w - 1] = f[6];
    p5[c] = f[7];
    p6[c] = f[8];
    // NaN compares false and would be dropped by the max: a NaN speed
    // becomes +inf, which the finite check then reports.
    const double speed2 = m.ux * m.ux + m.uy * m.uy;
    peak2 = std::max(peak2, speed2 == speed2 ? speed2 : HUGE_VAL);
  }
  return peak2;
}

}  // namespace cosim::fluid
