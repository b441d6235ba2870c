// From the DEM's contact parameters to LAMMPS's pair_style granular keywords:
// pure functions, so that the tests and the docs check one rule.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "grain_engine.h"
#include "lammps_damping.h"

namespace cosim::grain::lammps {

// LAMMPS's tangential dashpot is x_gamma_t times the normal one; the DEM's
// is beta. Mapped for a contact of effective mass m_eff (the mean pair, or a
// mean disc against a wall).
inline double tangential_damping_ratio(const ContactParameters& c, double m_eff) {
  if (c.beta == 0.0) return 0.0;
  const double eta_n = 2.0 * c.alpha * std::sqrt(m_eff * c.k_n);
  if (!(eta_n > 0)) {
    throw std::invalid_argument(
        "lammps: contact.beta > 0 with contact.alpha = 0 cannot be mapped (LAMMPS scales the "
        "tangential dashpot with the normal one)");
  }
  return c.beta / eta_n;
}

// Rolling spring of "rolling sds", force per displacement: LAMMPS's rolling
// torque is R*k_roll*(R*theta), so the EPSD k_r = 2.25*k_n*mu_r^2*R^2 is
// k_roll = 2.25*k_n*mu_r^2 for every R. The constant model has no spring: a
// stiff one (k_n) with the same cap stands for it.
inline double rolling_stiffness(const ContactParameters& c) {
  if (c.rolling_model == RollingModel::kEpsd) return 2.25 * c.k_n * c.mu_r * c.mu_r;
  return c.k_n;
}

// Rolling dashpot of "rolling sds" (force per velocity): the EPSD dashpot
// 2*eta_r*sqrt(I_r*k_r), as a torque per spin, is gamma_roll*R^2; mapped for
// the mean disc pair (I_r = I/2, R = r/2). The constant model: none.
inline double rolling_damping(const ContactParameters& c, double mean_mass, double mean_radius) {
  if (c.rolling_model != RollingModel::kEpsd || mean_radius <= 0) return 0.0;
  const double rolling_radius = 0.5 * mean_radius;
  const double k_r = rolling_stiffness(c) * rolling_radius * rolling_radius;
  const double inertia = 0.5 * (0.5 * mean_mass * mean_radius * mean_radius);
  return 2.0 * c.rolling_damping * std::sqrt(inertia * k_r) / (rolling_radius * rolling_radius);
}

}  // namespace cosim::grain::lammps
