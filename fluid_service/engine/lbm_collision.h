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
#include "lbm_d2q9.h"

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
template <CollisionKind Op, bool Smagorinsky>
inline CellMoments collide(double (&f)[d2q9::kQ], const RelaxationParameters& p) {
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

  double feq[kQ];
  double source[kQ];
  for (int i = 0; i < kQ; ++i) {
    const double cu = kCx[i] * ux + kCy[i] * uy;
    const double cf = kCx[i] * force_x + kCy[i] * force_y;
    feq[i] = kWeight[i] * (delta_rho + rho * (3.0 * cu + 4.5 * cu * cu - uu15));
    source[i] = kWeight[i] * (3.0 * (cf - uf) + 9.0 * cu * cf);
  }

  double tau = p.tau;
  if constexpr (Smagorinsky) {
    double pxx = 0, pyy = 0, pxy = 0;
    for (int i = 1; i < kQ; ++i) {
      const double neq = f[i] - feq[i];
      pxx += kCx[i] * kCx[i] * neq;
      pyy += kCy[i] * kCy[i] * neq;
      pxy += kCx[i] * kCy[i] * neq;
    }
    const double pi_norm = std::sqrt(pxx * pxx + pyy * pyy + 2.0 * pxy * pxy);
    tau =
        0.5 *
        (tau + std::sqrt(tau * tau + 18.0 * std::sqrt(2.0) * p.smagorinsky_c2 * pi_norm * inv_rho));
  }

  if constexpr (Op == CollisionKind::kBgk) {
    const double omega = 1.0 / tau;
    const double source_factor = 1.0 - 0.5 * omega;
    for (int i = 0; i < kQ; ++i) f[i] += omega * (feq[i] - f[i]) + source_factor * source[i];
  } else {
    const double omega_plus = 1.0 / tau;
    double tau_minus = 0.5 + p.trt_magic / (tau - 0.5);
    // Without Smagorinsky tau is fixed and the engine folds the bound into
    // trt_magic, so this hot loop stays as it was.
    if constexpr (Smagorinsky) tau_minus = std::min(tau_minus, p.trt_max_tau_minus);
    const double omega_minus = 1.0 / tau_minus;
    const double source_plus = 1.0 - 0.5 * omega_plus;
    const double source_minus = 1.0 - 0.5 * omega_minus;
    f[0] += omega_plus * (feq[0] - f[0]) + source_plus * source[0];
    // Pairs (i, opposite i) with i in {1, 2, 5, 6}.
    constexpr int kFirst[4] = {1, 2, 5, 6};
    for (int k = 0; k < 4; ++k) {
      const int i = kFirst[k];
      const int o = kOpposite[i];
      const double even = 0.5 * (f[i] + f[o]) - 0.5 * (feq[i] + feq[o]);
      const double odd = 0.5 * (f[i] - f[o]) - 0.5 * (feq[i] - feq[o]);
      const double s_even = 0.5 * (source[i] + source[o]);
      const double s_odd = 0.5 * (source[i] - source[o]);
      const double delta_even = -omega_plus * even + source_plus * s_even;
      const double delta_odd = -omega_minus * odd + source_minus * s_odd;
      f[i] += delta_even + delta_odd;
      f[o] += delta_even - delta_odd;
    }
  }
  return {rho, ux, uy};
}

}  // namespace cosim::fluid
