#include "units.h"

#include <cmath>

namespace cosim {

double scene_gravity(const scene::Scene& scene) {
  return scene.domain().has_gravity() ? scene.domain().gravity() : 9.81;
}

double reference_time(const scene::Scene& scene) {
  const double g = scene_gravity(scene);
  const double h0 = scene.fluid().h0();
  if (h0 > 0 && g > 0) return std::sqrt(h0 / g);
  return 1.0;
}

double to_seconds(const scene::Time& time, const scene::Scene& scene) {
  if (time.has_seconds()) return time.seconds();
  if (time.has_t()) return time.t() * reference_time(scene);
  return 0.0;
}

int64_t to_steps(double seconds, double dt) {
  return std::llround(seconds / dt);
}

LatticeUnits derive_lattice_units(const scene::Scene& scene) {
  LatticeUnits u;
  const auto& fluid = scene.fluid();
  const auto& res = fluid.resolution();
  u.gravity = scene_gravity(scene);
  u.h0 = fluid.h0();
  u.rho_reference = fluid.density();

  const double reference_length = res.has_reference_length() ? res.reference_length() : fluid.h0();
  u.dx = reference_length / res.cells_per_reference();
  u.nx = static_cast<int>(std::lround(scene.domain().length() / u.dx));
  u.ny = static_cast<int>(std::lround(scene.domain().height() / u.dx));

  u.peak_velocity =
      res.has_peak_velocity() ? res.peak_velocity() : 2.0 * std::sqrt(u.gravity * fluid.h0());
  const double target_mach = res.has_mach() ? res.mach() : 0.1;
  const double cs = 1.0 / std::sqrt(3.0);
  // Mach = u_lattice/c_s with u_lattice = U*dt/dx.
  u.dt = target_mach * cs * u.dx / u.peak_velocity;
  u.mach = u.lattice_velocity(u.peak_velocity) / cs;

  u.nu_lattice = fluid.kinematic_viscosity() * u.dt / (u.dx * u.dx);
  u.tau = 3.0 * u.nu_lattice + 0.5;
  u.g_lattice = u.gravity * u.dt * u.dt / u.dx;
  u.hydrostatic_variation = 3.0 * u.g_lattice * u.cells(fluid.h0());
  return u;
}

}  // namespace cosim
