// The DEM contact law, composed from its sub-models as one value that every
// contact kind calls (disc-disc, disc-wall, disc-fixed disc: a wall or a fixed
// disc is a partner of infinite mass and prescribed velocity). For a gap delta
// (negative in contact), its rate, the sliding velocity v_t and the
// per-contact history:
//   N = -k_n*delta - c*d(delta)/dt     normal spring + viscous damping
//       (optionally N >= 0)
//   T = -min(beta*|v_t|, mu*N) along v_t    k_t = 0
//   T = Coulomb-capped -k_t*xi - beta*v_t   k_t > 0 (Cundall-Strack)
//   M = rolling resistance, constant or EPSD (mu_r > 0 and rotation free)
// All inline: the force loops call it per contact.
#pragma once

#include <algorithm>

#include "grain_engine.h"
#include "normal_damping.h"
#include "normal_spring.h"
#include "rolling_constant.h"
#include "rolling_epsd.h"
#include "tangential_spring_coulomb.h"
#include "tangential_viscous_coulomb.h"

namespace cosim::grain::dem {

class ContactLaw {
 public:
  ContactLaw() = default;
  ContactLaw(const ContactParameters& c, bool lock_rotation)
      : spring_{c.k_n},
        damping_(c.alpha, c.k_n),
        viscous_{c.beta},
        tangential_spring_{c.k_t, c.beta},
        has_tangential_spring_(c.k_t > 0),
        clamp_normal_(c.clamp_normal),
        epsd_(c.k_n, c.mu_r, c.rolling_damping),
        mu_r_(c.mu_r),
        rolling_(c.mu_r > 0 && !lock_rotation),
        epsd_rolling_(c.rolling_model == RollingModel::kEpsd) {}

  const ViscousNormalDamping& damping() const { return damping_; }
  bool has_rolling_resistance() const { return rolling_; }

  // Normal and tangential force of a contact. dashpot: its damping constant
  // (damping().coefficient), mu: its Coulomb coefficient, h: the sub-step (0
  // for the forces at the start), xi: its tangential spring elongation.
  void forces(double gap, double gap_rate, double v_t, double dashpot, double mu, double h,
              double& xi, double& normal, double& tangential) const {
    normal = spring_.force(gap) - damping_.force(dashpot, gap_rate);
    if (clamp_normal_ && normal < 0) normal = 0;
    const double cap = mu * std::max(normal, 0.0);
    if (has_tangential_spring_) {
      tangential = tangential_spring_.force(v_t, cap, h, xi);
    } else {
      tangential = viscous_.force(v_t, cap);
    }
  }

  // Rolling-resistance torque on the first body of a contact (the second, if
  // it rotates, gets the opposite), from the normal force, the rolling radius
  // R, the relative rolling velocity, 1/I_r and the EPSD spring torque.
  double rolling_torque(double normal, double radius, double omega_rel, double inverse_inertia,
                        double h, double& spring_torque) const {
    const double limit = mu_r_ * radius * std::max(normal, 0.0);
    if (epsd_rolling_) {
      return epsd_.torque(limit, radius, omega_rel, inverse_inertia, h, spring_torque);
    }
    return ConstantRollingResistance::torque(limit, omega_rel, inverse_inertia, h);
  }

 private:
  LinearNormalSpring spring_;
  ViscousNormalDamping damping_;
  ViscousCoulombTangential viscous_;
  SpringCoulombTangential tangential_spring_;
  bool has_tangential_spring_ = false;
  bool clamp_normal_ = false;
  EpsdRollingResistance epsd_;
  double mu_r_ = 0;
  bool rolling_ = false;
  bool epsd_rolling_ = false;
};

}  // namespace cosim::grain::dem
