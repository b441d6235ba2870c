// The fluid side of a run, at the level of "advance one step".
//
// Both fluid models (the free-surface LBM and the 1D shallow-water reference)
// implement this, so the runner and, later, the fluid service drive them the
// same way. Construction comes from a validated scene and its lattice units.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scene.pb.h"
#include "units.h"

namespace cosim::fluid {

struct ProbeColumn {
  std::string name;  // the probe's name, or <name>_<quantity> for derived columns
  double value = 0;
};

struct FluidDiagnostics {
  double total_mass = 0;     // kg/m (physical), all liquid incl. excess ledger
  double initial_mass = 0;   // kg/m at step 0
  double peak_velocity = 0;  // m/s
  double peak_mach = 0;      // lattice peak speed over c_s
  int64_t active_cells = 0;  // liquid + interface cells updated last step
  bool finite = true;        // false once any NaN/Inf appears
};

// A down-sampled view of the fluid for live monitoring: blocks of stride x
// stride cells, row 0 at the bed, x fastest. Type codes are CellType's
// (gas 0, interface 1, fluid 2, obstacle 3, grain 4).
struct MonitorSample {
  int nx = 0, ny = 0;
  double dx = 0;              // m between samples
  std::vector<uint8_t> fill;  // mean fill fraction of the block * 255
  std::vector<uint8_t> type;
};

// Block averages of a full field (x fastest, nx*ny cells of size dx metres).
// A block is grain, else obstacle, if any of its cells is; fluid only if all
// its cells are; gas only if all are; interface otherwise, so that the free
// surface stays visible however coarse the stride.
void downsample_cells(const std::vector<double>& fill, const std::vector<uint8_t>& type_codes,
                      int nx, int ny, double dx, int stride, MonitorSample& out);

// A grain as the fluid sees it, SI: centre, velocity, angular velocity
// (counter-clockwise) and its true radius (the model applies kappa).
struct SolidBody {
  double x = 0, y = 0, vx = 0, vy = 0, omega = 0, radius = 0;
};

// What the fluid does to a grain: force, N/m, and torque, N (N m per m).
struct BodyLoad {
  double fx = 0, fy = 0, torque = 0;
};

// How the fluid couples to grains (scene `coupling`, resolved by the caller).
struct GrainCoupling {
  // kappa: the fluid sees discs of radius kappa*r.
  double hydraulic_radius_factor = 1;
  // Adds rho_f g pi r^2 (1 - kappa^2) upwards, times the submerged fraction
  // of the disc, so that a grain's submerged weight is right with kappa < 1.
  bool buoyancy_correction = true;
  // Loads averaged over this step and the previous one instead of this step's.
  bool average_two_steps = false;
};

class FluidModel {
 public:
  virtual ~FluidModel() = default;

  // Advances one time step of size dt().
  virtual void step() = 0;
  virtual int64_t step_count() const = 0;
  virtual double dt() const = 0;  // s

  // Name of the model and its operator, e.g. "lbm/trt+smagorinsky/double".
  virtual std::string description() const = 0;
  virtual FluidDiagnostics diagnostics() const = 0;

  // Appends the values of the scene's probes (in probe order, derived columns
  // right after their probe). Column names must not change between calls.
  virtual void evaluate_probes(const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                               std::vector<ProbeColumn>& out) const = 0;

  // Free-surface elevation above the bed in each column, as (x, h) in metres.
  virtual std::vector<std::pair<double, double>> surface_profile() const = 0;

  // ParaView ImageData (.vti) of the fields; PNG snapshot. Return false on I/O error.
  virtual bool write_fields(const std::string& path) const = 0;
  virtual bool write_snapshot_png(const std::string& path) const = 0;

  // Fill fraction and cell types down-sampled by stride (>= 1), for monitoring.
  virtual void sample_fields(int stride, MonitorSample& out) const = 0;

  // Grains: the first call places them (the scene's water already has them
  // inside), later calls move them before the next step(). Models without
  // grain support throw std::logic_error.
  virtual void set_grain_coupling(const GrainCoupling& coupling);
  virtual void set_bodies(const std::vector<SolidBody>& bodies);
  // Per body, from the last step (zero before the first).
  virtual void body_loads(std::vector<BodyLoad>& out) const;

  // key=value facts for summary.json (lattice size, tau, operator, MLUPS...).
  virtual std::vector<std::pair<std::string, std::string>> summary_facts() const = 0;

  // Checkpoints: the model's whole evolving state as bytes, restored bit for
  // bit into a model built from the same scene (std::invalid_argument if the
  // bytes are not such a state).
  virtual std::string save_state() const = 0;
  virtual void restore_state(const std::string& bytes) = 0;
};

// Builds the fluid model a validated scene asks for (LBM or shallow water).
std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
