#include "shallow_water_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/number_format.h"
#include "io/state_bytes.h"
#include "monitor_sample.h"
#include "scene_setup.h"
#include "shallow_water_outputs.h"

namespace cosim::fluid {

namespace {

std::string format(const char* spec, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, value);
  return buffer;
}

class ShallowWaterModel final : public FluidModel {
 public:
  explicit ShallowWaterModel(const scene::Scene& scene)
      : solver_(shallow_water_from_scene(scene)),
        density_(scene.fluid().density()),
        domain_height_(scene.domain().height()),
        h0_(shallow_water_h0(scene, solver_)),
        peak_speed_(shallow_water_peak_speed(scene, solver_.gravity(), h0_)),
        dt_(kShallowWaterNominalCfl * solver_.dx() / peak_speed_),
        initial_mass_(mass()) {}

  void step() override {
    const double cfl = solver_.step(dt_);
    ++steps_;
    max_cfl_ = std::max(max_cfl_, cfl);
    if (!(cfl <= 1.0)) {
      throw std::runtime_error(
          "shallow-water model: CFL number " + format("%.3g", cfl) + " exceeds 1 at step " +
          std::to_string(steps_) + " (wave speed " + format("%.4g", cfl * solver_.dx() / dt_) +
          " m/s against the " + format("%.4g", peak_speed_) +
          " m/s the fixed step assumes); raise fluid.resolution.peak_velocity");
    }
  }
  int64_t step_count() const override { return steps_; }
  double dt() const override { return dt_; }

  std::string description() const override {
    return solver_.scheme() == ShallowWater1D::Scheme::kMusclSspRk2
               ? "shallow_water/hll+hydrostatic/muscl-mc+ssp-rk2/double"
               : "shallow_water/hll+hydrostatic/first-order/double";
  }

  FluidDiagnostics diagnostics() const override {
    FluidDiagnostics d;
    d.total_mass = mass();
    d.initial_mass = initial_mass_;
    d.peak_velocity = shallow_water_peak_velocity(solver_);
    d.peak_mach = 0;
    for (const double h : solver_.depth()) d.active_cells += h > solver_.dry_depth();
    d.finite = solver_.finite();
    return d;
  }

  void evaluate_probes(const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                       std::vector<ProbeColumn>& out) const override {
    evaluate_shallow_water_probes(solver_, h0_, density_, probes, out);
  }
  std::vector<std::pair<double, double>> surface_profile() const override {
    return shallow_water_surface_profile(solver_);
  }
  bool write_fields(const std::string& path, const io::VtkFrameStamp& stamp) const override {
    return write_shallow_water_fields_vtk(solver_, stamp, path);
  }
  bool write_snapshot_png(const std::string& path) const override {
    return write_shallow_water_snapshot_png(solver_, h0_, domain_height_,
                                            static_cast<double>(step_count()) * dt(), path);
  }
  void sample_fields(int stride, MonitorSample& out) const override {
    sample_shallow_water_fields(solver_, domain_height_, stride, out);
  }

  std::vector<std::pair<std::string, std::string>> summary_facts() const override {
    return {{"model", "shallow_water"},
            {"scheme", solver_.scheme_name()},
            {"cells", std::to_string(solver_.cells())},
            {"dx_m", io::format_number(solver_.dx())},
            {"dt_s", io::format_number(dt_)},
            {"assumed_peak_speed_m_per_s", io::format_number(peak_speed_)},
            {"nominal_cfl", io::format_number(kShallowWaterNominalCfl)},
            {"max_cfl", io::format_number(max_cfl_)},
            {"dry_depth_m", io::format_number(solver_.dry_depth())},
            {"front_threshold_of_h0", io::format_number(kShallowWaterFrontThreshold)}};
  }

 private:
  double mass() const { return density_ * solver_.total_volume(); }

  ShallowWater1D solver_;
  double density_;
  double domain_height_;
  double h0_ = 0;
  double peak_speed_ = 0;
  double dt_ = 0;
  double initial_mass_ = 0;
  double max_cfl_ = 0;
  int64_t steps_ = 0;

 public:
  // Depth and discharge (the conserved variables: the whole evolving state of
  // the solver), the step count and the largest CFL number so far.
  std::string save_state() const override {
    io::StateWriter out;
    out.put(kShallowWaterCheckpointMagic);
    out.put(solver_.depth());
    out.put(solver_.discharge());
    out.put(steps_);
    out.put(max_cfl_);
    return out.take();
  }
  void restore_state(const std::string& bytes) override {
    io::StateReader in(bytes, "shallow-water restore_state");
    if (in.get<uint32_t>() != kShallowWaterCheckpointMagic) in.fail("not a shallow-water");
    std::vector<double> depth, discharge;
    in.get(depth);
    in.get(discharge);
    const auto steps = in.get<int64_t>();
    const auto max_cfl = in.get<double>();
    if (!in.done()) in.fail("trailing bytes in the");
    if (depth.size() != static_cast<size_t>(solver_.cells()) || discharge.size() != depth.size()) {
      in.fail("another cell count's");
    }
    solver_.set_conserved_state(depth, discharge);
    steps_ = steps;
    max_cfl_ = max_cfl;
  }

 private:
  static constexpr uint32_t kShallowWaterCheckpointMagic = 0x31575753;  // "SWW1"
};

}  // namespace

std::unique_ptr<FluidModel> make_shallow_water_model(const scene::Scene& scene,
                                                     const LatticeUnits& /*units*/) {
  // LatticeUnits describe the LBM lattice; the finite-volume model takes its
  // cells and step from the scene alone.
  return std::make_unique<ShallowWaterModel>(scene);
}

}  // namespace cosim::fluid
