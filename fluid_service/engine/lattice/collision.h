// Collision operators with Guo forcing, for one cell.
//
// BGK: f_i <- f_i - (f_i - feq_i)/tau + (1 - 1/(2 tau)) S_i.
// TRT (Ginzburg): the even and odd parts relax with omega+ = 1/tau and
// omega- from the magic parameter Lambda = (tau+ - 1/2)(tau- - 1/2).
// tau- may be bounded (RelaxationParameters::trt_max_tau_minus): near
// tau+ = 1/2 Lambda alone puts tau- in the thousands, and the odd moments a
// free surface disturbs every step then accumulate instead of relaxing.
// Guo, Zheng & Shi (2002): S_i = w_i [3 (c_i - u) + 9 (c_i.u) c_i].F with the
// velocity shifted by F/2, so a fluid at rest under gravity stays at rest.
// Smagorinsky (Hou et al. 1996): tau_eff = (tau + sqrt(tau^2 + 18 sqrt(2) C^2 |Pi|/rho))/2,
// Pi the non-equilibrium momentum flux.
#pragma once

#include <algorithm>
#include <cmath>

#include "free_surface_lbm.h"
#include "lattice/d2q9.h"

namespace cosim::fluid {

struct RelaxationParameters {
  double tau = 0.6;
  double trt_magic = 0.25;
  // Upper bound on TRT's odd relaxation time tau-, applied per cell with
  // Smagorinsky (without it, fold it into trt_magic); by default none.
  double trt_max_tau_minus = HUGE_VAL;
  double smagorinsky_c2 = 0.01;  // C_s^2
  double ax = 0, ay = 0;         // body acceleration, lattice units
};

struct CellMoments {
  double rho, ux, uy;
};

// f holds the pre-collision distributions shifted by their rest weights
// (f_i - w_i) and receives the post-collision ones, shifted the same way.
// Working on deviations keeps every rounding error proportional to the
// deviation, not to w_i: total mass then drifts by round-off of the
// deviations only (about 1e-4 of what unshifted arithmetic gives).
// Returns the density and the Guo velocity. T is the arithmetic's type: the
// bulk kernel computes in its storage precision (float then halves the
// vector work as well as the bytes), every other caller in double.
//
// Both operators work on the four pairs (i, opposite i): the even part of
// the equilibrium and of the source needs one c.u per pair, and the odd part
// is 3 w (rho c.u) and 3 w (c.F), so the pair form does not compute the
// shared part twice (docs/fluid-kernel-speed.md has the measurement). BGK is
// the pair form with omega- = omega+.
// Always inlined: called out of line, the bulk kernel's loop cannot be
// vectorised, and GCC judges the Smagorinsky variant too large to inline.
template <CollisionKind Op, bool Smagorinsky, typename T = double>
[[gnu::always_inline]] inline CellMoments collide(T (&f)[d2q9::kQ], const RelaxationParameters& p) {
  using namespace d2q9;
  const T delta_rho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
  const T rho = T(1) + delta_rho;
  const T jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
  const T jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
  const T force_x = rho * T(p.ax);
  const T force_y = rho * T(p.ay);
  const T inv_rho = T(1) / rho;
  const T ux = (jx + T(0.5) * force_x) * inv_rho;
  const T uy = (jy + T(0.5) * force_y) * inv_rho;
  const T uu15 = T(1.5) * (ux * ux + uy * uy);
  const T uf = ux * force_x + uy * force_y;

  // Pairs (1,3), (2,4), (5,7), (6,8), with c = (1,0), (0,1), (1,1), (-1,1).
  // Written out pair by pair in scalars: as a loop over index tables, the
  // single-cell (interface) collision was vectorised across the four pairs
  // with gathers and scatters and ran four times slower.
  const T cu2 = ux + uy, cu3 = uy - ux;
  const T cf2 = force_x + force_y, cf3 = force_y - force_x;
  constexpr T kW1 = T(1.0 / 9), kW2 = T(1.0 / 36), kW0 = T(kWeight[0]);
  constexpr T k3W1 = T(3.0 * (1.0 / 9)), k3W2 = T(3.0 * (1.0 / 36)), k3W0 = T(3.0 * kWeight[0]);
  const T half = T(0.5), k45 = T(4.5), k9 = T(9), k3 = T(3);
  const T even0 = half * (f[1] + f[3]) - kW1 * (delta_rho + rho * (k45 * ux * ux - uu15));
  const T even1 = half * (f[2] + f[4]) - kW1 * (delta_rho + rho * (k45 * uy * uy - uu15));
  const T even2 = half * (f[5] + f[7]) - kW2 * (delta_rho + rho * (k45 * cu2 * cu2 - uu15));
  const T even3 = half * (f[6] + f[8]) - kW2 * (delta_rho + rho * (k45 * cu3 * cu3 - uu15));
  const T odd0 = half * (f[1] - f[3]) - k3W1 * rho * ux;
  const T odd1 = half * (f[2] - f[4]) - k3W1 * rho * uy;
  const T odd2 = half * (f[5] - f[7]) - k3W2 * rho * cu2;
  const T odd3 = half * (f[6] - f[8]) - k3W2 * rho * cu3;
  const T s_even0 = kW1 * (k9 * ux * force_x - k3 * uf);
  const T s_even1 = kW1 * (k9 * uy * force_y - k3 * uf);
  const T s_even2 = kW2 * (k9 * cu2 * cf2 - k3 * uf);
  const T s_even3 = kW2 * (k9 * cu3 * cf3 - k3 * uf);
  const T s_odd0 = k3W1 * force_x;
  const T s_odd1 = k3W1 * force_y;
  const T s_odd2 = k3W2 * cf2;
  const T s_odd3 = k3W2 * cf3;
  const T rest_neq = f[0] - kW0 * (delta_rho - rho * uu15);
  const T rest_source = -k3W0 * uf;

  T tau = T(p.tau);
  if constexpr (Smagorinsky) {
    // Pi = sum c c (f - feq): only the even parts carry it, twice per pair.
    const T pxx = T(2) * (even0 + even2 + even3);
    const T pyy = T(2) * (even1 + even2 + even3);
    const T pxy = T(2) * (even2 - even3);
    const T pi_norm = std::sqrt(pxx * pxx + pyy * pyy + T(2) * pxy * pxy);
    tau = half * (tau + std::sqrt(tau * tau + T(18.0 * std::sqrt(2.0)) * T(p.smagorinsky_c2) *
                                                  pi_norm * inv_rho));
  }

  const T omega_plus = T(1) / tau;
  T omega_minus = omega_plus;
  if constexpr (Op == CollisionKind::kTrt) {
    T tau_minus = half + T(p.trt_magic) / (tau - half);
    // Without Smagorinsky tau is fixed and the engine folds the bound into
    // trt_magic, so this hot loop stays as it was.
    if constexpr (Smagorinsky) tau_minus = std::min(tau_minus, T(p.trt_max_tau_minus));
    omega_minus = T(1) / tau_minus;
  }
  const T source_plus = T(1) - half * omega_plus;
  const T source_minus = T(1) - half * omega_minus;
  f[0] += -omega_plus * rest_neq + source_plus * rest_source;
  const T de0 = -omega_plus * even0 + source_plus * s_even0;
  const T de1 = -omega_plus * even1 + source_plus * s_even1;
  const T de2 = -omega_plus * even2 + source_plus * s_even2;
  const T de3 = -omega_plus * even3 + source_plus * s_even3;
  const T do0 = -omega_minus * odd0 + source_minus * s_odd0;
  const T do1 = -omega_minus * odd1 + source_minus * s_odd1;
  const T do2 = -omega_minus * odd2 + source_minus * s_odd2;
  const T do3 = -omega_minus * odd3 + source_minus * s_odd3;
  f[1] += de0 + do0;
  f[3] += de0 - do0;
  f[2] += de1 + do1;
  f[4] += de1 - do1;
  f[5] += de2 + do2;
  f[7] += de2 - do2;
  f[6] += de3 + do3;
  f[8] += de3 - do3;
  return {static_cast<double>(rho), static_cast<double>(ux), static_cast<double>(uy)};
}

}  // namespace cosim::fluid
