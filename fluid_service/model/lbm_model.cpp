#include "lbm_model.h"

#include <chrono>
#include <cmath>

#include "free_surface_lbm.h"
#include "lbm_checkpoint.h"
#include "lbm_fields_vtk.h"
#include "lbm_health_check.h"
#include "lbm_probes.h"
#include "lbm_snapshot_png.h"
#include "lbm_summary.h"
#include "scene_setup.h"

namespace cosim::fluid {
namespace {

class LbmFluidModel final : public FluidModel {
 public:
  LbmFluidModel(const scene::Scene& scene, const LatticeUnits& units)
      : units_(units),
        instability_fix_(instability_fix(scene, units)),
        engine_(
            make_lbm_engine(lbm_config_from_scene(scene, units), lbm_precision_from_scene(scene))) {
    engine_->initialise(initial_fill_from_scene(scene, units), {});
    progress_.initial_lattice_mass = engine_->total_mass();
  }

  void step() override {
    const auto start = std::chrono::steady_clock::now();
    engine_->step();
    if (grains_.count() > 0) grains_.collect_loads(*engine_, units_);
    progress_.wall_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    check_lbm_health(*engine_, units_, instability_fix_);
  }

  void set_grain_coupling(const GrainCoupling& coupling) override { grains_.configure(coupling); }

  void set_bodies(const std::vector<SolidBody>& bodies) override {
    const auto start = std::chrono::steady_clock::now();
    const bool initial = grains_.move(bodies, units_);
    engine_->set_grains(grains_.discs(), initial);
    // The scene's water is given around the grains: the mass they cover at
    // placement was never water.
    if (initial) progress_.initial_lattice_mass = engine_->total_mass();
    progress_.wall_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void body_loads(std::vector<BodyLoad>& out) const override { out = grains_.loads(); }
  int64_t step_count() const override { return engine_->step_count(); }
  double dt() const override { return units_.dt; }
  std::string description() const override { return "lbm/" + engine_->description(); }

  FluidDiagnostics diagnostics() const override {
    FluidDiagnostics d;
    const double mass = engine_->total_mass();
    d.total_mass = units_.physical_mass(mass);
    d.initial_mass = units_.physical_mass(progress_.initial_lattice_mass);
    d.peak_velocity = units_.physical_velocity(engine_->peak_speed());
    d.peak_mach = engine_->peak_speed() * std::sqrt(3.0);
    d.active_cells = engine_->active_cells();
    d.finite = engine_->finite() && std::isfinite(mass);
    return d;
  }

  void evaluate_probes(const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                       std::vector<ProbeColumn>& out) const override {
    evaluate_lbm_probes(*engine_, units_, probes, out);
  }
  std::vector<std::pair<double, double>> surface_profile() const override {
    return lbm_surface_profile(*engine_, units_);
  }
  bool write_fields(const std::string& path, const io::VtkFrameStamp& stamp) const override {
    return write_lbm_fields_vtk(*engine_, units_, stamp, path);
  }
  bool write_snapshot_png(const std::string& path) const override {
    return write_lbm_snapshot_png(*engine_, units_, grains_.discs(),
                                  grains_.settings().hydraulic_radius_factor, path);
  }
  void sample_fields(int stride, MonitorSample& out) const override {
    sample_lbm_fields(*engine_, units_, stride, out);
  }
  std::vector<std::pair<std::string, std::string>> summary_facts() const override {
    return lbm_summary_facts(*engine_, units_, progress_.initial_lattice_mass,
                             progress_.wall_seconds, grains_);
  }

  std::string save_state() const override {
    return save_lbm_model_state(*engine_, progress_, grains_);
  }
  void restore_state(const std::string& bytes) override {
    restore_lbm_model_state(bytes, *engine_, progress_, grains_);
  }

 private:
  LatticeUnits units_;
  std::string instability_fix_;  // the advice a RunFailure ends with
  std::unique_ptr<LbmEngine> engine_;
  LbmModelProgress progress_;
  FluidGrainCoupling grains_;
};

}  // namespace

std::unique_ptr<FluidModel> make_lbm_model(const scene::Scene& scene, const LatticeUnits& units) {
  return std::make_unique<LbmFluidModel>(scene, units);
}

}  // namespace cosim::fluid
