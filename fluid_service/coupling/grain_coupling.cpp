#include "grain_coupling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cosim::fluid {

bool FluidGrainCoupling::move(const std::vector<SolidBody>& bodies, const LatticeUnits& units) {
  const bool initial = !placed_;
  if (!initial && bodies.size() != bodies_.size()) {
    throw std::invalid_argument("the fluid was given " + std::to_string(bodies.size()) +
                                " grains, after " + std::to_string(bodies_.size()));
  }
  bodies_ = bodies;
  discs_.resize(bodies.size());
  const double inv_dx = 1.0 / units.dx;
  const double velocity = units.dt / units.dx;  // m/s to cells per step
  for (size_t k = 0; k < bodies.size(); ++k) {
    const SolidBody& b = bodies[k];
    GrainDisc& d = discs_[k];
    d.x = b.x * inv_dx;
    d.y = b.y * inv_dx;
    d.vx = b.vx * velocity;
    d.vy = b.vy * velocity;
    d.omega = b.omega * units.dt;
    d.radius = coupling_.hydraulic_radius_factor * b.radius * inv_dx;
  }
  if (initial) {
    placed_ = true;
    loads_.assign(bodies.size(), BodyLoad{});
    previous_raw_.assign(bodies.size(), BodyLoad{});
  }
  return initial;
}

void FluidGrainCoupling::collect_loads(const LbmEngine& engine, const LatticeUnits& units) {
  const auto& lattice = engine.grain_loads();
  const double force_scale =
      units.rho_reference * units.dx * units.dx * units.dx / (units.dt * units.dt);
  const double torque_scale = force_scale * units.dx;
  const double kappa = coupling_.hydraulic_radius_factor;
  if (coupling_.buoyancy_correction && kappa < 1) {
    column_surface_.assign(static_cast<size_t>(std::max(units.nx, 1)),
                           std::numeric_limits<double>::quiet_NaN());
  }
  for (size_t k = 0; k < bodies_.size(); ++k) {
    BodyLoad raw{lattice[k].fx * force_scale, lattice[k].fy * force_scale,
                 lattice[k].torque * torque_scale};
    if (coupling_.buoyancy_correction && kappa < 1) {
      const SolidBody& b = bodies_[k];
      const int column = static_cast<int>(std::floor(b.x / units.dx));
      double surface = std::numeric_limits<double>::quiet_NaN();
      const bool cached = column >= 0 && column < static_cast<int>(column_surface_.size());
      if (cached) surface = column_surface_[static_cast<size_t>(column)];
      if (std::isnan(surface)) surface = units.metres(engine.surface_height(column));
      if (cached) column_surface_[static_cast<size_t>(column)] = surface;
      raw.fy += missing_buoyancy(units.rho_reference, units.gravity, kappa, b.y, b.radius, surface);
    }
    if (coupling_.average_two_steps && engine.step_count() > 1) {
      loads_[k] = average_loads(raw, previous_raw_[k]);
    } else {
      loads_[k] = raw;
    }
    previous_raw_[k] = raw;
  }
}

void FluidGrainCoupling::save(io::StateWriter& out) const {
  out.put(placed_);
  out.put(bodies_);
  out.put(discs_);
  out.put(loads_);
  out.put(previous_raw_);
}

void FluidGrainCoupling::restore(io::StateReader& in) {
  in.get(placed_);
  in.get(bodies_);
  in.get(discs_);
  in.get(loads_);
  in.get(previous_raw_);
}

}  // namespace cosim::fluid
