// The custom discrete-element engine (paper section 2.2, with the GUIDE's
// errata on eq. 10).
//
// Contact law, for a gap delta (negative in contact) and reduced mass m:
//   N = -k_n*delta - 2*alpha*sqrt(m*k_n)*d(delta)/dt    (optionally N >= 0)
//   T = -min(beta*|v_t|, mu*N) along v_t                 (k_t = 0)
//   T = Coulomb-capped -k_t*xi - beta*v_t                 (k_t > 0; xi is the
//       tangential displacement accumulated while in contact, Cundall-Strack)
// Walls are segments with the same law (reduced mass = the disc's mass,
// mu_wall for friction). Integration is velocity Verlet (kick-drift-kick);
// velocity-dependent forces use the end-of-step velocity predicted from the
// half-step velocity and the last acceleration.
//
// Rolling resistance (mu_r > 0), per contact with rolling radius
// R = r_i*r_j/(r_i + r_j) (R = r against walls and fixed discs), normal force
// N and relative rolling velocity omega_rel = omega_i - omega_j (omega_i
// against walls and fixed discs); the torque M acts on i and -M on j:
//   constant model: M = -mu_r*R*N*sign(omega_rel), regularised: |M| is capped
//     at I_r*|omega_rel|/(8h), the torque that would stop the pair's relative
//     rotation in eight sub-steps (1/I_r = 1/I_i + 1/I_j), so that M goes to
//     zero linearly below omega_c = 8*h*mu_r*R*N/I_r instead of flipping sign
//     every step. h -> 0 recovers the sign function.
//   EPSD model: a rolling spring M_k -= k_r*omega_rel*h, k_r =
//     2.25*k_n*mu_r^2*R^2, capped at mu_r*R*N, plus a dashpot
//     -2*eta_r*sqrt(I_r*k_r)*omega_rel while the spring is below the cap
//     (Ai, Chen, Rotter & Ooi 2011, model C). M_k is per-contact state.
//
// Fixed discs (a rough bed) are obstacles with the grain-grain law, listed
// apart from the bodies and kept sorted by x for the neighbour search.
//
// Critical step: 2/omega*(sqrt(1 + alpha^2) - alpha), omega = sqrt(k/m) with m
// half the lightest disc's mass and k = k_n, or 3*k_t if that is stiffer (a
// tangential spring on rolling discs); advance() refuses a sub-step above
// max_dt_fraction of it.
//
// Contact detection is a Verlet neighbour list with a skin, built from a cell
// list (counting sort by cell) whenever some disc has moved more than half the
// skin. Candidate pairs are kept sorted by (i, j), which makes the force loop
// deterministic and lets the tangential history carry over a rebuild by a
// linear merge. No virtual call per contact; everything is plain arrays.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "grain_engine.h"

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
                      &self.pair_dashpot_,
                      &self.pair_normal_,
                      &self.pair_tangential_,
                      &self.wall_dashpot_,
                      &self.wall_normal_,
                      &self.wall_tangential_,
                      &self.pair_roll_,
                      &self.wall_roll_,
                      &self.fixed_x_,
                      &self.fixed_y_,
                      &self.fixed_r_,
                      &self.fixed_xi_,
                      &self.fixed_roll_,
                      &self.fixed_dashpot_,
                      &self.fixed_normal_,
                      &self.fixed_tangential_};
  }
  void step(double h);
  void reset_forces();            // external load and weight only
  void compute_forces(double h);  // adds the contact forces
  void rebuild_neighbours();
  bool needs_rebuild() const;
  void check_step(double h) const;

  GrainEngineConfig config_;
  // Contact constants, precomputed.
  double mu_wall_ = 0;

  // Bodies (structure of arrays; index = id).
  std::vector<double> x_, y_, angle_, vx_, vy_, omega_, radius_;
  std::vector<double> inv_mass_, inv_inertia_, mass_;
  std::vector<double> fx_, fy_, torque_;  // contact + external + gravity
  std::vector<double> ext_fx_, ext_fy_, ext_torque_;
  std::vector<double> x_at_build_, y_at_build_;         // positions at the last rebuild
  std::vector<double> vx_pred_, vy_pred_, omega_pred_;  // end-of-step estimates

  // Walls.
  struct Wall {
    WallSegment segment;
    double vx = 0, vy = 0;
    double force_x = 0, force_y = 0;
    bool active = true;
    double moved_since_build = 0;  // m
  };
  std::vector<Wall> walls_;

  // Candidate disc-disc pairs (i < j), sorted by key (i << 32 | j).
  std::vector<uint64_t> pair_key_;
  std::vector<int32_t> pair_i_, pair_j_;
  std::vector<double> pair_xi_;                        // tangential spring elongation, m
  std::vector<double> pair_dashpot_;                   // 2*alpha*sqrt(m_reduced*k_n)
  std::vector<double> pair_normal_, pair_tangential_;  // last forces, N/m
  // Candidate disc-wall pairs, sorted by key (disc << 32 | wall).
  std::vector<uint64_t> wall_key_;
  std::vector<int32_t> wall_disc_, wall_index_;
  std::vector<double> wall_xi_;
  std::vector<double> wall_dashpot_;
  std::vector<double> wall_normal_, wall_tangential_;
  // Rolling-spring torque of each candidate pair (EPSD), N; carried over a
  // rebuild like the tangential elongation.
  std::vector<double> pair_roll_, wall_roll_;

  // Fixed discs (obstacles), in the order added; fixed_order_ sorts them by x.
  std::vector<double> fixed_x_, fixed_y_, fixed_r_;
  std::vector<int32_t> fixed_order_;
  double fixed_max_radius_ = 0;
  // Candidate disc-fixed-disc pairs, sorted by key (disc << 32 | fixed disc).
  std::vector<uint64_t> fixed_key_;
  std::vector<int32_t> fixed_disc_, fixed_index_;
  std::vector<double> fixed_xi_, fixed_roll_, fixed_dashpot_;
  std::vector<double> fixed_normal_, fixed_tangential_;

  // Cell list scratch (rebuilt with the neighbour list).
  std::vector<int32_t> cell_start_, cell_order_, cell_of_;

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
