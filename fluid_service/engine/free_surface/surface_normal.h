// Surface geometry: the outward normal of an interface cell from the fill
// fractions around it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// Unit outward surface normal -grad(eps)/|grad(eps)| of interface cell c,
// from the fill fractions of the current buffer; (0, 0) where eps is flat.
template <typename Real>
std::pair<double, double> interface_normal(const Lattice<Real>& lattice, size_t c) {
  using namespace d2q9;
  const int b = lattice.cur;
  const double own = std::clamp(lattice.fill[b][c], 0.0, 1.0);
  auto liquid = [&](size_t n, double& value) {
    switch (lattice.kind(n)) {
      case kNodeFluid:
        value = 1.0;
        return true;
      case kNodeInterface:
        value = std::clamp(lattice.fill[b][n], 0.0, 1.0);
        return true;
      case kNodeGas:
        value = 0.0;
        return true;
      default:
        return false;
    }
  };
  const int64_t w = static_cast<int64_t>(lattice.width);
  // Behind a wall or solid the fraction is mirrored from the cell beside it
  // along the wall, so the surface meets walls at a right angle and a flat
  // surface has a vertical normal right up to the wall.
  auto fraction = [&](int i) {
    double value = own;
    if (liquid(c + lattice.offset[i], value)) return value;
    if (kCx[i] != 0 && kCy[i] != 0) {
      if (liquid(c + kCy[i] * w, value)) return value;
      if (liquid(c + kCx[i], value)) return value;
    }
    return own;
  };
  // Parker & Youngs style 3x3 stencil: smoother than central differences.
  double gx = 0, gy = 0;
  for (int i = 1; i < kQ; ++i) {
    const double e = fraction(i);
    const double weight = (kCx[i] != 0 && kCy[i] != 0) ? 1.0 : 2.0;
    gx += weight * kCx[i] * e;
    gy += weight * kCy[i] * e;
  }
  const double norm = std::sqrt(gx * gx + gy * gy);
  if (!(norm > 0)) return {0.0, 0.0};
  return {-gx / norm, -gy / norm};
}

}  // namespace cosim::fluid
