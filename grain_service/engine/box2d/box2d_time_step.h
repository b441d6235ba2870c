// Box2D's time-step rule, as a pure function: Box2D has no critical step (its
// solver is impulse-based), so the adapter's sub-step keeps a falling grain's
// move per sub-step small instead: a tenth of the mean radius at the free-fall
// speed sqrt(2 g H) of the column (H at least one mean radius). The scene
// adapter and the stability guard both call it.
#pragma once

#include <algorithm>
#include <cmath>

namespace cosim::grain::box2d {

// mean_radius and column_height in m, gravity in m/s^2; returns s.
inline double run_step(double mean_radius, double gravity, double column_height) {
  const double fall_speed = std::sqrt(2 * gravity * std::max(column_height, mean_radius));
  return 0.1 * mean_radius / fall_speed;
}

}  // namespace cosim::grain::box2d
