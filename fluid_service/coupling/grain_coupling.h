// The grain-fluid coupling on the fluid side, in one place: grains in SI to
// the lattice's discs (the hydraulic radius applied), and the engine's
// lattice loads back to SI, with the buoyancy the reduced discs miss and the
// optional average over two steps. The engine computes the momentum exchange
// on the discs it is given; everything between it and the grains' SI world
// happens here.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "free_surface_lbm.h"
#include "io/state_bytes.h"
#include "units.h"

namespace cosim::fluid {

// A grain as the fluid sees it, SI: centre, velocity, angular velocity
// (counter-clockwise) and its true radius (the coupling applies kappa).
struct SolidBody {
  double x = 0, y = 0, vx = 0, vy = 0, omega = 0, radius = 0;
};

// What the fluid does to a grain: force, N/m, and torque, N (N m per m).
struct BodyLoad {
  double fx = 0, fy = 0, torque = 0;
};

// How the fluid couples to grains (scene `coupling`, resolved by the caller).
struct GrainCoupling {
  // kappa (hydraulic_radius.h): the fluid sees discs of radius kappa*r.
  double hydraulic_radius_factor = 1;
  // Adds rho_f g pi r^2 (1 - kappa^2) upwards, times the submerged fraction
  // of the disc, so that a grain's submerged weight is right with kappa < 1.
  bool buoyancy_correction = true;
  // Loads averaged over this step and the previous one instead of this step's.
  bool average_two_steps = false;
};

// Fraction of a disc's area below a horizontal surface at height `surface`
// (lengths in any one unit).
inline double submerged_fraction(double centre_y, double radius, double surface) {
  const double depth = std::clamp(surface - (centre_y - radius), 0.0, 2.0 * radius);
  const double s = radius - depth;  // signed distance from the centre to the surface chord
  const double segment = radius * radius * std::acos(std::clamp(s / radius, -1.0, 1.0)) -
                         s * std::sqrt(std::max(0.0, radius * radius - s * s));
  return segment / (M_PI * radius * radius);
}

// The upward force per unit length, N/m, that the pressure field misses on a
// grain of true radius r seen at kappa*r: rho_f g pi r^2 (1 - kappa^2) times
// the submerged fraction of the true disc under the surface (SI throughout).
inline double missing_buoyancy(double rho_fluid, double gravity, double kappa, double centre_y,
                               double radius, double surface) {
  return rho_fluid * gravity * M_PI * radius * radius * (1.0 - kappa * kappa) *
         submerged_fraction(centre_y, radius, surface);
}

// The mean of two loads, component by component.
inline BodyLoad average_loads(const BodyLoad& a, const BodyLoad& b) {
  return {0.5 * (a.fx + b.fx), 0.5 * (a.fy + b.fy), 0.5 * (a.torque + b.torque)};
}

// The grains of one fluid: their SI states, their lattice discs and the SI
// loads the fluid puts on them.
class FluidGrainCoupling {
 public:
  void configure(const GrainCoupling& coupling) { coupling_ = coupling; }
  const GrainCoupling& settings() const { return coupling_; }

  // Takes the grains' new states and makes their lattice discs (discs()).
  // Returns true at the first call (the placement), when the loads start at
  // zero; later calls must keep the grain count (std::invalid_argument).
  bool move(const std::vector<SolidBody>& bodies, const LatticeUnits& units);

  // After a step of `engine`: its lattice loads to SI, plus the missing
  // buoyancy when kappa < 1 and the correction is on, averaged with the
  // previous step's from the engine's second step on if asked.
  void collect_loads(const LbmEngine& engine, const LatticeUnits& units);

  bool placed() const { return placed_; }
  size_t count() const { return bodies_.size(); }
  const std::vector<GrainDisc>& discs() const { return discs_; }
  const std::vector<BodyLoad>& loads() const { return loads_; }

  // Checkpoints: placement flag, states, discs, loads and the raw loads the
  // next average needs, in that order.
  void save(io::StateWriter& out) const;
  void restore(io::StateReader& in);

 private:
  GrainCoupling coupling_;
  bool placed_ = false;
  std::vector<SolidBody> bodies_;
  std::vector<GrainDisc> discs_;
  std::vector<BodyLoad> loads_, previous_raw_;
  // Surface heights of this step's columns (NaN: not yet scanned): grains
  // share columns, and each scan walks a whole column of the lattice.
  std::vector<double> column_surface_;
};

}  // namespace cosim::fluid
