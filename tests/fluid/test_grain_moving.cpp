// Moving grains as boundaries.
//
// 3. Galilean invariance: a disc moving at U through still fluid and fluid
//    moving at -U past the same disc held fixed are the same flow seen from
//    two frames. The drag, averaged over whole cell crossings, must agree;
//    that is what Wen et al.'s (2014) correction of the momentum
//    exchange and the momentum of covered and refilled cells are for.
// 4. Displaced volume: a disc pushed slowly into a still tank raises the mean
//    free surface by its submerged (rasterised) area over the tank width,
//    with the total water mass conserved within 1e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "free_surface_lbm.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

// Mean drag over `crossings` cell crossings after `skip` crossings.
double mean_drag(bool disc_moves, GrainBoundaryScheme scheme, double speed) {
  LbmConfig config;
  config.nx = 192;
  config.ny = 96;
  config.tau = 0.65;
  config.collision = CollisionKind::kTrt;
  config.left = config.right = config.bottom = config.top = BoundaryKind::kPeriodic;
  config.grain_boundary = scheme;
  config.threads = 1;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, disc_moves ? 0.0 : -speed, 0.0);
  GrainDisc disc;
  disc.x = 60.3;
  disc.y = 48.2;
  disc.radius = 8.0;
  disc.vx = disc_moves ? speed : 0.0;
  engine->set_grains({disc}, true);
  const int per_crossing = static_cast<int>(std::lround(1.0 / speed));
  const int skip = 10, crossings = 30;
  double sum = 0;
  for (int s = 0; s < (skip + crossings) * per_crossing; ++s) {
    if (disc_moves) {
      disc.x += speed;
      engine->set_grains({disc}, false);
    }
    engine->step();
    if (s >= skip * per_crossing) sum += engine->grain_loads()[0].fx;
  }
  EXPECT_TRUE(engine->finite());
  return sum / (crossings * per_crossing);
}

void expect_galilean_invariance(GrainBoundaryScheme scheme, const char* name) {
  const double speed = 0.02;
  const double moving = mean_drag(true, scheme, speed);
  const double fixed = mean_drag(false, scheme, speed);
  std::printf("%s: drag moving disc %.6e, fixed disc in moving fluid %.6e, ratio %.4f\n", name,
              moving, fixed, moving / fixed);
  ASSERT_LT(fixed, 0.0);  // the flow pushes the disc along -x in both frames
  // Galilean invariance: the same drag in both frames. Measured +0.09%
  // (simple) and +0.08% (interpolated); within 0.25%.
  EXPECT_NEAR(moving / fixed, 1.0, 0.0025);
}

TEST(GrainMoving, DragIsGalileanInvariantSimpleBounceBack) {
  expect_galilean_invariance(GrainBoundaryScheme::kSimpleBounceBack, "simple");
}
TEST(GrainMoving, DragIsGalileanInvariantInterpolatedBounceBack) {
  expect_galilean_invariance(GrainBoundaryScheme::kInterpolatedBounceBack, "interpolated");
}

// Mean elevation of the free surface over the columns farther than
// `exclusion` from x_c: where the disc entered, the splash leaves sub-cell
// pockets of gas under the surface that the free-surface model keeps (they
// hold no atmospheric link to close them), which bias the local elevation
// of the topmost interface cell upwards by a few percent of the displaced
// volume. Outside, the surface is clean.
double far_field_surface(const LbmEngine& engine, double x_c, double exclusion) {
  double sum = 0;
  int count = 0;
  for (int x = 0; x < engine.config().nx; ++x) {
    if (std::abs(x + 0.5 - x_c) <= exclusion) continue;
    sum += engine.surface_height(x);
    ++count;
  }
  return sum / count;
}

TEST(GrainMoving, DiscPushedIntoATankRaisesTheSurfaceByItsVolume) {
  // 24 cells per diameter, in a tank 12 r wide and 5 r deep.
  const int nx = 144, depth = 60, ny = depth + 32;
  const double radius = 12.0;
  auto engine = lbm_test::still_tank(nx, ny, depth, 0.7, CollisionKind::kTrt);
  // The disc starts in the air just above the surface and is pushed down at
  // a slow, constant speed until its top is 1.5 R under the still level.
  GrainDisc disc;
  disc.x = 0.5 * nx + 0.37;
  disc.y = depth + radius + 1.0;
  disc.radius = radius;
  disc.vy = -0.004;  // Froude number 0.05 on sqrt(g h)
  engine->set_grains({disc}, true);
  const double mass0 = engine->total_mass();
  const double level0 = far_field_surface(*engine, disc.x, 2 * radius);
  const double end_y = depth - 2.5 * radius;
  int steps = 0;
  while (disc.y + disc.vy > end_y) {
    disc.y += disc.vy;
    engine->set_grains({disc}, false);
    engine->step();
    ++steps;
  }
  // Held still while the surface settles.
  disc.vy = 0;
  engine->set_grains({disc}, false);
  // Held still; the surface level is averaged over the sloshing that the
  // entry started (the tank's first mode has a period of 2 L / sqrt(g h)).
  const int rest = 2000, averaged = 8000;
  double level_sum = 0;
  int samples = 0;
  for (int s = 0; s < rest + averaged; ++s) {
    engine->step();
    if (s >= rest && s % 10 == 0) {
      level_sum += far_field_surface(*engine, disc.x, 2 * radius);
      ++samples;
    }
  }
  ASSERT_TRUE(engine->finite());

  int grain_cells = 0;
  for (const CellType t : engine->type_field()) grain_cells += t == CellType::kGrain;
  const double rise = level_sum / samples - level0;
  const double expected = static_cast<double>(grain_cells) / nx;
  const double drift = engine->total_mass() / mass0 - 1;
  std::printf(
      "pushed %d steps; far-field rise %.5f cells, expected %.5f (%d cells / %d): "
      "%+.2f%%; mass drift %.2e, ledger %.3e, wall mass %.3e\n",
      steps, rise, expected, grain_cells, nx, 100 * (rise / expected - 1), drift,
      engine->mass_ledger(), engine->grain_wall_mass());
  // Reference: the displaced volume (Archimedes), the rasterised disc's area
  // over the tank width. Measured -0.10% here; the error grows with the
  // entry speed (splash pockets under the surface: -0.05% and +0.22% at
  // r = 8 cells for entry speeds 0.004 and 0.008 cells per step, +1.64% at
  // r = 12 and 0.008). Within 0.3% at this speed.
  EXPECT_GT(rise / expected, 1.0 - 0.003);
  EXPECT_LT(rise / expected, 1.0 + 0.003);
  // Mass within 1e-10 relative, the requirement; the drift is round-off
  // (measured -1.3e-14), whose size the compiler and the step count set.
  EXPECT_LT(std::abs(drift), 1e-10);
}

}  // namespace
}  // namespace cosim::fluid
