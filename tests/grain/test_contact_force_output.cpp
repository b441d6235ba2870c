// The contact-force magnitude each engine reports per body (the .vtp
// "contact_force" field): a disc resting on the floor carries its weight, and
// a disc under another carries both weights.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "grain_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kDensity = 2500.0;

// Reference: static equilibrium, |F| = m g on the floor contact of a lone
// disc; for a stack of two, the lower disc has the floor contact (2 m g) and
// the contact with the upper one (m g): 3 m g, the upper one m g. Measured:
// exact for the DEM once the bounce has been damped (tolerance 1e-9 for the
// damping's remainder), -5.4e-8 for Box2D (impulses in single precision;
// tolerance 5e-7, four float ulps).
void expect_weights(const std::string& engine_name, double tolerance, int substeps) {
  GrainEngineConfig config;
  config.contact = {.k_n = 1e5, .alpha = 0.5, .beta = 0.5, .mu = 0.5};
  config.box2d_reference_radius = kRadius;
  auto engine = make_grain_engine(engine_name, config);
  engine->add_wall({-0.01, 0, 0.01, 0});
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = kRadius});
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = 3 * kRadius});
  engine->advance(0.2, substeps);
  const double weight = kDensity * std::numbers::pi * kRadius * kRadius * config.gravity;
  const std::vector<double> force = engine->contact_force_magnitudes();
  std::printf(
      "%s: lower %.5f (expected %.5f) upper %.5f (expected %.5f) N/m, relative errors "
      "%.2e %.2e\n",
      engine_name.c_str(), force[0], 3 * weight, force[1], weight, force[0] / (3 * weight) - 1,
      force[1] / weight - 1);
  EXPECT_NEAR(force[0] / (3 * weight), 1.0, tolerance);
  EXPECT_NEAR(force[1] / weight, 1.0, tolerance);
}

TEST(ContactForceOutput, DemStackCarriesItsWeight) {
  expect_weights("dem", 1e-9, 40000);
}
TEST(ContactForceOutput, Box2dStackCarriesItsWeight) {
  expect_weights("box2d", 5e-7, 2000);
}

}  // namespace
}  // namespace cosim::grain
