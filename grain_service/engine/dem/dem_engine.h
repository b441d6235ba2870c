// The custom discrete-element engine (paper section 2.2): discs in 2D,
// walls (segments with a prescribed velocity) and fixed discs (a rough bed).
//
// Every contact kind calls one contact law (contact_law/contact_law.h: normal
// spring and damping, tangential Coulomb with or without a spring, rolling
// resistance); a wall or a fixed disc is a partner of infinite mass, with
// mu_wall against walls and mu against fixed discs. The rolling radius is
// R = r_i*r_j/(r_i + r_j) between two discs (r_i*r_k/(r_i + r_k) against a
// fixed disc, r against a wall).
//
// Integration is velocity Verlet (kick-drift-kick); velocity-dependent forces
// use the end-of-step velocity predicted from the half-step velocity and the
// last acceleration. advance() refuses a sub-step above max_dt_fraction of
// the critical step (dem_time_step.h).
//
// Contact detection (contact_detection.h) is a Verlet neighbour list with a
// skin, rebuilt whenever a disc or a wall has moved more than half the skin;
// the candidates of each kind sit in a
// ContactList sorted by key, which makes the force loop deterministic and
// carries the per-contact history over a rebuild. No virtual call per
// contact: the force loop is one template over the contact kinds.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "contact_detection.h"
#include "contact_law.h"
#include "contact_list.h"
#include "grain_engine.h"
#include "wall.h"

namespace cosim::grain {

class DemEngine final : public GrainEngine {
 public:
  explicit DemEngine(const GrainEngineConfig& config);

  std::string name() const override { return "dem"; }
  int add_disc(const Disc& disc) override;
  int add_wall(const WallSegment& wall) override;
  void remove_wall(int wall_id) override;
  int add_fixed_disc(double x, double y, double radius) override;
  std::size_t fixed_disc_count() const override { return fixed_x_.size(); }
  std::size_t body_count() const override { return x_.size(); }
  void set_external_load(int body_id, double fx, double fy, double torque) override;
  void set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                          const std::vector<double>& torque) override;
  void advance(double dt, int substeps) override;
  void read_states(BodyStates& states) const override;
  std::vector<double> contact_force_magnitudes() const override;
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;
  double critical_time_step() const override;

  // DEM-only controls, used by the sample compaction (a moving piston).
  // Moves a wall to a new position; (vx, vy) is its velocity, seen by the
  // contact damping and friction.
  void move_wall(int wall_id, const WallSegment& wall, double vx, double vy);
  // Total contact force exerted by the discs on a wall at the last step, N/m.
  std::array<double, 2> wall_force(int wall_id) const;
  double kinetic_energy() const;  // J/m, translation plus rotation
  int64_t step_count() const { return step_count_; }
  const GrainEngineConfig& config() const { return config_; }
  // Largest overlap over the current contacts, m (for the benchmark's check).
  double max_overlap() const { return max_overlap_; }
  // Number of disc-disc contacts at the last step.
  std::size_t contact_count() const { return active_contacts_; }

 private:
  // Every per-body and per-contact array a checkpoint holds, in file order:
  // one list for save and restore, so that they cannot drift apart.
  template <class Self>
  static auto checkpointed_vectors(Self& self) {
    return std::array{&self.x_,
                      &self.y_,
                      &self.angle_,
                      &self.vx_,
                      &self.vy_,
                      &self.omega_,
                      &self.radius_,
                      &self.inv_mass_,
                      &self.inv_inertia_,
                      &self.mass_,
                      &self.fx_,
                      &self.fy_,
                      &self.torque_,
                      &self.ext_fx_,
                      &self.ext_fy_,
                      &self.ext_torque_,
                      &self.x_at_build_,
                      &self.y_at_build_,
                      &self.pairs_.dashpot,
                      &self.pairs_.normal,
                      &self.pairs_.tangential,
                      &self.wall_contacts_.dashpot,
                      &self.wall_contacts_.normal,
                      &self.wall_contacts_.tangential,
                      &self.pairs_.roll,
                      &self.wall_contacts_.roll,
                      &self.fixed_x_,
                      &self.fixed_y_,
                      &self.fixed_r_,
                      &self.fixed_contacts_.xi,
                      &self.fixed_contacts_.roll,
                      &self.fixed_contacts_.dashpot,
                      &self.fixed_contacts_.normal,
                      &self.fixed_contacts_.tangential};
  }
  template <class Self, class Archive>
  static void checkpoint_fields(Self& self, Archive& archive);
  void step(double h);
  void reset_forces();            // external load and weight only
  void compute_forces(double h);  // adds the contact forces
  void rebuild_neighbours();
  bool needs_rebuild() const;
  void check_step(double h) const;

  GrainEngineConfig config_;
  dem::ContactLaw law_;
  double mu_wall_ = 0;

  // Bodies (structure of arrays; index = id).
  std::vector<double> x_, y_, angle_, vx_, vy_, omega_, radius_;
  std::vector<double> inv_mass_, inv_inertia_, mass_;
  std::vector<double> fx_, fy_, torque_;  // contact + external + gravity
  std::vector<double> ext_fx_, ext_fy_, ext_torque_;
  std::vector<double> x_at_build_, y_at_build_;         // positions at the last rebuild
  std::vector<double> vx_pred_, vy_pred_, omega_pred_;  // end-of-step estimates

  std::vector<dem::Wall> walls_;

  // Fixed discs (obstacles), in the order added; fixed_order_ sorts them by x.
  std::vector<double> fixed_x_, fixed_y_, fixed_r_;
  std::vector<int32_t> fixed_order_;
  double fixed_max_radius_ = 0;

  // Candidate contacts: disc-disc (first < second), disc-wall and disc-fixed
  // disc (second: the wall's or the fixed disc's index).
  dem::ContactList pairs_, wall_contacts_, fixed_contacts_;
  dem::CellListScratch cells_;  // rebuilt with the neighbour list

  double skin_ = 0;
  double max_radius_ = 0, min_mass_ = 0;
  bool neighbours_valid_ = false;
  bool forces_valid_ = false;
  int64_t step_count_ = 0;
  double max_overlap_ = 0;
  double max_displacement2_ = 0;  // largest squared move since the last rebuild, m^2
  std::size_t active_contacts_ = 0;
};

}  // namespace cosim::grain
