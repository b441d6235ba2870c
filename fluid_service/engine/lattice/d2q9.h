// The D2Q9 velocity set in lattice units (dx = dt = 1, c_s^2 = 1/3).
//
// Direction order: rest, the four axis directions counter-clockwise from +x,
// then the four diagonals counter-clockwise from (+1,+1). With this order the
// opposite of direction i is a fixed table, and i and its opposite never share
// a parity trick, so the table is explicit.
#pragma once

#include <array>

namespace cosim::fluid::d2q9 {

inline constexpr int kQ = 9;
inline constexpr std::array<int, kQ> kCx = {0, 1, 0, -1, 0, 1, -1, -1, 1};
inline constexpr std::array<int, kQ> kCy = {0, 0, 1, 0, -1, 1, 1, -1, -1};
inline constexpr std::array<int, kQ> kOpposite = {0, 3, 4, 1, 2, 7, 8, 5, 6};
inline constexpr std::array<double, kQ> kWeight = {4.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9, 1.0 / 9,
                                                   1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
inline constexpr double kCs2 = 1.0 / 3.0;

// Direction with the y component mirrored (specular reflection on a wall of
// normal y) and with the x component mirrored (wall of normal x).
inline constexpr std::array<int, kQ> kMirrorY = {0, 1, 4, 3, 2, 8, 7, 6, 5};
inline constexpr std::array<int, kQ> kMirrorX = {0, 3, 2, 1, 4, 6, 5, 8, 7};

// Second-order equilibrium of paper eq. 4.
inline double equilibrium(int i, double rho, double ux, double uy) {
  const double cu = kCx[i] * ux + kCy[i] * uy;
  const double uu = ux * ux + uy * uy;
  return kWeight[i] * rho * (1.0 + 3.0 * cu + 4.5 * cu * cu - 1.5 * uu);
}

}  // namespace cosim::fluid::d2q9
