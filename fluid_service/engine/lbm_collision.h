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
//
// Both operators work on the four pairs (i, opposite i): the even part of
// the equilibrium and of the source needs one c.u per pair, and the odd part
// is 3 w (rho c.u) and 3 w (c.F). Computing the nine equilibria and sources
// direction by direction did the same arithmetic twice; the bulk kernel is
// bound by the work per cell as much as by memory (docs/models.md). BGK is
// the pair form with omega- = omega+.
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

  // Pairs k = (1,3), (2,4), (5,7), (6,8): c = (1,0), (0,1), (1,1), (-1,1).
  constexpr int kFirst[4] = {1, 2, 5, 6};
  constexpr int kSecond[4] = {3, 4, 7, 8};
  constexpr double kPairWeight[4] = {1.0 / 9, 1.0 / 9, 1.0 / 36, 1.0 / 36};
  const double cu[4] = {ux, uy, ux + uy, uy - ux};
  const double cf[4] = {force_x, force_y, force_x + force_y, force_y - force_x};
  double even_neq[4], odd_neq[4], s_even[4], s_odd[4];
  for (int k = 0; k < 4; ++k) {
    const double w = kPairWeight[k];
    const double fi = f[kFirst[k]], fo = f[kSecond[k]];
    even_neq[k] = 0.5 * (fi + fo) - w * (delta_rho + rho * (4.5 * cu[k] * cu[k] - uu15));
    odd_neq[k] = 0.5 * (fi - fo) - 3.0 * w * rho * cu[k];
    s_even[k] = w * (9.0 * cu[k] * cf[k] - 3.0 * uf);
    s_odd[k] = 3.0 * w * cf[k];
  }
  const double rest_neq = f[0] - kWeight[0] * (delta_rho - rho * uu15);
  const double rest_source = -3.0 * kWeight[0] * uf;

  double tau = p.tau;
  if constexpr (Smagorinsky) {
    // Pi = sum c c (f - feq): only the even parts carry it, twice per pair.
    const double pxx = 2.0 * (even_neq[0] + even_neq[2] + even_neq[3]);
    const double pyy = 2.0 * (even_neq[1] + even_neq[2] + even_neq[3]);
    const double pxy = 2.0 * (even_neq[2] - even_neq[3]);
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
  for (int k = 0; k < 4; ++k) {
    const double delta_even = -omega_plus * even_neq[k] + source_plus * s_even[k];
    const double delta_odd = -omega_minus * odd_neq[k] + source_minus * s_odd[k];
    f[kFirst[k]] += delta_even + delta_odd;
    f[kSecond[k]] += delta_even - delta_odd;
  }
  return {rho, ux, uy};
}

}  // namespace cosim::fluid
