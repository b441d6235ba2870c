// The Box2D adapter: restitution mapping, scaling, save/restore.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "box2d_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kDensity = 2500.0;

// Head-on collision of two equal discs without gravity at a closing speed of
// v_rel m/s; returns -v_rel(after)/v_rel(before).
double box2d_restitution(double alpha, double closing_speed) {
  GrainEngineConfig config;
  config.gravity = 0;
  config.contact.alpha = alpha;
  config.contact.mu = 0;
  config.box2d_reference_radius = kRadius;
  Box2dEngine engine(config);
  const double v = 0.5 * closing_speed;
  engine.add_disc({.radius = kRadius, .density = kDensity, .x = -1.2 * kRadius, .vx = v});
  engine.add_disc({.radius = kRadius, .density = kDensity, .x = 1.2 * kRadius, .vx = -v});
  const double time = 20 * kRadius / closing_speed;
  engine.advance(time, 400);
  const BodyStates s = engine.states();
  return -(s.vx[1] - s.vx[0]) / (-closing_speed);
}

// Reference: the requested e = exp(-pi*alpha/sqrt(1 - alpha^2)), at 0.2 m/s
// closing speed = 200 units/s, well above Box2D's restitution threshold of
// 1 unit/s. The error left is that of Box2D's single
// precision (measured 7e-8 at worst): within 5e-7, four float ulps.
TEST(Box2dRestitution, MatchesRequestedAboveVelocityThreshold) {
  for (double alpha : {0.05, 0.2, 0.5}) {
    const double expected = std::exp(-std::numbers::pi * alpha / std::sqrt(1 - alpha * alpha));
    const double measured = box2d_restitution(alpha, 0.2);
    std::printf("box2d alpha=%.2f e_measured=%.5f e_requested=%.5f (relative error %.2e)\n", alpha,
                measured, expected, measured / expected - 1);
    EXPECT_NEAR(measured / expected, 1.0, 5e-7) << "alpha = " << alpha;
  }
}

// Documented limitation: below 1 unit/s (here 0.5 mm/s closing speed at
// 1000 units/m) Box2D applies no restitution at all.
TEST(Box2dRestitution, NoBounceBelowVelocityThreshold) {
  const double measured = box2d_restitution(0.05, 0.5e-3);
  std::printf("box2d below threshold e=%.5f\n", measured);
  EXPECT_LT(measured, 0.05);
}

TEST(Box2dScaling, MeanRadiusBecomesHalfAUnit) {
  GrainEngineConfig config;
  config.box2d_reference_radius = 0.6e-3;
  Box2dEngine engine(config);
  EXPECT_DOUBLE_EQ(engine.length_scale() * 0.6e-3, 0.5);
  EXPECT_EQ(engine.critical_time_step(), 0.0);
}

// Save/restore keeps positions and velocities to float precision; the contact
// cache is lost, so the continuation is close but not bit-identical.
TEST(Box2dCheckpoint, RestoresPositionsAndVelocities) {
  GrainEngineConfig config;
  config.box2d_reference_radius = kRadius;
  Box2dEngine engine(config);
  engine.add_wall({0, 0, 0.02, 0});
  for (int k = 0; k < 10; ++k) {
    engine.add_disc({.radius = kRadius, .density = kDensity, .x = 1.5e-3 * k + 1e-3, .y = 2e-3});
  }
  engine.advance(0.02, 20);
  const std::string checkpoint = engine.save_state();
  const BodyStates saved = engine.states();
  engine.advance(0.05, 50);
  engine.restore_state(checkpoint);
  const BodyStates restored = engine.states();
  for (std::size_t i = 0; i < saved.size(); ++i) {
    EXPECT_NEAR(restored.x[i], saved.x[i], 1e-9);
    EXPECT_NEAR(restored.y[i], saved.y[i], 1e-9);
    EXPECT_NEAR(restored.vy[i], saved.vy[i], 1e-9);
  }
}

// Deterministic stepping: two identical worlds fed the same calls end in
// bit-identical states (reference: each other).
TEST(Box2dDeterminism, IdenticalRunsGiveIdenticalStates) {
  auto run = []() {
    GrainEngineConfig config;
    config.box2d_reference_radius = kRadius;
    Box2dEngine engine(config);
    engine.add_wall({0, 0, 0.02, 0});
    engine.add_wall({0, 0, 0, 0.05});
    for (int k = 0; k < 40; ++k) {
      engine.add_disc({.radius = kRadius * (0.8 + 0.01 * k),
                       .density = kDensity,
                       .x = 1.3e-3 * (k % 8) + 1e-3,
                       .y = 1.3e-3 * (k / 8) + 1e-3});
    }
    engine.set_external_load(3, 1e-3, 0, 1e-7);
    engine.advance(0.05, 100);
    return engine.states();
  };
  const BodyStates a = run();
  const BodyStates b = run();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.omega, b.omega);
}

}  // namespace
}  // namespace cosim::grain
