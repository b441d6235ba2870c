// A DEM wall: a segment with a prescribed velocity (seen by the contact
// damping and friction), the force the discs exert on it, and how far it has
// moved since the neighbour list was built.
#pragma once

#include "grain_engine.h"

namespace cosim::grain::dem {

struct Wall {
  WallSegment segment;
  double vx = 0, vy = 0;            // m/s
  double force_x = 0, force_y = 0;  // N/m, from the discs, at the last step
  bool active = true;               // false once removed
  double moved_since_build = 0;     // m
};

}  // namespace cosim::grain::dem
