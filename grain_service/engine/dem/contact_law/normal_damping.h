// Damping sub-model: a linear dashpot on the gap rate, -c*d(delta)/dt, with
// c = 2*alpha*sqrt(m*k_n) for the reduced mass m of the contact (the mass of
// the disc against a wall or a fixed disc, which do not move under it), so
// that alpha is the damping ratio of the contact oscillator.
#pragma once

#include <cmath>

namespace cosim::grain::dem {

class ViscousNormalDamping {
 public:
  ViscousNormalDamping() = default;
  ViscousNormalDamping(double alpha, double k_n) : scale_(2.0 * alpha * std::sqrt(k_n)) {}

  // The dashpot constant c of a contact, from its reduced mass (kg/m); kept
  // per contact, as it changes only when the contact list does.
  double coefficient(double reduced_mass) const { return scale_ * std::sqrt(reduced_mass); }
  double force(double coefficient, double gap_rate) const { return coefficient * gap_rate; }

 private:
  double scale_ = 0;  // 2*alpha*sqrt(k_n)
};

}  // namespace cosim::grain::dem
