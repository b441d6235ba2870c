// Grains held fixed in a tank at rest (issue 5, validations 5 and 5b): the
// pressure field buoys the rasterised disc. The hydrostatic force on a body
// is rho_f g times its volume (Archimedes); on the lattice the body is the
// set of grain cells, so the force must match rho g N_cells (1%), and
// N_cells approaches pi r^2 as the disc is resolved (GUIDE: about 1% at
// r = 10 cells).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "free_surface_lbm.h"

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
  LbmConfig config;
  config.nx = nx;
  config.ny = ny;
  config.tau = 0.8;
  config.collision = op;
  config.gravity = 0.01 / (3.0 * depth);  // 3 g h = 1%
  config.left = config.right = config.bottom = config.top = BoundaryKind::kFreeSlip;
  config.threads = 1;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  std::vector<double> fill(static_cast<size_t>(nx) * ny, 0.0);
  for (int y = 0; y < depth; ++y)
    for (int x = 0; x < nx; ++x) fill[static_cast<size_t>(y) * nx + x] = 1.0;
  engine->initialise(fill, {});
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
      // Issue 5 validation 5: rho_f g times the rasterised area, within 1%.
      EXPECT_NEAR(r.force_y / r.raster_force, 1.0, 0.01) << "R = " << radius;
      EXPECT_LT(std::abs(r.mass_drift), 1e-12);
    }
  }
}

TEST(GrainBuoyancy, ApproachesTheCircleAsResolutionGrows) {
  const BuoyancyResult coarse = fixed_disc_in_tank(2.5, CollisionKind::kTrt);
  const BuoyancyResult fine = fixed_disc_in_tank(10.0, CollisionKind::kTrt);
  // Issue 5 validation 5: within 1% of rho g pi r^2 at 20 cells per diameter,
  // and closer than at 5 cells per diameter.
  EXPECT_NEAR(fine.force_y / fine.circle_force, 1.0, 0.01);
  EXPECT_LT(std::abs(fine.force_y / fine.circle_force - 1),
            std::abs(coarse.force_y / coarse.circle_force - 1));
}

}  // namespace
}  // namespace cosim::fluid
