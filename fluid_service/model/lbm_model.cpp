#include "lbm_model.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "bad_input.h"
#include "io/png_image.h"
#include "io/state_bytes.h"
#include "io/vtk.h"
#include "stability_guard.h"

namespace cosim::fluid {
namespace {

BoundaryKind boundary_of(const scene::Wall& wall) {
  switch (wall.kind()) {
    case scene::FREE_SLIP:
      return BoundaryKind::kFreeSlip;
    case scene::PERIODIC:
      return BoundaryKind::kPeriodic;
    case scene::VELOCITY_INLET:
      return BoundaryKind::kVelocityInlet;
    case scene::PRESSURE_OUTLET:
      return BoundaryKind::kPressureOutlet;
    default:
      return BoundaryKind::kNoSlip;
  }
}

std::string format_number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

// Fraction of a disc's area below a horizontal surface at height `surface`.
double submerged_fraction(double centre_y, double radius, double surface) {
  const double depth = std::clamp(surface - (centre_y - radius), 0.0, 2.0 * radius);
  const double s = radius - depth;  // signed distance from the centre to the surface chord
  const double segment = radius * radius * std::acos(std::clamp(s / radius, -1.0, 1.0)) -
                         s * std::sqrt(std::max(0.0, radius * radius - s * s));
  return segment / (M_PI * radius * radius);
}

class LbmFluidModel final : public FluidModel {
 public:
  LbmFluidModel(const scene::Scene& scene, const LatticeUnits& units)
      : units_(units),
        engine_(make_lbm_engine(lbm_config_from_scene(scene, units),
                                scene.fluid().precision() == scene::FLOAT
                                    ? StoragePrecision::kFloat
                                    : StoragePrecision::kDouble)) {
    engine_->initialise(initial_fill_from_scene(scene, units), {});
    initial_lattice_mass_ = engine_->total_mass();
  }

  void step() override {
    const auto start = std::chrono::steady_clock::now();
    engine_->step();
    if (!discs_.empty()) collect_loads();
    wall_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    check_health();
  }

  void set_grain_coupling(const GrainCoupling& coupling) override { coupling_ = coupling; }

  void set_bodies(const std::vector<SolidBody>& bodies) override {
    const auto start = std::chrono::steady_clock::now();
    const bool initial = !placed_;
    if (!initial && bodies.size() != bodies_.size()) {
      throw std::invalid_argument("the fluid was given " + std::to_string(bodies.size()) +
                                  " grains, after " + std::to_string(bodies_.size()));
    }
    bodies_ = bodies;
    discs_.resize(bodies.size());
    const double inv_dx = 1.0 / units_.dx;
    const double velocity = units_.dt / units_.dx;  // m/s to cells per step
    for (size_t k = 0; k < bodies.size(); ++k) {
      const SolidBody& b = bodies[k];
      GrainDisc& d = discs_[k];
      d.x = b.x * inv_dx;
      d.y = b.y * inv_dx;
      d.vx = b.vx * velocity;
      d.vy = b.vy * velocity;
      d.omega = b.omega * units_.dt;
      d.radius = coupling_.hydraulic_radius_factor * b.radius * inv_dx;
    }
    engine_->set_grains(discs_, initial);
    if (initial) {
      // The scene's water is given around the grains: the mass they cover
      // at placement was never water.
      placed_ = true;
      initial_lattice_mass_ = engine_->total_mass();
      loads_.assign(bodies.size(), BodyLoad{});
      previous_raw_.assign(bodies.size(), BodyLoad{});
    }
    wall_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  void body_loads(std::vector<BodyLoad>& out) const override { out = loads_; }
  int64_t step_count() const override { return engine_->step_count(); }
  double dt() const override { return units_.dt; }
  std::string description() const override { return "lbm/" + engine_->description(); }

  FluidDiagnostics diagnostics() const override {
    FluidDiagnostics d;
    const double mass = engine_->total_mass();
    d.total_mass = units_.physical_mass(mass);
    d.initial_mass = units_.physical_mass(initial_lattice_mass_);
    d.peak_velocity = units_.physical_velocity(engine_->peak_speed());
    d.peak_mach = engine_->peak_speed() * std::sqrt(3.0);
    d.active_cells = engine_->active_cells();
    d.finite = engine_->finite() && std::isfinite(mass);
    return d;
  }

  void evaluate_probes(const google::protobuf::RepeatedPtrField<scene::Probe>& probes,
                       std::vector<ProbeColumn>& out) const override {
    const int nx = units_.nx, ny = units_.ny;
    std::vector<double> fill;
    std::vector<CellType> types;
    if (!probes.empty()) {
      fill = engine_->fill_field();
      types = engine_->type_field();
    }
    for (const auto& probe : probes) {
      switch (probe.kind()) {
        case scene::FRONT_POSITION: {
          // Right edge of the furthest bottom-row cell at least half full,
          // so that a column of width a starts at x = a.
          int furthest = -1;
          for (int x = 0; x < nx; ++x)
            if (fill[static_cast<size_t>(x)] >= 0.5) furthest = x;
          const double front = units_.metres(furthest + 1.0);
          out.push_back({probe.name(), front});
          if (probe.reference_length() > 0)
            out.push_back({probe.name() + "_Z", front / probe.reference_length()});
          break;
        }
        case scene::WATER_DEPTH: {
          const int column =
              std::clamp(static_cast<int>(std::floor(probe.x() / units_.dx)), 0, nx - 1);
          const double h = units_.metres(column_surface_height(fill, types, nx, ny, column));
          out.push_back({probe.name(), h});
          out.push_back({probe.name() + "_H", units_.h0 > 0 ? h / units_.h0 : 0.0});
          break;
        }
        case scene::TOTAL_MASS:
          out.push_back({probe.name(), units_.physical_mass(engine_->total_mass())});
          break;
        case scene::MAX_VELOCITY:
          out.push_back({probe.name(), units_.physical_velocity(engine_->peak_speed())});
          out.push_back({probe.name() + "_mach", engine_->peak_speed() * std::sqrt(3.0)});
          break;
        default:
          break;
      }
    }
  }

  std::vector<std::pair<double, double>> surface_profile() const override {
    const std::vector<double> fill = engine_->fill_field();
    const std::vector<CellType> types = engine_->type_field();
    std::vector<std::pair<double, double>> profile;
    profile.reserve(static_cast<size_t>(units_.nx));
    for (int x = 0; x < units_.nx; ++x)
      profile.emplace_back(units_.metres(x + 0.5), units_.metres(column_surface_height(
                                                       fill, types, units_.nx, units_.ny, x)));
    return profile;
  }

  bool write_fields(const std::string& path) const override {
    const int nx = units_.nx, ny = units_.ny;
    const size_t n = static_cast<size_t>(nx) * ny;
    std::vector<double> density, ux, uy;
    engine_->macroscopic_fields(density, ux, uy);
    const std::vector<double> fill = engine_->fill_field();
    const std::vector<CellType> types = engine_->type_field();
    std::vector<uint8_t> type_codes(n);
    std::vector<double> pressure(n, 0.0);
    const double velocity_scale = units_.dx / units_.dt;
    // p = c_s^2 (rho - rho_A) in lattice units, times rho_ref (dx/dt)^2.
    const double pressure_scale = units_.rho_reference * velocity_scale * velocity_scale / 3.0;
    const double rho_a = engine_->config().atmospheric_density;
    for (size_t k = 0; k < n; ++k) {
      type_codes[k] = static_cast<uint8_t>(types[k]);
      ux[k] *= velocity_scale;
      uy[k] *= velocity_scale;
      if (density[k] > 0) pressure[k] = (density[k] - rho_a) * pressure_scale;
    }
    io::VtkImageData image({nx, ny, 1}, {0.0, 0.0, 0.0}, {units_.dx, units_.dx, units_.dx});
    image.cell_data().add_scalars("fill_fraction", fill);
    image.cell_data().add_scalars("cell_type", type_codes);
    image.cell_data().add_vectors("velocity", ux, uy);
    image.cell_data().add_scalars("pressure", pressure);
    return image.write(path);
  }

  bool write_snapshot_png(const std::string& path) const override {
    const int nx = units_.nx, ny = units_.ny;
    // At least 1 pixel per cell, and at most about 1600 pixels across.
    const int scale = std::clamp(1600 / std::max(nx, 1), 1, 8);
    io::RgbImage image(nx * scale, ny * scale, {236, 242, 248});
    const std::vector<double> fill = engine_->fill_field();
    const std::vector<CellType> types = engine_->type_field();
    const io::Rgb water{38, 104, 178};
    const io::Rgb sky{236, 242, 248};
    const io::Rgb surface{10, 40, 90};
    const io::Rgb obstacle{110, 110, 110};
    const io::Rgb grain{150, 105, 60};
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        const size_t k = static_cast<size_t>(y) * nx + x;
        io::Rgb colour = sky;
        switch (types[k]) {
          case CellType::kFluid:
            colour = water;
            break;
          case CellType::kInterface: {
            // Blend towards the water colour by the fill fraction, over a dark
            // outline so that the free surface reads as a line.
            const double t = std::clamp(fill[k], 0.0, 1.0);
            auto mix = [t](uint8_t a, uint8_t b) {
              return static_cast<uint8_t>(std::lround(a + t * (b - a)));
            };
            colour = {mix(surface.r, water.r), mix(surface.g, water.g), mix(surface.b, water.b)};
            break;
          }
          case CellType::kObstacle:
            colour = obstacle;
            break;
          case CellType::kGrain:
            colour = grain;
            break;
          default:
            break;
        }
        const int py = (ny - 1 - y) * scale;
        image.fill_rect(x * scale, py, (x + 1) * scale, py + scale, colour);
      }
    }
    return image.write_png(path);
  }

  void sample_fields(int stride, MonitorSample& out) const override {
    const std::vector<CellType> types = engine_->type_field();
    std::vector<uint8_t> codes(types.size());
    for (size_t k = 0; k < types.size(); ++k) codes[k] = static_cast<uint8_t>(types[k]);
    downsample_cells(engine_->fill_field(), codes, units_.nx, units_.ny, units_.dx, stride, out);
  }

  // Lattice loads to SI, with the buoyancy correction and the optional
  // two-step average.
  void collect_loads() {
    const auto& lattice = engine_->grain_loads();
    const double force_scale =
        units_.rho_reference * units_.dx * units_.dx * units_.dx / (units_.dt * units_.dt);
    const double torque_scale = force_scale * units_.dx;
    const double kappa = coupling_.hydraulic_radius_factor;
    for (size_t k = 0; k < bodies_.size(); ++k) {
      BodyLoad raw{lattice[k].fx * force_scale, lattice[k].fy * force_scale,
                   lattice[k].torque * torque_scale};
      if (coupling_.buoyancy_correction && kappa < 1) {
        const SolidBody& b = bodies_[k];
        const int column = static_cast<int>(std::floor(b.x / units_.dx));
        const double surface = units_.metres(engine_->surface_height(column));
        raw.fy += units_.rho_reference * units_.gravity * M_PI * b.radius * b.radius *
                  (1.0 - kappa * kappa) * submerged_fraction(b.y, b.radius, surface);
      }
      if (coupling_.average_two_steps && engine_->step_count() > 1) {
        loads_[k] = {0.5 * (raw.fx + previous_raw_[k].fx), 0.5 * (raw.fy + previous_raw_[k].fy),
                     0.5 * (raw.torque + previous_raw_[k].torque)};
      } else {
        loads_[k] = raw;
      }
      previous_raw_[k] = raw;
    }
  }

  std::vector<std::pair<std::string, std::string>> summary_facts() const override {
    const LbmConfig& c = engine_->config();
    const double mass = engine_->total_mass();
    const double drift =
        (mass - initial_lattice_mass_ - engine_->boundary_inflow()) / initial_lattice_mass_;
    const double mlups =
        wall_seconds_ > 0 ? static_cast<double>(engine_->total_cell_updates()) / wall_seconds_ / 1e6
                          : 0.0;
    std::vector<std::pair<std::string, std::string>> facts = {
        {"model", "lbm"},
        {"nx", std::to_string(c.nx)},
        {"ny", std::to_string(c.ny)},
        {"dx", format_number(units_.dx)},
        {"dt", format_number(units_.dt)},
        {"tau", format_number(c.tau)},
        {"operator", c.collision == CollisionKind::kBgk ? "bgk" : "trt"},
        {"trt_magic", format_number(c.trt_magic)},
        {"trt_max_tau_minus",
         c.trt_max_tau_minus > 0 ? format_number(c.trt_max_tau_minus) : "none"},
        {"smagorinsky", c.smagorinsky ? "true" : "false"},
        {"smagorinsky_constant", format_number(c.smagorinsky_constant)},
        {"precision", engine_->precision() == StoragePrecision::kFloat ? "float" : "double"},
        {"g_lattice", format_number(c.gravity)},
        {"mach", format_number(units_.mach)},
        {"steps", std::to_string(engine_->step_count())},
        {"fluid_wall_seconds", format_number(wall_seconds_)},
        {"mlups", format_number(mlups)},
        {"mass_drift", format_number(drift)},
        {"mass_ledger", format_number(engine_->mass_ledger())},
    };
    if (placed_) {
      facts.emplace_back("grains", std::to_string(bodies_.size()));
      facts.emplace_back("hydraulic_radius_factor",
                         format_number(coupling_.hydraulic_radius_factor));
      facts.emplace_back("buoyancy_correction", coupling_.buoyancy_correction ? "true" : "false");
      facts.emplace_back("grain_boundary",
                         c.grain_boundary == GrainBoundaryScheme::kInterpolatedBounceBack
                             ? "interpolated_bounce_back"
                             : "simple_bounce_back");
      facts.emplace_back("grain_force", coupling_.average_two_steps ? "average_two_steps" : "hold");
      facts.emplace_back("grain_wall_mass_lattice", format_number(engine_->grain_wall_mass()));
    }
    return facts;
  }

 private:
  // The runtime detector (issue 9). The peak speed comes with every step (a
  // NaN shows as inf); a full scan runs when it trips and every
  // runtime_scan_interval steps, since a negative density shows in no speed.
  // Throws RunFailure naming the step, the cell and the quantity.
  void check_health() const {
    const double max_mach = kGuardThresholds.runtime_max_mach;
    const int64_t step = engine_->step_count();
    const bool tripped =
        !(engine_->peak_speed() * std::sqrt(3.0) <= max_mach) || !engine_->finite();
    if (!tripped && step % kGuardThresholds.runtime_scan_interval != 0) return;
    const LbmEngine::HealthIssue issue = engine_->first_unhealthy_cell(max_mach);
    char where[160];
    std::snprintf(where, sizeof where, "the fluid became unstable at step %lld (t = %.6g s): ",
                  static_cast<long long>(step), static_cast<double>(step) * units_.dt);
    if (!issue.found) {
      if (engine_->finite()) return;  // the peak speed is that of the collision, a moment earlier
      throw RunFailure(std::string(where) + "the mass ledger is not finite (" +
                       format_number(engine_->mass_ledger()) + ")");
    }
    char cell[160];
    std::snprintf(cell, sizeof cell, "cell (x, y) = (%d, %d) at (%.6g m, %.6g m): ", issue.x,
                  issue.y, units_.metres(issue.x + 0.5), units_.metres(issue.y + 0.5));
    std::string what;
    if (issue.quantity == "mach") {
      what = "Mach number " + format_number(issue.value) + " above " + format_number(max_mach);
    } else if (std::isfinite(issue.value)) {
      what = issue.quantity + " " + format_number(issue.value) + " (lattice units) is not positive";
    } else {
      what = issue.quantity + " is not finite (" + format_number(issue.value) + ")";
    }
    throw RunFailure(std::string(where) + cell + what +
                     ". Fix: lower fluid.resolution.mach, raise the viscosity, or use TRT with "
                     "fluid.collision.smagorinsky (see docs/stability.md)");
  }

  LatticeUnits units_;
  std::unique_ptr<LbmEngine> engine_;
  double initial_lattice_mass_ = 0;
  double wall_seconds_ = 0;
  GrainCoupling coupling_;
  bool placed_ = false;
  std::vector<SolidBody> bodies_;
  std::vector<GrainDisc> discs_;
  std::vector<BodyLoad> loads_, previous_raw_;

 public:
  // The engine's state, then the compute time so far (for MLUPS over the run).
  std::string save_state() const override {
    io::StateWriter out;
    out.put(engine_->save_state());
    out.put(wall_seconds_);
    out.put(initial_lattice_mass_);
    out.put(placed_);
    out.put(bodies_);
    out.put(discs_);
    out.put(loads_);
    out.put(previous_raw_);
    return out.take();
  }
  void restore_state(const std::string& bytes) override {
    io::StateReader in(bytes, "LBM model restore_state");
    std::string engine_bytes;
    in.get(engine_bytes);
    in.get(wall_seconds_);
    in.get(initial_lattice_mass_);
    in.get(placed_);
    in.get(bodies_);
    in.get(discs_);
    in.get(loads_);
    in.get(previous_raw_);
    if (!in.done()) in.fail("trailing bytes in the");
    engine_->restore_state(engine_bytes);
  }
};

}  // namespace

LbmConfig lbm_config_from_scene(const scene::Scene& scene, const LatticeUnits& units) {
  LbmConfig c;
  c.nx = units.nx;
  c.ny = units.ny;
  c.tau = units.tau;
  const auto& collision = scene.fluid().collision();
  c.collision = collision.op() == scene::BGK ? CollisionKind::kBgk : CollisionKind::kTrt;
  c.trt_magic = collision.has_trt_magic() ? collision.trt_magic() : 0.25;
  c.trt_max_tau_minus = collision.has_trt_max_tau_minus() ? collision.trt_max_tau_minus() : 0.0;
  c.smagorinsky = collision.smagorinsky();
  c.smagorinsky_constant =
      collision.has_smagorinsky_constant() ? collision.smagorinsky_constant() : 0.1;
  c.gravity = units.g_lattice;
  if (scene.coupling().boundary() == scene::INTERPOLATED_BOUNCE_BACK)
    c.grain_boundary = GrainBoundaryScheme::kInterpolatedBounceBack;
  const auto& domain = scene.domain();
  c.left = boundary_of(domain.left());
  c.right = boundary_of(domain.right());
  c.bottom = boundary_of(domain.bottom());
  c.top = boundary_of(domain.top());
  if (domain.left().kind() == scene::VELOCITY_INLET) {
    c.inlet_velocity = units.lattice_velocity(domain.left().velocity());
    c.inlet_parabolic = domain.left().profile() == scene::PARABOLIC;
  }
  return c;
}

std::vector<double> initial_fill_from_scene(const scene::Scene& scene, const LatticeUnits& units) {
  const int nx = units.nx, ny = units.ny;
  std::vector<double> fill(static_cast<size_t>(nx) * ny, 0.0);
  const bool wave = scene.fluid().has_surface_wave();
  const double wave_amplitude = wave ? scene.fluid().surface_wave().amplitude() / units.dx : 0.0;
  const double wave_number =
      wave ? 2.0 * std::numbers::pi * units.dx / scene.fluid().surface_wave().wavelength() : 0.0;
  // The lattice spans a whole number of cells, so its edges can lie up to half
  // a cell from the domain's. A box edge on a domain edge means "up to the
  // wall": it goes to the lattice's edge. Taken literally it left a sliver of
  // air along the wall (0.8 of a column at the collapse scenes' right wall at
  // 8 cells per diameter) whose collapse sent a wave of its own into the tank.
  const double length = scene.domain().length() / units.dx;
  const double height = scene.domain().height() / units.dx;
  auto snap = [](double edge, double domain_edge, int lattice_edge) {
    return std::abs(edge - domain_edge) < 0.5 ? static_cast<double>(lattice_edge) : edge;
  };
  for (const auto& box : scene.fluid().water()) {
    // Box edges in cells; each cell gets the area it shares with the box.
    const double x0 = snap(box.x0() / units.dx, length, nx);
    const double x1 = snap(box.x1() / units.dx, length, nx);
    const double y0 = box.y0() / units.dx;
    const double box_top = snap(box.y1() / units.dx, height, ny);
    const int ix0 = std::max(0, static_cast<int>(std::floor(x0)));
    const int ix1 = std::min(nx, static_cast<int>(std::ceil(x1)));
    const int iy0 = std::max(0, static_cast<int>(std::floor(y0)));
    // The wave's crest is the box's highest row.
    const int iy1 = std::min(ny, static_cast<int>(std::ceil(box_top + wave_amplitude)));
    for (int y = iy0; y < iy1; ++y) {
      for (int x = ix0; x < ix1; ++x) {
        // The surface is taken at the column's centre: a column's water is
        // then its mean depth to second order in k dx.
        const double y1 = box_top + wave_amplitude * std::cos(wave_number * (x + 0.5));
        const double cover_y = std::min(y1, y + 1.0) - std::max(y0, static_cast<double>(y));
        if (cover_y <= 0) continue;
        const double cover_x = std::min(x1, x + 1.0) - std::max(x0, static_cast<double>(x));
        if (cover_x <= 0) continue;
        double& f = fill[static_cast<size_t>(y) * nx + x];
        f = std::min(1.0, f + cover_x * cover_y);
      }
    }
  }
  return fill;
}

double column_surface_height(const std::vector<double>& fill, const std::vector<CellType>& types,
                             int nx, int ny, int column) {
  return column_height_function(ny, [&](int y) {
    const size_t k = static_cast<size_t>(y) * nx + column;
    return std::pair{types[k], fill[k]};
  });
}

std::unique_ptr<FluidModel> make_lbm_model(const scene::Scene& scene, const LatticeUnits& units) {
  return std::make_unique<LbmFluidModel>(scene, units);
}

}  // namespace cosim::fluid
