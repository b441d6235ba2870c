// The branch-free fused pull-stream-collide kernel for bulk fluid: runs of
// fluid cells whose eight neighbours are all fluid, from buffer cur to the
// other one. Every other liquid cell goes through the general kernel
// (stream_collide.h), which closes each link by the kind of its source.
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

// Streams and collides the bulk cells [begin, end); returns the largest
// squared speed of the run.
template <CollisionKind Op, bool Smag, typename Real>
double bulk_run(Lattice<Real>& lattice, const RelaxationParameters& relaxation, size_t begin,
                size_t end) {
  using d2q9::kQ;
  const Real* __restrict src = lattice.f[lattice.cur].data();
  Real* __restrict dst = lattice.f[1 - lattice.cur].data();
  const size_t n = lattice.plane;
  const int64_t w = static_cast<int64_t>(lattice.width);
  const RelaxationParameters p = relaxation;
  double peak2 = 0;
#pragma omp simd reduction(max : peak2)
  for (size_t c = begin; c < end; ++c) {
    double f[kQ];
    f[0] = static_cast<double>(src[c]);
    f[1] = static_cast<double>(src[1 * n + c - 1]);
    f[2] = static_cast<double>(src[2 * n + c - w]);
    f[3] = static_cast<double>(src[3 * n + c + 1]);
    f[4] = static_cast<double>(src[4 * n + c + w]);
    f[5] = static_cast<double>(src[5 * n + c - w - 1]);
    f[6] = static_cast<double>(src[6 * n + c - w + 1]);
    f[7] = static_cast<double>(src[7 * n + c + w + 1]);
    f[8] = static_cast<double>(src[8 * n + c + w - 1]);
    const CellMoments m = collide<Op, Smag>(f, p);
    for (int q = 0; q < kQ; ++q) dst[q * n + c] = static_cast<Real>(f[q]);
    // NaN compares false and would be dropped by the max: a NaN speed
    // becomes +inf, which the finite check then reports.
    const double speed2 = m.ux * m.ux + m.uy * m.uy;
    peak2 = std::max(peak2, speed2 == speed2 ? speed2 : HUGE_VAL);
  }
  return peak2;
}

}  // namespace cosim::fluid
