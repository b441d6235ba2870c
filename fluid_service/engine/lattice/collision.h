// Collision operators with Guo forcing, for one cell, in double.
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
// Returns the density and the Guo velocity.
//
// Both operators work on the four pairs (i, opposite i): the even part of
// the equilibrium and of the source needs one c.u per pair, and the odd part
// is 3 w (rho c.u) and 3 w (c.F), so the pair form does not compute the
// shared part twice (docs/fluid-kernel-speed.md has the measurement). BGK is
// the pair form with omega- = omega+.
// Always inlined: called out of line, the bulk kernel's loop cannot be
// vectorised, and GCC judges the Smagorinsky variant too large to inline.
template <CollisionKind Op, bool Smagorinsky>
[[gnu::always_inline]] inline CellMoments collide(double (&f)[d2q9::kQ],
                                                  const RelaxationParameters& p) {
  using namespace d2q9;
  const double delta_rho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
  const double rho = 1.0 + delta_rho;
  const double jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
  const double jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
  const double force_x = rho * p.ax;
  const double force_y = rho * p.ay;
  const double inv_rho = 1.0 / rho;
  const double ux = (jx + 0.5 * force_x) * inv_rho;
  const double uy = (jy + 0.5 * force_y) * inv_rho;
  const double uu15 = 1.5 * (ux * ux + uy * uy);
  const double uf = ux * force_x + uy * force_y;

  // Pairs (1,3), (2,4), (5,7), (6,8), with c = (1,0), (0,1), (1,1), (-1,1).
  // Written out pair by pair in scalars: as a loop over index tables, the
  // single-cell (interface) collision was vectorised across the four pairs
  // with gathers and scatters and ran four times slower.
  const double cu2 = ux + uy, cu3 = uy - ux;
  const double cf2 = force_x + force_y, cf3 = force_y - force_x;
  constexpr double kW1 = 1.0 / 9, kW2 = 1.0 / 36;
  const double even0 = 0.5 * (f[1] + f[3]) - kW1 * (delta_rho + rho * (4.5 * ux * ux - uu15));
  const double even1 = 0.5 * (f[2] + f[4]) - kW1 * (delta_rho + rho * (4.5 * uy * uy - uu15));
  const double even2 = 0.5 * (f[5] + f[7]) - kW2 * (delta_rho + rho * (4.5 * cu2 * cu2 - uu15));
  const double even3 = 0.5 * (f[6] + f[8]) - kW2 * (delta_rho + rho * (4.5 * cu3 * cu3 - uu15));
  const double odd0 = 0.5 * (f[1] - f[3]) - 3.0 * kW1 * rho * ux;
  const double odd1 = 0.5 * (f[2] - f[4]) - 3.0 * kW1 * rho * uy;
  const double odd2 = 0.5 * (f[5] - f[7]) - 3.0 * kW2 * rho * cu2;
  const double odd3 = 0.5 * (f[6] - f[8]) - 3.0 * kW2 * rho * cu3;
  const double s_even0 = kW1 * (9.0 * ux * force_x - 3.0 * uf);
  const double s_even1 = kW1 * (9.0 * uy * force_y - 3.0 * uf);
  const double s_even2 = kW2 * (9.0 * cu2 * cf2 - 3.0 * uf);
  const double s_even3 = kW2 * (9.0 * cu3 * cf3 - 3.0 * uf);
  const double s_odd0 = 3.0 * kW1 * force_x;
  const double s_odd1 = 3.0 * kW1 * force_y;
  const double s_odd2 = 3.0 * kW2 * cf2;
  const double s_odd3 = 3.0 * kW2 * cf3;
  const double rest_neq = f[0] - kWeight[0] * (delta_rho - rho * uu15);
  const double rest_source = -3.0 * kWeight[0] * uf;

  double tau = p.tau;
  if constexpr (Smagorinsky) {
    // Pi = sum c c (f - feq): only the even parts carry it, twice per pair.
    const double pxx = 2.0 * (even0 + even2 + even3);
    const double pyy = 2.0 * (even1 + even2 + even3);
    const double pxy = 2.0 * (even2 - even3);
    const double pi_norm = std::sqrt(pxx * pxx + pyy * pyy + 2.0 * pxy * pxy);
    tau =
        0.5 *
        (tau + std::sqrt(tau * tau + 18.0 * std::sqrt(2.0) * p.smagorinsky_c2 * pi_norm * inv_rho));
  }

  const double omega_plus = 1.0 / tau;
  double omega_minus = omega_plus;
  if constexpr (Op == CollisionKind::kTrt) {
    double tau_minus = 0.5 + p.trt_magic / (tau - 0.5);
    // Without Smagorinsky tau is fixed and the engine folds the bound into
    // trt_magic, so this hot loop stays as it was.
    if constexpr (Smagorinsky) tau_minus = std::min(tau_minus, p.trt_max_tau_minus);
    omega_minus = 1.0 / tau_minus;
  }
  const double source_plus = 1.0 - 0.5 * omega_plus;
  const double source_minus = 1.0 - 0.5 * omega_minus;
  f[0] += -omega_plus * rest_neq + source_plus * rest_source;
  const double de0 = -omega_plus * even0 + source_plus * s_even0;
  const double de1 = -omega_plus * even1 + source_plus * s_even1;
  const double de2 = -omega_plus * even2 + source_plus * s_even2;
  const double de3 = -omega_plus * even3 + source_plus * s_even3;
  const double do0 = -omega_minus * odd0 + source_minus * s_odd0;
  const double do1 = -omega_minus * odd1 + source_minus * s_odd1;
  const double do2 = -omega_minus * odd2 + source_minus * s_odd2;
  const double do3 = -omega_minus * odd3 + source_minus * s_odd3;
  f[1] += de0 + do0;
  f[3] += de0 - do0;
  f[2] += de1 + do1;
  f[4] += de1 - do1;
  f[5] += de2 + do2;
  f[7] += de2 - do2;
  f[6] += de3 + do3;
  f[8] += de3 - do3;
  return {rho, ux, uy};
}

}  // namespace cosim::fluid
