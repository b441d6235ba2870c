// The DEM's time-step rules, as pure functions of plain numbers: the engine,
// the scene adapter and the stability guard all call these, so that the step
// a scene is judged by is the step it runs with.
#pragma once

#include <cmath>

namespace cosim::grain::dem {

// The linear spring-dashpot's critical step 2/omega*(sqrt(1 + alpha^2) - alpha),
// omega = sqrt(k/m), for a stiffness k (N/m per m), a reduced mass m (kg/m)
// and a normal damping ratio alpha.
inline double spring_dashpot_critical_step(double stiffness, double reduced_mass, double alpha) {
  const double omega = std::sqrt(stiffness / reduced_mass);
  return 2.0 / omega * (std::sqrt(1.0 + alpha * alpha) - alpha);
}

}  // namespace cosim::grain::dem
