// The DEM's time-step rules, as pure functions of plain numbers: the engine,
// the scene adapter and the stability guard all call these, so that the step
// a scene is judged by is the step it runs with.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cosim::grain::dem {

// The linear spring-dashpot's critical step 2/omega*(sqrt(1 + alpha^2) - alpha),
// omega = sqrt(k/m), for a stiffness k (N/m per m), a reduced mass m (kg/m)
// and a normal damping ratio alpha.
inline double spring_dashpot_critical_step(double stiffness, double reduced_mass, double alpha) {
  const double omega = std::sqrt(stiffness / reduced_mass);
  return 2.0 / omega * (std::sqrt(1.0 + alpha * alpha) - alpha);
}

// What the critical step depends on.
struct CriticalStepInputs {
  double k_n = 0, k_t = 0, alpha = 0;  // contact law
  double mu_r = 0;                     // rolling resistance
  bool epsd_rolling = false;           // the EPSD rolling model (a rolling spring)
  bool lock_rotation = false;
  double lightest_mass = 0;  // kg/m, of the lightest disc
  std::size_t discs = 0;
};

// Critical step of the stiffest contact, s (0 without discs). The lightest
// pair of discs has the smallest reduced mass (m_min/2); a lone disc against a
// wall has m_min. A tangential spring acts on a smaller effective mass when
// the discs can roll (1/m_t = 1/m + r^2/I = 3/m for a disc), so it is as stiff
// as 3*k_t. The EPSD rolling spring: k_r/I_r <= 4.5*mu_r^2*k_n*(1/m_i + 1/m_j)
// <= 9*mu_r^2*k_n/m_min (R <= min(r_i, r_j), I = m r^2/2), which is a
// stiffness 4.5*mu_r^2*k_n on the reduced mass m_min/2.
inline double critical_time_step(const CriticalStepInputs& in) {
  if (in.discs == 0) return 0.0;
  const double reduced = in.discs >= 2 ? 0.5 * in.lightest_mass : in.lightest_mass;
  const double tangential = in.k_t * (in.lock_rotation ? 1.0 : 3.0);
  double stiffness = std::max(in.k_n, tangential);
  if (in.epsd_rolling && !in.lock_rotation) {
    stiffness = std::max(stiffness, 4.5 * in.mu_r * in.mu_r * in.k_n);
  }
  return spring_dashpot_critical_step(stiffness, reduced, in.alpha);
}

// True when a sub-step h (s) is within max_dt_fraction of the critical step,
// the largest the engine accepts.
inline bool step_allowed(double h, double critical, double max_dt_fraction) {
  return !(critical > 0 && h > max_dt_fraction * critical);
}

// The sub-step a run uses: just under the largest allowed, so that rounding
// dt/substeps never crosses it.
inline double run_step(double critical, double max_dt_fraction) {
  return (1 - 1e-9) * max_dt_fraction * critical;
}

}  // namespace cosim::grain::dem
