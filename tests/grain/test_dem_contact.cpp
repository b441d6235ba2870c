// The custom DEM's normal contact law, integrator, step guard and checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "dem_engine.h"
#include "grain_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;   // m
constexpr double kDensity = 2500.0;  // kg/m^3
constexpr double kStiffness = 1e5;   // N/m per m

double disc_mass_of(double radius) {
  return kDensity * std::numbers::pi * radius * radius;
}

// Head-on collision of two equal discs without gravity; returns the measured
// restitution coefficient -v_rel(after)/v_rel(before).
struct CollisionResult {
  double restitution = 0;
  double energy_before = 0, energy_after = 0;
  double steps_in_contact = 0;
};

CollisionResult collide(double alpha, bool clamp, double steps_per_contact) {
  GrainEngineConfig config;
  config.gravity = 0;
  config.contact.k_n = kStiffness;
  config.contact.alpha = alpha;
  config.contact.mu = 0;
  config.contact.clamp_normal = clamp;
  DemEngine engine(config);
  const double v0 = 0.1;  // m/s, each disc
  engine.add_disc({.radius = kRadius, .density = kDensity, .x = -kRadius * 1.01, .vx = v0});
  engine.add_disc({.radius = kRadius, .density = kDensity, .x = kRadius * 1.01, .vx = -v0});
  const double reduced = 0.5 * disc_mass_of(kRadius);
  const double omega = std::sqrt(kStiffness / reduced);
  const double contact_time = std::numbers::pi / (omega * std::sqrt(1 - alpha * alpha));
  const double h = contact_time / steps_per_contact;
  CollisionResult result;
  result.energy_before = engine.kinetic_energy();
  int in_contact = 0;
  bool touched = false;
  for (int step = 0; step < 20 * static_cast<int>(steps_per_contact); ++step) {
    engine.advance(h, 1);
    if (engine.contact_count() > 0) {
      touched = true;
      ++in_contact;
    } else if (touched) {
      break;
    }
  }
  const BodyStates s = engine.states();
  result.restitution = -(s.vx[1] - s.vx[0]) / (-2 * v0);
  result.energy_after = engine.kinetic_energy();
  result.steps_in_contact = in_contact;
  return result;
}

// Independent reference for the clamped law: the relative coordinate
// m*gap'' = N(gap, gap'), N = max(0, -k*gap - 2*alpha*sqrt(m*k)*gap'),
// integrated with classical RK4 at 10^5 steps per contact until the gap
// reopens. The exit speed over the entry speed is the restitution.
double clamped_restitution_rk4(double alpha) {
  const double m = 0.5 * disc_mass_of(kRadius);
  const double k = kStiffness;
  const double c = 2 * alpha * std::sqrt(m * k);
  auto acceleration = [&](double gap, double rate) {
    return std::max(0.0, -k * gap - c * rate) / m;
  };
  const double v_in = 0.2;
  double gap = 0, rate = -v_in;
  const double h = std::numbers::pi * std::sqrt(m / k) / 1e5;
  for (int step = 0; step < 10'000'000; ++step) {
    const double k1x = rate, k1v = acceleration(gap, rate);
    const double k2x = rate + 0.5 * h * k1v, k2v = acceleration(gap + 0.5 * h * k1x, k2x);
    const double k3x = rate + 0.5 * h * k2v, k3v = acceleration(gap + 0.5 * h * k2x, k3x);
    const double k4x = rate + h * k3v, k4v = acceleration(gap + h * k3x, k4x);
    gap += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    rate += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (gap >= 0 && rate > 0) break;
  }
  return rate / v_in;
}

// Reference: e = exp(-pi*alpha/sqrt(1 - alpha^2)) for the unclamped linear
// spring-dashpot (the closed form of the damped oscillator's half period),
// 100 steps per contact. Measured -9e-5, -3.6e-4 and -2.9e-4 at alpha =
// 0.05, 0.2 and 0.5 (the step's error); tolerance 1e-3.
TEST(DemBinaryCollision, UnclampedRestitutionMatchesTheory) {
  for (double alpha : {0.05, 0.2, 0.5}) {
    const CollisionResult r = collide(alpha, false, 100);
    const double expected = std::exp(-std::numbers::pi * alpha / std::sqrt(1 - alpha * alpha));
    EXPECT_NEAR(r.restitution / expected, 1.0, 1e-3) << "alpha = " << alpha;
    EXPECT_GE(r.steps_in_contact, 50) << "alpha = " << alpha;
    RecordProperty("restitution_alpha_" + std::to_string(alpha), std::to_string(r.restitution));
    std::printf("unclamped alpha=%.2f e_measured=%.6f e_theory=%.6f steps_in_contact=%.0f\n", alpha,
                r.restitution, expected, r.steps_in_contact);
  }
}

// Reference: the RK4 integration above of the same clamped force law.
// Clamping raises e (about 9 % at alpha = 0.2). 400 steps per contact: the
// dashpot force jumps from 0 to 2*alpha*sqrt(m*k)*v at first touch, which a
// fixed step places only to first order in h (at 100 steps per contact the
// error is 1.6 % at alpha = 0.5). Measured at 400: +2.6e-4, -1.46e-3 and
// -1.35e-3 at alpha = 0.05, 0.2 and 0.5; tolerance 4e-3.
TEST(DemBinaryCollision, ClampedRestitutionMatchesRk4Reference) {
  for (double alpha : {0.05, 0.2, 0.5}) {
    const CollisionResult r = collide(alpha, true, 400);
    const double expected = clamped_restitution_rk4(alpha);
    EXPECT_NEAR(r.restitution / expected, 1.0, 4e-3) << "alpha = " << alpha;
    const double unclamped = std::exp(-std::numbers::pi * alpha / std::sqrt(1 - alpha * alpha));
    EXPECT_GT(expected, unclamped);  // a check of the reference itself: clamping raises e
    std::printf("clamped alpha=%.2f e_measured=%.6f e_rk4=%.6f (unclamped theory %.6f)\n", alpha,
                r.restitution, expected, unclamped);
  }
}

// Reference: alpha = 0 is conservative; velocity Verlet keeps the kinetic
// energy after the contact within 1e-4 relative at 50 steps per contact
// (measured 3.1e-5, a third of the bound).
TEST(DemBinaryCollision, ElasticCollisionConservesEnergy) {
  const CollisionResult r = collide(0.0, false, 50);
  const double relative = std::abs(r.energy_after - r.energy_before) / r.energy_before;
  std::printf("alpha=0 relative_energy_change=%.3e steps_in_contact=%.0f\n", relative,
              r.steps_in_contact);
  EXPECT_LT(relative, 1e-4);
  EXPECT_GE(r.steps_in_contact, 50);
}

// The engine refuses a sub-step above max_dt_fraction of the critical step
// 2/omega*(sqrt(1 + alpha^2) - alpha), omega = sqrt(k_n/m_min_reduced), and
// says which step, which critical step and which fraction.
TEST(DemStepGuard, RefusesStepAboveFractionOfCriticalStep) {
  GrainEngineConfig config;
  config.contact.k_n = kStiffness;
  config.contact.alpha = 0.3;
  config.max_dt_fraction = 0.1;
  DemEngine engine(config);
  engine.add_disc({.radius = kRadius, .density = kDensity, .x = 0});
  engine.add_disc({.radius = 0.5 * kRadius, .density = kDensity, .x = 0.01});
  const double m_min = disc_mass_of(0.5 * kRadius);
  const double omega = std::sqrt(kStiffness / (0.5 * m_min));
  const double expected = 2 / omega * (std::sqrt(1 + 0.09) - 0.3);
  EXPECT_NEAR(engine.critical_time_step() / expected, 1.0, 1e-12);
  EXPECT_NO_THROW(engine.advance(0.099 * expected, 1));
  try {
    engine.advance(0.5 * expected, 2);  // sub-step 0.25 critical
    FAIL() << "a step of 0.25 of the critical step was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("critical step"), std::string::npos) << message;
    EXPECT_NE(message.find("max_dt_fraction = 0.1"), std::string::npos) << message;
    EXPECT_NE(message.find("0.25 of it"), std::string::npos) << message;
  }
  // The same total step in enough sub-steps is accepted.
  EXPECT_NO_THROW(engine.advance(0.5 * expected, 6));
}

// A small frictional pile with the tangential spring: restoring a checkpoint
// and continuing gives bit-identical states (reference: the uninterrupted run).
TEST(DemCheckpoint, RestoreContinuesBitIdentically) {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 0.05, .mu = 0.5, .k_t = 0.5e5};
  auto build = [&]() {
    auto engine = std::make_unique<DemEngine>(config);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> size(0.8, 1.2);
    for (int k = 0; k < 60; ++k) {
      engine->add_disc({.radius = 0.5e-3 * size(rng),
                        .density = kDensity,
                        .x = 1.25e-3 * (k % 6) + 0.8e-3,
                        .y = 1.25e-3 * (k / 6) + 0.7e-3,
                        .vx = 0.05 * (size(rng) - 1.0),
                        .vy = 0.05 * (size(rng) - 1.0)});
    }
    engine->add_wall({0, 0, 0.01, 0});
    engine->add_wall({0, 0, 0, 0.05});
    engine->add_wall({0.0085, 0, 0.0085, 0.05});
    return engine;
  };
  const double h = 0.05 * build()->critical_time_step();
  auto reference = build();
  reference->advance(3000 * h, 3000);
  const std::string checkpoint = reference->save_state();
  reference->advance(2000 * h, 2000);

  auto restored = build();  // a fresh engine, as after a restart
  restored->restore_state(checkpoint);
  restored->advance(2000 * h, 2000);

  const BodyStates a = reference->states();
  const BodyStates b = restored->states();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(reference->contact_count(), 0u);
  for (const auto member : {&BodyStates::x, &BodyStates::y, &BodyStates::angle, &BodyStates::vx,
                            &BodyStates::vy, &BodyStates::omega}) {
    EXPECT_EQ(std::memcmp((a.*member).data(), (b.*member).data(), a.size() * sizeof(double)), 0);
  }
  EXPECT_EQ(reference->save_state(), restored->save_state());
}

TEST(GrainEngineFactory, UnknownNameNamesTheChoices) {
  GrainEngineConfig config;
  EXPECT_EQ(make_grain_engine("dem", config)->name(), "dem");
  EXPECT_EQ(make_grain_engine("box2d", config)->name(), "box2d");
  EXPECT_EQ(make_grain_engine("lammps", config)->name(), "lammps");
  try {
    make_grain_engine("liggghts", config);
    FAIL();
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("\"dem\""), std::string::npos);
    EXPECT_NE(message.find("\"box2d\""), std::string::npos);
    EXPECT_NE(message.find("\"lammps\""), std::string::npos);
  }
}

}  // namespace
}  // namespace cosim::grain
