// LAMMPS (GRANULAR package, through library.h) behind GrainEngine.
//
// The instance is built on the first advance() or read_states() from the
// discs, walls and fixed discs added so far: units si, dimension 2, atom_style
// sphere, discs as atoms of type 1 (ids 1..n in the order added), fixed discs
// as frozen atoms of type 2, walls as planes (fix wall/gran/region on a plane
// region facing the discs). No input file is written and no lmp program runs.
//
// The contact law (lammps_contact_mapping.h says how each parameter maps):
//   pair_style granular, hooke k_n with damping tsuji: LAMMPS's dashpot is
//   then eta_n = a(e)*sqrt(m_eff*k_n), a(e) Tsuji's polynomial in its "damp"
//   value e; the engine passes the e with a(e) = 2*alpha, which makes the
//   dashpot the DEM's c = 2*alpha*sqrt(m_eff*k_n) exactly (m_eff the disc's
//   mass against walls and fixed discs, as in the DEM);
//   tangential linear_history k_t (or linear_nohistory when k_t = 0) with
//   Coulomb mu; LAMMPS's tangential dashpot is x_gamma_t*eta_n, so beta maps
//   through the dashpot of the mean disc (exact for equal discs only);
//   rolling sds (a spring-dashpot-slider) for mu_r > 0.
// Masses are set per atom (rmass) to the DEM's per-unit-length disc mass and
// fix nve/sphere integrates with the disc inertia (keyword disc, m r^2/2);
// lock_rotation integrates with fix nve (translation only).
// Hydrodynamic loads enter every sub-step through fix external (forces) and
// its callback (torques, added to the atoms' torque at post_force).
// Orientation: atom_style sphere has none; the engine integrates the angle
// from the spin at each advance() boundary (trapezoidal), for output only.
//
// On several MPI ranks (lammps_ranks.h) rank 0 broadcasts each call, and
// LAMMPS decomposes the domain among the ranks.
//
// This LAMMPS build has no C++ exceptions: an error inside LAMMPS ends the
// process. The engine therefore checks what it hands to LAMMPS before it
// does (std::invalid_argument for a scene it cannot map) and runs with lost
// atoms ignored, counting them itself after each run (std::runtime_error).
#pragma once

#include <string>
#include <vector>

#include "grain_engine.h"
#include "lammps_ranks.h"

namespace cosim::grain {

class LammpsEngine final : public GrainEngine {
 public:
  explicit LammpsEngine(const GrainEngineConfig& config);
  ~LammpsEngine() override;
  LammpsEngine(const LammpsEngine&) = delete;
  LammpsEngine& operator=(const LammpsEngine&) = delete;

  std::string name() const override { return "lammps"; }
  int add_disc(const Disc& disc) override;
  int add_wall(const WallSegment& wall) override;
  void remove_wall(int wall_id) override;
  int add_fixed_disc(double x, double y, double radius) override;
  std::size_t fixed_disc_count() const override { return fixed_.size(); }
  std::size_t body_count() const override { return discs_.size(); }
  void set_external_load(int body_id, double fx, double fy, double torque) override;
  void set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                          const std::vector<double>& torque) override;
  void advance(double dt, int substeps) override;
  void read_states(BodyStates& states) const override;
  std::vector<double> contact_force_magnitudes() const override;
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;
  double critical_time_step() const override;

  // The commands the instance was set up with, one per line (for the docs
  // and the tests of the mapping).
  const std::vector<std::string>& setup_commands() const { return commands_; }

  // On a rank other than 0: repeats one of rank 0's calls (lammps_ranks.h).
  void follow(lammps::Operation operation, const std::string& payload);

  // Called by fix external each sub-step (public for the C callback).
  void apply_loads(int nlocal, const int* ids, double** f_external);

 private:
  void build() const;
  void ensure_built() const;  // broadcasts the build to the other ranks
  void command(const std::string& line) const;
  void gather() const;
  void scatter_bodies() const;
  std::string wall_fix(std::size_t wall_id) const;
  double mean_disc_mass() const;

  GrainEngineConfig config_;
  std::vector<Disc> discs_;
  std::vector<WallSegment> walls_;
  std::vector<bool> wall_active_;
  struct FixedDisc {
    double x, y, r;
  };
  std::vector<FixedDisc> fixed_;
  std::vector<double> ext_fx_, ext_fy_, ext_torque_;

  // The instance and what is cached from it (built lazily, hence mutable).
  mutable void* lmp_ = nullptr;
  mutable std::vector<std::string> commands_;
  mutable bool needs_setup_ = true;
  mutable double last_h_ = 0;
  mutable std::vector<double> x3_, v3_, omega3_, f3_;  // gathered, by id, 3 per atom
  mutable std::vector<double> angle_;
};

}  // namespace cosim::grain
