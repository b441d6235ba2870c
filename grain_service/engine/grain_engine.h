// One interface for the grain engines: the custom DEM ("dem"), the Box2D
// 2.4 adapter ("box2d") and the LAMMPS adapter ("lammps"), chosen by name.
//
// Everything is SI and two-dimensional: a disc is a cylinder of unit length
// out of plane, so masses are kg/m, forces N/m and torques N (N m per m).
// Gravity points -y. The interface sits at the level of "advance a step";
// the per-contact work lives inside each engine on plain arrays.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cosim::grain {

// Rolling resistance models, as in the scene's Contact.RollingModel.
//   kConstant: torque -mu_r*R*N*sign(omega_rel) (Ai et al. 2011, model A),
//              regularised near omega_rel = 0 (dem/contact_law/rolling_constant.h).
//   kEpsd:     elastic-plastic spring-dashpot (Ai et al. 2011, model C): a
//              rolling spring k_r = 2.25*k_n*mu_r^2*R^2 capped at mu_r*R*N,
//              with a dashpot of damping ratio eta_r while below the cap. DEM
//              only; Box2D applies the constant model.
enum class RollingModel { kConstant, kEpsd };

// Contact law parameters, as in the scene's Contact message (per unit length).
struct ContactParameters {
  double k_n = 1e5;           // normal stiffness, N/m per m
  double alpha = 0.2;         // normal damping ratio in [0, 1)
  double beta = 0.0;          // tangential viscosity, N s/m per m
  double mu = 0.5;            // grain-grain Coulomb coefficient
  double mu_wall = -1;        // grain-wall Coulomb coefficient; negative: same as mu
  double k_t = 0.0;           // tangential spring, N/m per m; 0: regularised Coulomb only
  bool clamp_normal = false;  // N >= 0 (no attraction while the overlap closes)
  // Rolling resistance, dimensionless; acts over the rolling radius
  // R = r_i*r_j/(r_i + r_j) (R = r against walls and fixed discs). 0: none.
  double mu_r = 0.0;
  RollingModel rolling_model = RollingModel::kConstant;
  double rolling_damping = 0.3;  // EPSD eta_r (Ai et al. 2011 recommend 0.3)

  double wall_friction() const { return mu_wall < 0 ? mu : mu_wall; }
};

struct GrainEngineConfig {
  double gravity = 9.81;  // m/s^2, along -y
  ContactParameters contact;
  // The DEM refuses a sub-step above this fraction of its critical step.
  double max_dt_fraction = 0.1;
  // Rotation locked: discs translate only (friction tests on an incline).
  bool lock_rotation = false;
  // Box2D only: a typical grain radius in metres. The adapter scales lengths
  // so that it becomes 0.5 Box2D units. 0: 0.5 mm.
  double box2d_reference_radius = 0.0;
  // Box2D only: solver iterations per sub-step.
  int box2d_velocity_iterations = 8;
  int box2d_position_iterations = 3;
};

struct Disc {
  double radius = 0;      // m
  double density = 0;     // kg/m^3; mass = density*pi*r^2 per metre (if mass is 0)
  double mass = 0;        // kg/m; overrides density when positive
  double x = 0, y = 0;    // m
  double vx = 0, vy = 0;  // m/s
  double omega = 0;       // rad/s, counter-clockwise
};

// A static (or, for the DEM, a prescribed-motion) straight wall from a to b.
struct WallSegment {
  double ax = 0, ay = 0, bx = 0, by = 0;  // m
};

// Body states as a structure of arrays, index = body id (ids are 0, 1, ...
// in the order the discs were added).
struct BodyStates {
  std::vector<int32_t> id;
  std::vector<double> x, y, angle, vx, vy, omega, radius;

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);
};

class GrainEngine {
 public:
  virtual ~GrainEngine() = default;

  virtual std::string name() const = 0;

  // Returns the new body id.
  virtual int add_disc(const Disc& disc) = 0;
  // Returns the new wall id. Walls are static.
  virtual int add_wall(const WallSegment& wall) = 0;
  // Removes a wall (a gate release). The id is not reused.
  virtual void remove_wall(int wall_id) = 0;
  // A fixed disc (a grain of a rough bed): an obstacle, not a body. It never
  // moves, has no id among the bodies (read_states does not list it) and uses
  // the grain-grain contact law (mu, not mu_wall). Returns its index.
  virtual int add_fixed_disc(double x, double y, double radius) = 0;
  virtual std::size_t fixed_disc_count() const = 0;

  virtual std::size_t body_count() const = 0;

  // External load per body (the hydrodynamic force, N/m, and torque, N),
  // held constant over the next advance() calls until set again.
  virtual void set_external_load(int body_id, double fx, double fy, double torque) = 0;
  // All bodies at once; each vector has body_count() entries.
  virtual void set_external_loads(const std::vector<double>& fx, const std::vector<double>& fy,
                                  const std::vector<double>& torque);

  // Advances by dt seconds in `substeps` equal sub-steps.
  virtual void advance(double dt, int substeps) = 0;

  virtual void read_states(BodyStates& states) const = 0;
  BodyStates states() const;

  // Sum of the contact-force magnitudes on each body at the last step, N/m.
  virtual std::vector<double> contact_force_magnitudes() const = 0;

  // Full state as bytes (checkpoints). The DEM restores bit-identically; the
  // Box2D adapter restores positions and velocities only (see box2d_engine.h).
  virtual std::string save_state() const = 0;
  virtual void restore_state(const std::string& bytes) = 0;

  // Critical time step of the stiffest contact, s (0 when it does not apply).
  virtual double critical_time_step() const = 0;
};

// "dem", "box2d" or "lammps"; anything else throws std::invalid_argument naming them.
std::unique_ptr<GrainEngine> make_grain_engine(const std::string& name,
                                               const GrainEngineConfig& config);

// Disc mass per metre, kg/m.
double disc_mass(const Disc& disc);

}  // namespace cosim::grain
