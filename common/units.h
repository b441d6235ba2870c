// Physical-to-lattice conversion, in one place.
//
// Lattice units: dx = dt = 1, c_s^2 = 1/3, nu = (tau - 1/2)/3. The cell size
// follows from the resolution, the time step from a target Mach number on
// the expected peak speed, and tau from the physical viscosity.
#pragma once

#include <cstdint>

#include "scene.pb.h"

namespace cosim {

struct LatticeUnits {
  double dx = 0;             // m per cell
  double dt = 0;             // s per step
  double rho_reference = 0;  // kg/m^3 per unit lattice density
  int nx = 0, ny = 0;        // lattice size, cells

  double tau = 0;                    // relaxation time from the physical viscosity
  double nu_lattice = 0;             // (tau - 1/2)/3
  double g_lattice = 0;              // lattice gravity magnitude (points -y)
  double peak_velocity = 0;          // m/s, expected
  double mach = 0;                   // peak lattice speed over c_s
  double hydrostatic_variation = 0;  // 3*g*h in lattice units over h0

  double gravity = 0;  // m/s^2
  double h0 = 0;       // m

  double cells(double metres) const { return metres / dx; }
  double metres(double cells) const { return cells * dx; }
  double lattice_velocity(double metres_per_second) const { return metres_per_second * dt / dx; }
  double physical_velocity(double lattice) const { return lattice * dx / dt; }
  // 2D: per unit length out of plane. A lattice cell holds rho*dx^2 kg/m.
  double physical_mass(double lattice) const { return lattice * rho_reference * dx * dx; }
  double physical_force(double lattice) const {
    return lattice * rho_reference * dx * dx * dx / (dt * dt);
  }
  double physical_torque(double lattice) const { return physical_force(lattice) * dx; }
  double lattice_force(double newtons_per_metre) const {
    return newtons_per_metre / physical_force(1.0);
  }
};

// The reference time sqrt(h0/g) that makes T = t*sqrt(g/h0); 1 s when h0 is unset.
double reference_time(const scene::Scene& scene);
double scene_gravity(const scene::Scene& scene);

// A scene Time in seconds.
double to_seconds(const scene::Time& time, const scene::Scene& scene);
// Steps for a duration, rounded to the nearest integer step (time is never
// accumulated: t = step*dt).
int64_t to_steps(double seconds, double dt);

// Derives the lattice of an LBM scene. Requires a validated scene with a fluid.
LatticeUnits derive_lattice_units(const scene::Scene& scene);

}  // namespace cosim
