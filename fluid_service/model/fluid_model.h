// The fluid side of a run, at the level of "advance one step".
//
// Both fluid models (the free-surface LBM and the 1D shallow-water reference)
// implement this, so the fluid service core drives them the
// same way. Construction comes from a validated scene and its lattice units
// (scene_setup.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "grain_coupling.h"
#include "io/vtk.h"
#include "monitor_sample.h"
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

  // ParaView ImageData (.vti) of the fields, stamped with the frame's time,
  // step and scene; PNG snapshot. Return false on I/O error.
  virtual bool write_fields(const std::string& path, const io::VtkFrameStamp& stamp) const = 0;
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

// Builds the fluid model a validated scene asks for (LBM or shallow water),
// on the units of fluid_units_from_scene (scene_setup.h).
std::unique_ptr<FluidModel> make_fluid_model(const scene::Scene& scene, const LatticeUnits& units);

}  // namespace cosim::fluid
