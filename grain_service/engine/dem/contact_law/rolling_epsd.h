// Rolling sub-model, elastic-plastic spring-dashpot (Ai, Chen, Rotter & Ooi
// 2011, model C): a rolling spring M_k -= k_r*omega_rel*h, k_r =
// 2.25*k_n*mu_r^2*R^2, capped at mu_r*R*N, plus a dashpot
// -2*eta_r*sqrt(I_r*k_r)*omega_rel while the spring is below the cap. M_k is
// per-contact history.
#pragma once

#include <cmath>

namespace cosim::grain::dem {

class EpsdRollingResistance {
 public:
  EpsdRollingResistance() = default;
  EpsdRollingResistance(double k_n, double mu_r, double eta_r)
      : spring_per_radius2_(2.25 * k_n * mu_r * mu_r), eta_r_(eta_r) {}

  // limit: mu_r*R*max(N, 0); radius: R; inverse_inertia: 1/I_r. Returns the
  // torque on the first body and updates the spring torque M_k.
  double torque(double limit, double radius, double omega_rel, double inverse_inertia, double h,
                double& spring_torque) const {
    const double k_r = spring_per_radius2_ * radius * radius;
    spring_torque -= k_r * omega_rel * h;
    if (std::abs(spring_torque) >= limit) {
      spring_torque = std::copysign(limit, spring_torque);
      return spring_torque;
    }
    const double damping =
        inverse_inertia > 0 ? 2.0 * eta_r_ * std::sqrt(k_r / inverse_inertia) : 0.0;
    return spring_torque - damping * omega_rel;
  }

 private:
  double spring_per_radius2_ = 0;  // k_r / R^2
  double eta_r_ = 0;
};

}  // namespace cosim::grain::dem
