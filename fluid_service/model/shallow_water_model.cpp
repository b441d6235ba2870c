#include "shallow_water_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/number_format.h"
#include "io/png_image.h"
#include "io/state_bytes.h"
#include "io/vtk.h"

namespace cosim::fluid {

namespace {

ShallowWater1D::Boundary boundary_of(const scene::Wall& wall, const char* side) {
  switch (wall.kind()) {
    case scene::WALL_UNSPECIFIED:
    case scene::NO_SLIP:
    case scene::FREE_SLIP:
      return ShallowWater1D::Boundary::kWall;
    case scene::PERIODIC:
      return ShallowWater1D::Boundary::kPeriodic;
    case scene::PRESSURE_OUTLET:
      return ShallowWater1D::Boundary::kTransmissive;
    default:
      throw std::invalid_argument(std::string("domain.") + side +
                                  ": the shallow-water model supports walls, periodic and "
                                  "pressure-outlet (transmissive) ends only");
  }
}

std::string format(const char* spec, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, value);
  return buffer;
}

class ShallowWaterModel final : public FluidModel {
 public:
  explicit ShallowWaterModel(const scene::Scene& scene)
      : solver_(scene.fluid().shallow_water_cells(), scene.domain().length(), scene_gravity(scene)),
        density_(scene.fluid().density()),
        domain_height_(scene.domain().height()) {
    solver_.set_boundaries(boundary_of(scene.domain().left(), "left"),
                           boundary_of(scene.domain().right(), "right"));
    const int n = solver_.cells();
    std::vector<double> depth(static_cast<size_t>(n), 0.0), velocity(depth.size(), 0.0);
    for (int i = 0; i < n; ++i) {
      const double x = solver_.cell_centre(i);
      for (const auto& box : scene.fluid().water())
        if (x >= box.x0() && x < box.x1()) depth[i] = std::max(depth[i], box.y1());
    }
    solver_.set_state(depth, velocity);
    const double max_depth = *std::max_element(depth.begin(), depth.end());
    h0_ = scene.fluid().h0() > 0 ? scene.fluid().h0() : max_depth;
    if (!(h0_ > 0)) throw std::invalid_argument("fluid: the shallow-water scene holds no water");
    const auto& resolution = scene.fluid().resolution();
    peak_speed_ = resolution.has_peak_velocity() && resolution.peak_velocity() > 0
                      ? resolution.peak_velocity()
                      : 2 * std::sqrt(solver_.gravity() * h0_);
    dt_ = kShallowWaterNominalCfl * solver_.dx() / peak_speed_;
    initial_mass_ = mass();
  }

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
    d.peak_velocity = peak_velocity();
    d.peak_mach = 0;
    for (const double h : solver_.depth()) d.active_cells += h > solver_.dry_depth();
    d.finite = solver_.finite();
    return d;
  }

  void evaluate_probes(const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                       std::vector<ProbeColumn>& out) const override {
    for (const auto& probe : probes) {
      switch (probe.kind()) {
        case scene::FRONT_POSITION: {
          const double front = front_position(kShallowWaterFrontThreshold * h0_);
          out.push_back({probe.name(), front});
          if (probe.reference_length() > 0)
            out.push_back({probe.name() + "_Z", front / probe.reference_length()});
          break;
        }
        case scene::WATER_DEPTH: {
          const double h = depth_at(probe.x());
          out.push_back({probe.name(), h});
          out.push_back({probe.name() + "_H", h / h0_});
          break;
        }
        case scene::TOTAL_MASS:
          out.push_back({probe.name(), mass()});
          break;
        case scene::MAX_VELOCITY: {
          const double speed = peak_velocity();
          out.push_back({probe.name(), speed});
          out.push_back({probe.name() + "_froude", speed / std::sqrt(solver_.gravity() * h0_)});
          break;
        }
        default:
          throw std::invalid_argument("probe " + probe.name() +
                                      ": kind not supported by the shallow-water model");
      }
    }
  }

  std::vector<std::pair<double, double>> surface_profile() const override {
    std::vector<std::pair<double, double>> profile;
    profile.reserve(static_cast<size_t>(solver_.cells()));
    const auto& h = solver_.depth();
    for (int i = 0; i < solver_.cells(); ++i) profile.emplace_back(solver_.cell_centre(i), h[i]);
    return profile;
  }

  bool write_fields(const std::string& path) const override {
    const double dx = solver_.dx();
    io::VtkImageData image({solver_.cells(), 1, 1}, {0.0, 0.0, 0.0}, {dx, dx, dx});
    const std::vector<double> u = solver_.velocity();
    const std::vector<double> zero(u.size(), 0.0);
    image.cell_data().add_scalars("depth", solver_.depth());
    image.cell_data().add_scalars("discharge", solver_.discharge());
    image.cell_data().add_vectors("velocity", u, zero);
    return image.write(path);
  }

  bool write_snapshot_png(const std::string& path) const override {
    // Side view: x across, elevation up, water coloured by the Froude number
    // |u|/sqrt(g h0) on viridis from 0 to 1 (saturating above), with a ruler
    // line at h0.
    const int n = solver_.cells();
    const int width = std::clamp(n, 400, 1600);
    const double max_depth = *std::max_element(solver_.depth().begin(), solver_.depth().end());
    const double top = std::max({domain_height_, 1.2 * h0_, 1.05 * max_depth});
    const int height =
        std::clamp(static_cast<int>(std::lround(width * top / solver_.length())), 200, 800);
    const double pixels_per_metre = height / top;
    io::RgbImage image(width, height, {245, 245, 245});
    const std::vector<double> u = solver_.velocity();
    const double wave_speed = std::sqrt(solver_.gravity() * h0_);
    for (int px = 0; px < width; ++px) {
      const int cell = std::min(n - 1, static_cast<int>((px + 0.5) * n / width));
      const double h = solver_.depth()[cell];
      const int water_top = height - static_cast<int>(std::lround(h * pixels_per_metre));
      image.fill_rect(px, water_top, px + 1, height, io::viridis(std::abs(u[cell]), 0, wave_speed));
    }
    const double ruler = height - h0_ * pixels_per_metre;
    image.draw_line(0, ruler, width, ruler, 1.0, {200, 60, 60});
    return image.write_png(path);
  }

  void sample_fields(int stride, MonitorSample& out) const override {
    // The 1D depth as a side view: each sample column holds the mean depth of
    // its stride cells, filling the samples below the surface, over the
    // domain height (or the water, if deeper).
    stride = std::max(stride, 1);
    const int n = solver_.cells();
    const auto& h = solver_.depth();
    out.nx = (n + stride - 1) / stride;
    out.dx = solver_.dx() * stride;
    const double max_depth = *std::max_element(h.begin(), h.end());
    out.ny = std::max(1, static_cast<int>(std::ceil(std::max(domain_height_, max_depth) / out.dx)));
    const size_t samples = static_cast<size_t>(out.nx) * static_cast<size_t>(out.ny);
    out.fill.assign(samples, 0);
    out.type.assign(samples, 0);
    for (int i = 0; i < out.nx; ++i) {
      double depth = 0;
      int cells = 0;
      for (int c = i * stride; c < std::min(n, (i + 1) * stride); ++c, ++cells) depth += h[c];
      depth /= std::max(cells, 1);
      for (int j = 0; j < out.ny; ++j) {
        const double fill = std::clamp(depth / out.dx - j, 0.0, 1.0);
        const size_t s =
            static_cast<size_t>(j) * static_cast<size_t>(out.nx) + static_cast<size_t>(i);
        out.fill[s] = static_cast<uint8_t>(std::lround(255.0 * fill));
        out.type[s] = fill >= 1.0 ? 2 : fill > 0.0 ? 1 : 0;  // fluid, interface, gas
      }
    }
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

  double peak_velocity() const {
    double peak = 0;
    for (const double v : solver_.velocity()) peak = std::max(peak, std::abs(v));
    return peak;
  }

  double front_position(double threshold) const {
    const auto& h = solver_.depth();
    const int n = solver_.cells();
    if (h[n - 1] >= threshold) return solver_.cell_centre(n - 1);
    for (int i = n - 1; i > 0; --i) {
      if (h[i - 1] >= threshold) {
        const double fraction = (h[i - 1] - threshold) / (h[i - 1] - h[i]);
        return solver_.cell_centre(i - 1) + fraction * solver_.dx();
      }
    }
    return h[0] >= threshold ? solver_.cell_centre(0) : 0.0;
  }

  double depth_at(double x) const {
    const auto& h = solver_.depth();
    const int n = solver_.cells();
    const double position = x / solver_.dx() - 0.5;  // in cell-centre index units
    if (position <= 0) return h[0];
    if (position >= n - 1) return h[n - 1];
    const int i = static_cast<int>(position);
    const double f = position - i;
    return (1 - f) * h[i] + f * h[i + 1];
  }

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
