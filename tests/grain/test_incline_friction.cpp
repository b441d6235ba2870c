// A disc on an incline, rotation locked: static and sliding friction for
// both engines.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_engine.h"
#include "grain_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;   // m
constexpr double kDensity = 2500.0;  // kg/m^3
constexpr double kMu = 0.5;          // tan(theta) = mu at 26.565 degrees
constexpr double kGravity = 9.81;

double degrees(double radians) {
  return radians * 180.0 / std::numbers::pi;
}
double radians(double degrees) {
  return degrees * std::numbers::pi / 180.0;
}

struct InclineRun {
  double displacement = 0;  // m, along the slope (downhill positive) over the measurement
  double acceleration = 0;  // m/s^2, downhill, fitted over the measurement
};

// Puts a disc on a 2 m incline of angle theta at its static normal overlap and
// tracks its position along the slope from t_begin to t_end.
InclineRun run_incline(const std::string& engine_name, double theta, double t_begin, double t_end,
                       double h) {
  GrainEngineConfig config;
  config.gravity = kGravity;
  config.lock_rotation = true;
  config.contact = {.k_n = 1e5, .alpha = 0.3, .beta = 0.1, .mu = kMu, .k_t = 1e5};
  config.box2d_reference_radius = kRadius;
  auto engine = make_grain_engine(engine_name, config);
  const double c = std::cos(theta), s = std::sin(theta);
  engine->add_wall({-1.0 * c, 1.0 * s, 1.0 * c, -1.0 * s});
  const double mass = kDensity * std::numbers::pi * kRadius * kRadius;
  const double overlap = mass * kGravity * c / config.contact.k_n;
  const double lift = engine_name == "dem" ? kRadius - overlap : kRadius;
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = s * lift, .y = c * lift});
  auto along = [&](const BodyStates& b) { return b.x[0] * c - b.y[0] * s; };
  auto speed = [&](const BodyStates& b) { return b.vx[0] * c - b.vy[0] * s; };
  const int steps_begin = static_cast<int>(std::lround(t_begin / h));
  const int steps_end = static_cast<int>(std::lround(t_end / h));
  if (steps_begin > 0) engine->advance(steps_begin * h, steps_begin);
  const BodyStates first = engine->states();
  engine->advance((steps_end - steps_begin) * h, steps_end - steps_begin);
  const BodyStates last = engine->states();
  InclineRun run;
  run.displacement = along(last) - along(first);
  run.acceleration = (speed(last) - speed(first)) / ((steps_end - steps_begin) * h);
  return run;
}

double dem_step() {
  GrainEngineConfig config;
  config.contact.k_n = 1e5;
  config.contact.alpha = 0.3;
  DemEngine probe(config);
  probe.add_disc({.radius = kRadius, .density = kDensity});
  return 0.05 * probe.critical_time_step();
}

// Reference: Coulomb with a tangential spring holds a disc for
// tan(theta) < mu. Measured from 0.05 s to 1.05 s, after the spring has
// loaded: at most 6.3e-9 diameters in that second (the spring's damped
// oscillation); tolerance 2e-8 d.
TEST(DemIncline, SticksBelowFrictionAngle) {
  for (double theta_degrees : {10.0, 20.0, 25.5}) {
    const InclineRun run = run_incline("dem", radians(theta_degrees), 0.05, 1.05, dem_step());
    std::printf("dem theta=%.1f deg displacement=%.3e d\n", theta_degrees,
                run.displacement / (2 * kRadius));
    EXPECT_LT(std::abs(run.displacement), 2e-8 * 2 * kRadius) << theta_degrees << " degrees";
  }
}

// Reference: sliding acceleration g*(sin(theta) - mu*cos(theta)), measured
// from 0.1 s to 0.6 s, after the start-up transient: to round-off (2.4e-12
// at worst; tolerance 1e-10 for another compiler's rounding).
TEST(DemIncline, SlidesAboveFrictionAngleAtCoulombAcceleration) {
  for (double theta_degrees : {27.5, 35.0, 45.0}) {
    const double theta = radians(theta_degrees);
    const InclineRun run = run_incline("dem", theta, 0.1, 0.6, dem_step());
    const double expected = kGravity * (std::sin(theta) - kMu * std::cos(theta));
    std::printf("dem theta=%.1f deg a=%.5f expected=%.5f m/s^2 (relative error %.2e)\n",
                theta_degrees, run.acceleration, expected, run.acceleration / expected - 1);
    EXPECT_NEAR(run.acceleration / expected, 1.0, 1e-10) << theta_degrees << " degrees";
  }
}

// Box2D: the angle at which the disc starts to slide (more than one diameter
// in 1 s) lies within 1 degree, twice the scan's step, of atan(mu) (measured
// 27.0 against 26.57). Scanned in 0.5 degree steps from 20 to 33 degrees.
TEST(Box2dIncline, StickSlideThresholdWithinTwoDegrees) {
  const double h = 1e-4;
  double threshold = -1;
  for (double theta_degrees = 20.0; theta_degrees <= 33.0; theta_degrees += 0.5) {
    const InclineRun run = run_incline("box2d", radians(theta_degrees), 0.05, 1.05, h);
    if (std::abs(run.displacement) > 2 * kRadius) {
      threshold = theta_degrees;
      break;
    }
  }
  const double expected = degrees(std::atan(kMu));
  std::printf("box2d stick/slide threshold=%.1f deg expected=%.2f deg\n", threshold, expected);
  ASSERT_GT(threshold, 0) << "the disc never slid up to 33 degrees";
  EXPECT_NEAR(threshold, expected, 1.0);
  // Well above the threshold it slides at the Coulomb acceleration: measured
  // +2.2e-6, Box2D's single precision; within 1e-5.
  const double theta = radians(40.0);
  const InclineRun run = run_incline("box2d", theta, 0.1, 0.6, h);
  const double coulomb = kGravity * (std::sin(theta) - kMu * std::cos(theta));
  std::printf("box2d theta=40 a=%.5f coulomb=%.5f (relative error %.2e)\n", run.acceleration,
              coulomb, run.acceleration / coulomb - 1);
  EXPECT_NEAR(run.acceleration / coulomb, 1.0, 1e-5);
}

}  // namespace
}  // namespace cosim::grain
