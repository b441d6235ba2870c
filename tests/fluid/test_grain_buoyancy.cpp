// Grains held fixed in a tank at rest: the
// pressure field buoys the rasterised disc. The hydrostatic force on a body
// is rho_f g times its volume (Archimedes); on the lattice the body is the
// set of grain cells, so the force must match rho g N_cells (1%), and
// N_cells approaches pi r^2 as the disc is resolved (about 1% at
// r = 10 cells).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fluid_model.h"
#include "free_surface_lbm.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

struct BuoyancyResult {
  double force_y = 0;       // mean over the last steps, lattice units
  double raster_force = 0;  // rho g N_cells at the disc's depth
  double circle_force = 0;  // rho g pi R^2
  int grain_cells = 0;
  double mass_drift = 0;
};

// A tank of width 6R and depth 8R, a disc of radius R centred 3R below the
// surface, at rest; tau and gravity keep the hydrostatic variation at 1%.
BuoyancyResult fixed_disc_in_tank(double radius, CollisionKind op, double offset = 0.3) {
  const int nx = static_cast<int>(std::ceil(6 * radius));
  const int depth = static_cast<int>(std::ceil(8 * radius));
  const int ny = depth + 4;
  auto engine = lbm_test::still_tank(nx, ny, depth, 0.8, op);
  const LbmConfig& config = engine->config();
  GrainDisc disc;
  // Off the cell grid, so that the staircase is not symmetric.
  disc.x = 0.5 * nx + offset;
  disc.y = depth - 3 * radius + 0.5 * offset;
  disc.radius = radius;
  engine->set_grains({disc}, true);
  const double mass0 = engine->total_mass();

  BuoyancyResult r;
  for (const CellType t : engine->type_field()) r.grain_cells += t == CellType::kGrain;
  const int steps = 3000, averaged = 500;
  for (int s = 0; s < steps; ++s) {
    engine->step();
    if (s >= steps - averaged) r.force_y += engine->grain_loads()[0].fy / averaged;
  }
  const double rho = std::exp(3.0 * config.gravity * (depth - disc.y));
  r.raster_force = rho * config.gravity * r.grain_cells;
  r.circle_force = rho * config.gravity * std::numbers::pi * radius * radius;
  r.mass_drift = engine->total_mass() / mass0 - 1;
  std::printf("R=%.1f %s: Fy=%.6e raster=%.6e (%d cells) circle=%.6e -> %+.3f%% / %+.3f%%\n",
              radius, op == CollisionKind::kBgk ? "bgk" : "trt", r.force_y, r.raster_force,
              r.grain_cells, r.circle_force, 100 * (r.force_y / r.raster_force - 1),
              100 * (r.force_y / r.circle_force - 1));
  return r;
}

TEST(GrainBuoyancy, FixedDiscFeelsArchimedesOnItsRasterisedArea) {
  for (const CollisionKind op : {CollisionKind::kBgk, CollisionKind::kTrt}) {
    for (const double radius : {5.0, 10.0}) {
      const BuoyancyResult r = fixed_disc_in_tank(radius, op);
      // Archimedes on the rasterised area: measured +1.9e-5 (R = 5) and
      // +8e-6 (R = 10), the pressure's variation over a cell against its
      // value at the centre; 5e-5 is 2.7 times the larger.
      EXPECT_NEAR(r.force_y / r.raster_force, 1.0, 5e-5) << "R = " << radius;
      EXPECT_LT(std::abs(r.mass_drift), 1e-12);
    }
  }
}

TEST(GrainBuoyancy, ApproachesTheCircleAsResolutionGrows) {
  const BuoyancyResult coarse = fixed_disc_in_tank(2.5, CollisionKind::kTrt);
  const BuoyancyResult fine = fixed_disc_in_tank(10.0, CollisionKind::kTrt);
  // Archimedes on the disc: the staircase's area error, +0.27% at 20 cells
  // per diameter for this offset (-3.2% at 5); within 0.6%, and closer than
  // at 5 cells per diameter.
  EXPECT_NEAR(fine.force_y / fine.circle_force, 1.0, 0.006);
  EXPECT_LT(std::abs(fine.force_y / fine.circle_force - 1),
            std::abs(coarse.force_y / coarse.circle_force - 1));
}

// With kappa = 0.7 the pressure field buoys only the
// reduced disc; the buoyancy correction adds rho_f g pi r^2 (1 - kappa^2)
// and the submerged weight (weight minus hydrodynamic force) must then match
// that at kappa = 1 within 1%. SI, through the fluid model: a glass disc of
// r = 2 mm held in a 20 mm deep tank at 10 cells per mm (r = 20 cells, so
// kappa r = 14 cells and the staircase is under 1%).
double submerged_weight(double kappa, bool correction) {
  const scene::Scene scene = lbm_test::parse_scene(R"(
name: "held_grain"
domain { length: 0.02 height: 0.025 left { kind: FREE_SLIP } right { kind: FREE_SLIP }
         bottom { kind: FREE_SLIP } top { kind: FREE_SLIP } }
fluid { model: LBM density: 1000 kinematic_viscosity: 1e-5 h0: 0.02
        water { x0: 0 x1: 0.02 y0: 0 y1: 0.02 }
        resolution { cells_per_reference: 10 reference_length: 0.001 mach: 0.1
                     peak_velocity: 0.5 }
        collision { op: TRT } }
)");
  const LatticeUnits units = derive_lattice_units(scene);
  auto model = make_fluid_model(scene, units);
  GrainCoupling coupling;
  coupling.hydraulic_radius_factor = kappa;
  coupling.buoyancy_correction = correction;
  model->set_grain_coupling(coupling);
  const double r = 0.002, rho_s = 2500;
  const SolidBody grain{0.01013, 0.01007, 0, 0, 0, r};
  model->set_bodies({grain});
  std::vector<BodyLoad> loads;
  double fy = 0;
  const int steps = 600, averaged = 200;
  for (int s = 0; s < steps; ++s) {
    model->set_bodies({grain});
    model->step();
    model->body_loads(loads);
    if (s >= steps - averaged) fy += loads[0].fy / averaged;
  }
  const double weight = rho_s * units.gravity * std::numbers::pi * r * r;
  std::printf("kappa %.2f correction %s: hydrodynamic %.6e N/m, submerged weight %.6e N/m\n", kappa,
              correction ? "on" : "off", fy, weight - fy);
  return weight - fy;
}

TEST(GrainBuoyancy, KappaCorrectionRestoresTheSubmergedWeight) {
  const double full = submerged_weight(1.0, true);
  const double corrected = submerged_weight(0.7, true);
  const double uncorrected = submerged_weight(0.7, false);
  // Within 1% of kappa = 1 (measured +0.30%: the reduced disc's staircase
  // at kappa r = 14 cells; 1% is the requirement the correction is held to).
  EXPECT_NEAR(corrected / full, 1.0, 0.01);
  // Without the correction the grain is too heavy by the missing buoyancy
  // rho_f g pi r^2 (1 - kappa^2), 34% of this submerged weight. Measured
  // +0.22% from that; within 0.5%.
  // rho_f and g: the scene's density and the default gravity.
  const double missing = 1000 * 9.81 * std::numbers::pi * 0.002 * 0.002 * (1 - 0.7 * 0.7);
  EXPECT_NEAR(uncorrected / (full + missing), 1.0, 0.005);
}

}  // namespace
}  // namespace cosim::fluid
