// Fixed cylinder in a channel: the Schaefer & Turek
// (1996) 2D-1 benchmark. Channel 2.2 x 0.41 m, cylinder of diameter
// D = 0.1 m centred at (0.2, 0.2), parabolic inflow of peak 0.3 m/s
// (mean U = 0.2 m/s), nu = 1e-3 m^2/s: Re = U D / nu = 20, steady. Drag
// coefficient C_D = 2 F_x / (rho U^2 D) = 5.5795 (reference interval
// 5.57 to 5.59 in the paper; 5.57953523 by Nabh 1998 on fine grids).
//
// The lattice: D cells per diameter (20: dx = 0.005 m, 440 x 82 cells),
// peak inflow 0.075 cells per step, tau from Re. The grain is held fixed, so
// the test exercises the grain-cell boundary and its momentum exchange with
// both closures.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "free_surface_lbm.h"

namespace cosim::fluid::cylinder_test {

inline constexpr double kReferenceDrag = 5.5795;  // Schaefer & Turek (1996), case 2D-1

// Steps scale with the resolution: about 45 passages of the cylinder at the
// mean speed (the inflow starts uniform and the channel profile takes that
// long to settle: at 20 cells per diameter C_D is +3.9% after 3000 steps,
// +2.2% after 5000, +1.0% after 9000).
inline double drag_coefficient(GrainBoundaryScheme scheme, int cells_per_diameter) {
  const double dx = 0.1 / cells_per_diameter;
  const double u_peak = 0.075;
  const double u_mean = 2.0 / 3.0 * u_peak;
  const double diameter = cells_per_diameter;
  const double nu = u_mean * diameter / 20.0;  // Re = 20
  LbmConfig config;
  config.nx = static_cast<int>(std::lround(2.2 / dx));
  config.ny = static_cast<int>(std::lround(0.41 / dx));
  config.tau = 3.0 * nu + 0.5;
  config.collision = CollisionKind::kTrt;
  config.trt_magic = 3.0 / 16.0;  // walls exactly half-way, whatever tau
  config.left = BoundaryKind::kVelocityInlet;
  config.inlet_velocity = u_peak;
  config.inlet_parabolic = true;
  config.right = BoundaryKind::kPressureOutlet;
  config.bottom = config.top = BoundaryKind::kNoSlip;
  config.grain_boundary = scheme;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, u_mean, 0.0);
  GrainDisc cylinder;
  cylinder.x = 0.2 / dx;
  cylinder.y = 0.2 / dx;
  cylinder.radius = 0.5 * diameter;
  engine->set_grains({cylinder}, true);
  const int steps = 450 * cells_per_diameter, averaged = 25 * cells_per_diameter;
  double fx = 0;
  for (int s = 0; s < steps; ++s) {
    engine->step();
    if (s >= steps - averaged) fx += engine->grain_loads()[0].fx / averaged;
  }
  EXPECT_TRUE(engine->finite());
  const double cd = 2.0 * fx / (u_mean * u_mean * diameter);
  std::printf(
      "%s bounce-back, %d cells per D: %dx%d, tau %.4f, C_D = %.4f (%+.2f%% against %.4f)\n",
      scheme == GrainBoundaryScheme::kSimpleBounceBack ? "simple" : "interpolated",
      cells_per_diameter, config.nx, config.ny, config.tau, cd, 100 * (cd / kReferenceDrag - 1),
      kReferenceDrag);
  return cd;
}

}  // namespace cosim::fluid::cylinder_test
