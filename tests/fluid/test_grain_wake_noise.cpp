// The collapse scenes' blow-up in small (spl09 went unstable at
// T = 1.89 with Smagorinsky constant 0.1). A disc of the hydraulic radius of
// spl09's fastest grain (2.71 cells) is towed, rolling, at that grain's speed
// before the blow-up (0.064 cells/step, 0.008 rad/step) through water at
// rest, at the scenes' tau (0.50277, water at 8 cells per diameter, Mach 0.1
// on 0.5 m/s), TRT with Smagorinsky. Each cell the disc covers or uncovers
// kicks the lattice; this close to tau = 1/2 the kick's non-equilibrium part
// flips sign every step and decays by about 1% per step, so the wake fills
// with a period-2 oscillation whose speed exceeds the disc's own.
//
// Reference: in the lab frame the fluid round a translating, rotating disc
// moves no faster than the disc's surface, |U| + omega r = 1.36 U here (the
// potential flow round a translating cylinder peaks at U on its surface; the
// viscous wake is slower). The scenes' constant must hold the largest fluid
// speed, averaged over the second half of the run, within 10% of that (the
// staircase surface and the refills' own noise): 1.50 U. Measured: 1.42 U at
// C = 0.2 (4.4% over the surface speed), 1.73 U at C = 0.1 (the constant
// spl09 blew up with; in its wake the peak reached 5 U).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "free_surface_lbm.h"

namespace cosim::fluid {
namespace {

constexpr double kTowSpeed = 0.064;  // cells per step
constexpr double kSpin = 0.008;      // radians per step
constexpr double kRadius = 2.71;     // cells

// Mean over the last half of the run of the largest fluid speed, over the tow speed.
double mean_peak_over_tow_speed(double smagorinsky_constant) {
  LbmConfig config;
  config.nx = 256;
  config.ny = 64;
  config.tau = 0.5027712812921102;  // scenes/collapse/*.pbtxt (summary.json fluid.tau)
  config.collision = CollisionKind::kTrt;
  config.smagorinsky = true;
  config.smagorinsky_constant = smagorinsky_constant;
  config.left = config.right = BoundaryKind::kPeriodic;
  config.bottom = config.top = BoundaryKind::kNoSlip;
  config.threads = 1;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise_uniform(1.0, 0.0, 0.0);
  GrainDisc disc;
  disc.x = 30.3;
  disc.y = 6.2;
  disc.radius = kRadius;
  disc.vx = kTowSpeed;
  disc.vy = 0.22 * kTowSpeed;  // from 3.5 cells over the bottom wall up to the top and back
  disc.omega = kSpin;
  engine->set_grains({disc}, true);
  const int steps = 6000;
  double sum = 0;
  for (int s = 0; s < steps; ++s) {
    disc.x += disc.vx;
    disc.y += disc.vy;
    if (disc.y > 50 || disc.y < 6) disc.vy = -disc.vy;
    engine->set_grains({disc}, false);
    engine->step();
    if (!engine->finite()) return HUGE_VAL;
    if (s >= steps / 2) sum += engine->peak_speed();
  }
  return sum / (steps - steps / 2) / kTowSpeed;
}

TEST(GrainWakeNoise, ScenesSmagorinskyConstantKeepsTheWakeAtTheDiscsSpeed) {
  const double surface_speed = (kTowSpeed * std::hypot(1.0, 0.22) + kSpin * kRadius) / kTowSpeed;
  const double scenes = mean_peak_over_tow_speed(0.2);  // scenes/collapse/*.pbtxt
  const double before = mean_peak_over_tow_speed(0.1);  // the constant spl09 blew up with
  std::printf("largest fluid speed / tow speed: C = 0.2 %.3f, C = 0.1 %.3f (surface %.3f)\n",
              scenes, before, surface_speed);
  EXPECT_LT(scenes, 1.1 * surface_speed);  // 10%: 2.3 times the measured 4.4%
  EXPECT_LT(scenes, before);               // the constant is what damps the wake
}

}  // namespace
}  // namespace cosim::fluid
