// The Box2D 2.4 adapter behind GrainEngine.
//
// Box2D is an impulse-based rigid-body solver in single precision, tuned for
// bodies of 0.1 to 10 units. The adapter scales lengths so that
// config.box2d_reference_radius becomes 0.5 units (time stays in seconds, so
// velocities scale like lengths) and masses so that a reference disc weighs 1.
//
// What maps from the scene's contact:
//   - friction = mu between discs and mu_wall against walls (set per contact
//     when it begins, so Box2D's sqrt mixing rule does not apply);
//   - restitution = exp(-pi*alpha/sqrt(1 - alpha^2)), the coefficient the
//     linear spring-dashpot gives without clamping.
// What does not map: there is no spring-dashpot, so k_n, clamp_normal, beta
// and k_t have no counterpart, and no critical step exists (critical_time_step
// returns 0). Restitution applies only above Box2D's threshold of 1 unit/s
// (b2_velocityThreshold; 2 mm/s for 1 mm grains): slower impacts are fully
// inelastic. Contacts keep a slop of 0.005 units (b2_linearSlop) of overlap,
// and motion is capped at 2 units per sub-step (b2_maxTranslation).
//
// Rolling resistance (mu_r > 0) has no Box2D counterpart; the adapter applies
// the constant model as an external torque before each sub-step: for every
// touching contact, M = -mu_r*R*N*sign(omega_A - omega_B) on A and -M on B,
// R = r_A*r_B/(r_A + r_B) (the disc's r against a wall). It differs from the
// DEM's in that N is the previous sub-step's normal impulse over its length
// (Box2D solves the contact after the torque is applied, so the torque lags
// by one sub-step), the torque enters the velocity solver, whose friction
// constraint then shares it between spin and translation, the same
// eight-sub-step cap regularises it near omega_rel = 0, and it is in single
// precision. The EPSD model is not available: a scene asking for it gets
// the constant model in Box2D.
// Fixed discs (a rough bed) are circles on one static body, with mu.
// Sleeping is off; stepping is deterministic for identical inputs on one
// build. save_state/restore_state keep positions, angles, velocities and the
// external loads in float, but not the warm-starting contact cache, so a
// restored run continues close to, not bit-identical with, the original.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "grain_engine.h"

class b2World;
class b2Body;

namespace cosim::grain {

class Box2dEngine final : public GrainEngine {
 public:
  explicit Box2dEngine(const GrainEngineConfig& config);
  ~Box2dEngine() override;

  std::string name() const override { return "box2d"; }
  int add_disc(const Disc& disc) override;
  int add_wall(const WallSegment& wall) override;
  void remove_wall(int wall_id) override;
  int add_fixed_disc(double x, double y, double radius) override;
  std::size_t fixed_disc_count() const override { return fixed_count_; }
  std::size_t body_count() const override { return bodies_.size(); }
  void set_external_load(int body_id, double fx, double fy, double torque) override;
  void advance(double dt, int substeps) override;
  void read_states(BodyStates& states) const override;
  std::vector<double> contact_force_magnitudes() const override;
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;
  double critical_time_step() const override { return 0.0; }

  double length_scale() const { return length_scale_; }  // Box2D units per metre
  double restitution() const { return restitution_; }

 private:
  class ContactSetup;

  GrainEngineConfig config_;
  double length_scale_ = 1;  // units per metre
  double mass_scale_ = 0;    // Box2D mass per kg/m, fixed by the first disc
  double restitution_ = 0;
  std::unique_ptr<b2World> world_;
  std::unique_ptr<ContactSetup> contact_setup_;
  std::vector<b2Body*> bodies_;
  std::vector<double> radius_;
  std::vector<b2Body*> walls_;  // nullptr once removed
  std::vector<double> ext_fx_, ext_fy_, ext_torque_;
  double last_substep_ = 0;       // s, for the contact forces
  b2Body* fixed_body_ = nullptr;  // holds the fixed discs
  std::size_t fixed_count_ = 0;
  void apply_rolling_resistance(double h);
};

}  // namespace cosim::grain
