#include "scene_setup.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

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

ShallowWater1D::Boundary shallow_water_boundary_of(const scene::Wall& wall, const char* side) {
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

}  // namespace

LatticeUnits fluid_units_from_scene(const scene::Scene& scene) {
  LatticeUnits units;
  if (scene.fluid().model() != scene::SHALLOW_WATER) units = derive_lattice_units(scene);
  units.gravity = scene_gravity(scene);
  units.h0 = scene.fluid().h0();
  units.rho_reference = scene.fluid().density();
  return units;
}

GrainCoupling grain_coupling_from_scene(const LoadedScene& loaded) {
  GrainCoupling coupling;
  coupling.hydraulic_radius_factor = derive_parameters(loaded).hydraulic_radius_factor;
  const auto& c = loaded.scene.coupling();
  coupling.buoyancy_correction = !c.has_buoyancy_correction() || c.buoyancy_correction();
  coupling.average_two_steps = c.force() != scene::HOLD;
  return coupling;
}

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
  c.smagorinsky_constant = collision.has_smagorinsky_constant()
                               ? collision.smagorinsky_constant()
                               : kGuardThresholds.default_smagorinsky_constant;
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

StoragePrecision lbm_precision_from_scene(const scene::Scene& scene) {
  return scene.fluid().precision() == scene::FLOAT ? StoragePrecision::kFloat
                                                   : StoragePrecision::kDouble;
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

ShallowWater1D shallow_water_from_scene(const scene::Scene& scene) {
  ShallowWater1D solver(scene.fluid().shallow_water_cells(), scene.domain().length(),
                        scene_gravity(scene));
  solver.set_boundaries(shallow_water_boundary_of(scene.domain().left(), "left"),
                        shallow_water_boundary_of(scene.domain().right(), "right"));
  const int n = solver.cells();
  std::vector<double> depth(static_cast<size_t>(n), 0.0), velocity(depth.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    const double x = solver.cell_centre(i);
    for (const auto& box : scene.fluid().water())
      if (x >= box.x0() && x < box.x1()) depth[i] = std::max(depth[i], box.y1());
  }
  solver.set_state(depth, velocity);
  return solver;
}

double shallow_water_h0(const scene::Scene& scene, const ShallowWater1D& solver) {
  const double max_depth = *std::max_element(solver.depth().begin(), solver.depth().end());
  const double h0 = scene.fluid().h0() > 0 ? scene.fluid().h0() : max_depth;
  if (!(h0 > 0)) throw std::invalid_argument("fluid: the shallow-water scene holds no water");
  return h0;
}

double shallow_water_peak_speed(const scene::Scene& scene, double gravity, double h0) {
  const auto& resolution = scene.fluid().resolution();
  return resolution.has_peak_velocity() && resolution.peak_velocity() > 0
             ? resolution.peak_velocity()
             : 2 * std::sqrt(gravity * h0);
}

}  // namespace cosim::fluid
