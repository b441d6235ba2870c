// Rotation under friction torque: a disc launched sliding without spin ends
// up rolling. Momentum balance about the contact point gives the rolling
// speed v0/(1 + I/(m r^2)) = 2/3 v0 for a uniform disc, whatever mu and beta.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_engine.h"
#include "grain_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kDensity = 2500.0;

GrainEngineConfig rolling_config() {
  GrainEngineConfig config;
  config.contact = {.k_n = 1e5, .alpha = 0.3, .beta = 0.5, .mu = 0.4};
  config.box2d_reference_radius = kRadius;
  return config;
}

// Reference: v_final = 2/3 v0 and omega = -v_final/r (rolling to +x, clockwise).
// Measured: the DEM to round-off (8e-14; tolerance 1e-11 for another
// compiler's rounding), Box2D -0.34% in v and +0.50% in omega r / v (its
// solver's iterations in single precision; tolerance 1%).
void expect_rolls(const std::string& engine_name, double tolerance) {
  auto engine = make_grain_engine(engine_name, rolling_config());
  engine->add_wall({-0.1, 0, 1.0, 0});
  const double mass = kDensity * std::numbers::pi * kRadius * kRadius;
  const double rest = engine_name == "dem" ? kRadius - mass * 9.81 / 1e5 : kRadius;
  const double v0 = 0.2;
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = rest, .vx = v0});
  // Sliding stops after v0/(3 mu g) = 17 ms; run 0.1 s.
  engine->advance(0.1, engine_name == "dem" ? 20000 : 1000);
  const BodyStates s = engine->states();
  std::printf("%s rolling: relative errors v %.2e, omega*r/v %.2e\n", engine_name.c_str(),
              s.vx[0] / (2.0 / 3.0 * v0) - 1, -s.omega[0] * kRadius / s.vx[0] - 1);
  std::printf("%s rolling: v=%.6f (expected %.6f) omega*r=%.6f\n", engine_name.c_str(), s.vx[0],
              2.0 / 3.0 * v0, s.omega[0] * kRadius);
  EXPECT_NEAR(s.vx[0] / (2.0 / 3.0 * v0), 1.0, tolerance);
  EXPECT_NEAR(-s.omega[0] * kRadius / s.vx[0], 1.0, tolerance);
}

TEST(Rolling, DemDiscOnFloorEndsRollingAtTwoThirds) {
  expect_rolls("dem", 1e-11);
}
TEST(Rolling, Box2dDiscOnFloorEndsRollingAtTwoThirds) {
  expect_rolls("box2d", 0.01);
}

// Disc-disc contacts: a small disc pressed against a disc 10^6 times heavier
// (no gravity; an external load holds it on) and launched tangentially also
// ends rolling at 2/3 of its launch speed (reference as above). Measured:
// slip -6.7e-5, speed +7.2e-4 (the arc and the load's re-aiming every 50
// steps); tolerances 2e-4 and 2e-3.
TEST(Rolling, DemDiscOnHeavyDiscEndsRollingAtTwoThirds) {
  GrainEngineConfig config = rolling_config();
  config.gravity = 0;
  DemEngine engine(config);
  const double big = 50 * kRadius;
  engine.add_disc({.radius = big, .mass = 1e6, .x = 0, .y = 0});
  const double mass = kDensity * std::numbers::pi * kRadius * kRadius;
  const double load = mass * 9.81;
  engine.add_disc({.radius = kRadius,
                   .density = kDensity,
                   .x = 0,
                   .y = big + kRadius - load / 1e5,
                   .vx = 0.05});
  // The load points at the big disc's centre, re-aimed every 50 steps, so that
  // it has no tangential part to speed the disc up along the arc.
  for (int chunk = 0; chunk < 80; ++chunk) {
    const BodyStates now = engine.states();
    const double distance = std::hypot(now.x[1], now.y[1]);
    engine.set_external_load(1, -load * now.x[1] / distance, -load * now.y[1] / distance, 0);
    engine.advance(0.02 / 80, 50);
  }
  const BodyStates s = engine.states();
  // Over 0.02 s the small disc travels a small arc of the big one; measure the
  // tangential speed and spin about its own centre.
  const double phi = std::atan2(s.x[1], s.y[1]);
  const double tangential = s.vx[1] * std::cos(phi) - s.vy[1] * std::sin(phi);
  // Rolling without slip: the contact point is still, v_t + omega*r = 0.
  std::printf("dem disc-disc: v_t=%.6f omega*r=%.6f, relative errors %.2e (slip) %.2e (speed)\n",
              tangential, s.omega[1] * kRadius, -s.omega[1] * kRadius / tangential - 1,
              tangential / (2.0 / 3.0 * 0.05) - 1);
  EXPECT_NEAR(-s.omega[1] * kRadius / tangential, 1.0, 2e-4);
  EXPECT_NEAR(tangential / (2.0 / 3.0 * 0.05), 1.0, 2e-3);
}

}  // namespace
}  // namespace cosim::grain
