// The LAMMPS engine against the references the other two engines pass:
// restitution of the mapped dashpot, the incline's sticking and sliding, a
// disc ending up rolling, rolling resistance, fixed discs, and the mapping's
// errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "grain_engine.h"
#include "lammps_contact_mapping.h"
#include "lammps_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;   // m
constexpr double kDensity = 2500.0;  // kg/m^3
constexpr double kStiffness = 1e5;   // N/m per m
constexpr double kGravity = 9.81;

double mass_of(double radius) {
  return kDensity * std::numbers::pi * radius * radius;
}

// The mapping: the damp value found makes Tsuji's polynomial 2*alpha.
TEST(LammpsMapping, TsujiDampReproducesTheDemDashpot) {
  for (double alpha : {0.05, 0.2, 0.5, 0.6}) {
    const double e = lammps::tsuji_damp_for_alpha(alpha);
    EXPECT_NEAR(lammps::tsuji_coefficient(e), 2 * alpha, 1e-12) << alpha;
  }
  EXPECT_THROW(lammps::tsuji_damp_for_alpha(0.7), std::invalid_argument);
  GrainEngineConfig config;
  config.contact.alpha = 0.7;
  EXPECT_THROW(make_grain_engine("lammps", config), std::invalid_argument);
}

// Reference: a linear spring-dashpot of damping ratio alpha restitutes
// e = exp(-pi*alpha/sqrt(1 - alpha^2)). Head-on collision of two equal discs
// (no gravity, no friction), 500 steps per contact: measured -3.0e-4, -2.8e-3
// and -1.5e-3 at alpha = 0.1, 0.3, 0.5; within 1 %. LAMMPS's velocity Verlet
// feeds the dashpot the half-step velocity, an error of first order in the
// step: at 50 steps per contact it restitutes -0.28 %, -2.9 % and -8.8 % less
// (the DEM predicts the end-of-step velocity and is within 0.1 % there).
TEST(LammpsEngine, RestitutionMatchesTheoryAtThreeDampings) {
  for (double alpha : {0.1, 0.3, 0.5}) {
    GrainEngineConfig config;
    config.gravity = 0;
    config.contact = {.k_n = kStiffness, .alpha = alpha, .mu = 0};
    auto engine = make_grain_engine("lammps", config);
    const double v0 = 0.1;
    engine->add_disc({.radius = kRadius, .density = kDensity, .x = -kRadius * 1.01, .vx = v0});
    engine->add_disc({.radius = kRadius, .density = kDensity, .x = kRadius * 1.01, .vx = -v0});
    const double reduced = 0.5 * mass_of(kRadius);
    const double contact_time =
        std::numbers::pi / (std::sqrt(kStiffness / reduced) * std::sqrt(1 - alpha * alpha));
    const double h = contact_time / 500;
    engine->advance(4000 * h, 4000);  // approach (~10 contact times at most) and rebound
    const BodyStates s = engine->states();
    const double e = -(s.vx[1] - s.vx[0]) / (-2 * v0);
    const double expected = std::exp(-std::numbers::pi * alpha / std::sqrt(1 - alpha * alpha));
    std::printf("lammps alpha=%.1f restitution=%.6f expected=%.6f (relative error %+.2e)\n", alpha,
                e, expected, e / expected - 1);
    EXPECT_NEAR(e / expected, 1.0, 0.01) << "alpha = " << alpha;
  }
}

struct InclineRun {
  double displacement = 0;  // m, downhill
  double acceleration = 0;  // m/s^2, downhill
};

InclineRun run_incline(double theta, double t_begin, double t_end, double h) {
  GrainEngineConfig config;
  config.gravity = kGravity;
  config.lock_rotation = true;
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 0.1, .mu = 0.5, .k_t = kStiffness};
  auto engine = make_grain_engine("lammps", config);
  const double c = std::cos(theta), s = std::sin(theta);
  engine->add_wall({-1.0 * c, 1.0 * s, 1.0 * c, -1.0 * s});
  const double lift = kRadius - mass_of(kRadius) * kGravity * c / kStiffness;
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = s * lift, .y = c * lift});
  auto along = [&](const BodyStates& b) { return b.x[0] * c - b.y[0] * s; };
  auto speed = [&](const BodyStates& b) { return b.vx[0] * c - b.vy[0] * s; };
  const int steps_begin = static_cast<int>(std::lround(t_begin / h));
  const int steps_end = static_cast<int>(std::lround(t_end / h));
  engine->advance(steps_begin * h, steps_begin);
  const BodyStates first = engine->states();
  engine->advance((steps_end - steps_begin) * h, steps_end - steps_begin);
  const BodyStates last = engine->states();
  return {along(last) - along(first),
          (speed(last) - speed(first)) / ((steps_end - steps_begin) * h)};
}

double incline_step() {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3};
  LammpsEngine probe(config);
  probe.add_disc({.radius = kRadius, .density = kDensity});
  return 0.05 * probe.critical_time_step();
}

// Reference: Coulomb with a tangential spring holds the disc for
// tan(theta) < mu = 0.5 and lets it slide at g*(sin(theta) - mu*cos(theta))
// above. Sticking: the displacement in 0.25 s after the spring has
// loaded: measured 3.6e-6 d at 10 degrees, 2.2e-7 d at 25.5 (a creep of
// LAMMPS's spring history; the DEM's is 6.3e-9 d), within 1e-5 d, against
// about a diameter when it slides; sliding: the acceleration within 1e-6
// (measured 6e-13).
TEST(LammpsEngine, InclineSticksBelowAndSlidesAboveTheFrictionAngle) {
  const double h = incline_step();
  for (double degrees : {10.0, 25.5}) {
    const InclineRun run = run_incline(degrees * std::numbers::pi / 180, 0.05, 0.3, h);
    std::printf("lammps theta=%.1f deg displacement=%.3e d\n", degrees,
                run.displacement / (2 * kRadius));
    EXPECT_LT(std::abs(run.displacement), 1e-5 * 2 * kRadius) << degrees;
  }
  for (double degrees : {27.5, 45.0}) {
    const double theta = degrees * std::numbers::pi / 180;
    const InclineRun run = run_incline(theta, 0.05, 0.3, h);
    const double expected = kGravity * (std::sin(theta) - 0.5 * std::cos(theta));
    std::printf("lammps theta=%.1f deg a=%.6f expected=%.6f (relative error %+.2e)\n", degrees,
                run.acceleration, expected, run.acceleration / expected - 1);
    EXPECT_NEAR(run.acceleration / expected, 1.0, 1e-6) << degrees;
  }
}

// Reference: a disc launched sliding without spin ends rolling at 2/3 of its
// launch speed, omega*r = -v (momentum about the contact point): measured
// 2e-13 and 5e-13; within 1 %.
TEST(LammpsEngine, SlidingDiscEndsRollingAtTwoThirds) {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 0.5, .mu = 0.4};
  auto engine = make_grain_engine("lammps", config);
  engine->add_wall({-0.1, 0, 1.0, 0});
  const double rest = kRadius - mass_of(kRadius) * kGravity / kStiffness;
  const double v0 = 0.2;
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = rest, .vx = v0});
  engine->advance(0.05, 10000);
  const BodyStates s = engine->states();
  std::printf("lammps rolling: v/(2/3 v0) - 1 = %+.2e, omega*r/v + 1 = %+.2e\n",
              s.vx[0] / (2.0 / 3.0 * v0) - 1, s.omega[0] * kRadius / s.vx[0] + 1);
  EXPECT_NEAR(s.vx[0] / (2.0 / 3.0 * v0), 1.0, 0.01);
  EXPECT_NEAR(-s.omega[0] * kRadius / s.vx[0], 1.0, 0.01);
}

// Reference: under a constant rolling torque mu_r*r*m*g a rolling disc
// decelerates at (2/3)*mu_r*g and stops after 3*v0/(2*mu_r*g). LAMMPS's
// spring-dashpot-slider stands for the constant model (lammps_engine.h):
// measured -1.1e-13 in the deceleration, at rest at 1.007 t_stop; within
// 2 % and before 1.2 t_stop.
TEST(LammpsEngine, RollingResistanceBringsADiscToRest) {
  const double mu_r = 0.1, v0 = 0.1;
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 5.0, .mu = 0.4, .mu_r = mu_r};
  auto engine = make_grain_engine("lammps", config);
  engine->add_wall({-1.0, 0, 2.0, 0});
  const double rest = kRadius - mass_of(kRadius) * kGravity / kStiffness;
  engine->add_disc(
      {.radius = kRadius, .density = kDensity, .y = rest, .vx = v0, .omega = -v0 / kRadius});
  const double expected = 2.0 / 3.0 * mu_r * kGravity;
  const double t_stop = v0 / expected;
  const double interval = 1e-3;
  const int substeps = 50;
  std::vector<double> t, v;
  double stopped = -1;
  for (int k = 1; k * interval <= 1.3 * t_stop; ++k) {
    engine->advance(interval, substeps);
    const BodyStates s = engine->states();
    t.push_back(k * interval);
    v.push_back(s.vx[0]);
    if (stopped < 0 && std::abs(s.vx[0]) < 1e-5 && std::abs(s.omega[0] * kRadius) < 1e-5) {
      stopped = k * interval;
    }
  }
  // Least-squares slope over 0.1 to 0.8 t_stop.
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 0.1 * t_stop || t[k] > 0.8 * t_stop) continue;
    n += 1;
    st += t[k];
    sv += v[k];
    stt += t[k] * t[k];
    stv += t[k] * v[k];
  }
  const double a = -(n * stv - st * sv) / (n * stt - st * st);
  std::printf(
      "lammps mu_r=%g: deceleration %.6f (expected %.6f, error %+.3e), stopped %.4f s "
      "(t_stop %.4f s)\n",
      mu_r, a, expected, a / expected - 1, stopped, t_stop);
  EXPECT_NEAR(a / expected, 1.0, 0.02);
  ASSERT_GT(stopped, 0) << "the disc never comes to rest";
  EXPECT_LT(stopped, 1.2 * t_stop);
}

// Fixed discs: a disc on two touching fixed discs of radius r sits sqrt(3) r
// above their centres, less its weight's overlap; within 2e-4. Its id and
// the body count leave the fixed discs out.
TEST(LammpsEngine, FixedDiscsSupportADisc) {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 5.0, .mu = 0.4};
  auto engine = make_grain_engine("lammps", config);
  engine->add_fixed_disc(-kRadius, kRadius, kRadius);
  engine->add_fixed_disc(kRadius, kRadius, kRadius);
  engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = 3.0 * kRadius});
  engine->advance(0.2, 20000);
  const BodyStates s = engine->states();
  EXPECT_EQ(engine->fixed_disc_count(), 2u);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s.id[0], 0);
  EXPECT_NEAR(s.y[0] / (kRadius + std::sqrt(3.0) * kRadius), 1.0, 2e-4);
  EXPECT_NEAR(s.x[0], 0.0, 1e-3 * kRadius);
}

// Masses: a disc falling onto nothing under an external load F accelerates
// at F/m - g with the DEM's per-unit-length mass m = rho*pi*r^2 (to 1e-12):
// LAMMPS's own 2D mass rule is not used.
TEST(LammpsEngine, ExternalLoadAcceleratesThePerUnitLengthMass) {
  GrainEngineConfig config;
  config.contact = {.k_n = kStiffness, .alpha = 0.3};
  auto engine = make_grain_engine("lammps", config);
  engine->add_disc({.radius = kRadius, .density = kDensity});
  engine->add_disc({.radius = 2 * kRadius, .density = kDensity, .x = 0.1});
  const double m0 = mass_of(kRadius), m1 = mass_of(2 * kRadius);
  engine->set_external_loads({2 * m0 * kGravity, 0}, {0, 3 * m1 * kGravity}, {1e-9, 0});
  engine->advance(1e-3, 100);
  const BodyStates s = engine->states();
  EXPECT_NEAR(s.vx[0] / (2 * kGravity * 1e-3), 1.0, 1e-12);
  EXPECT_NEAR(s.vy[1] / (2 * kGravity * 1e-3), 1.0, 1e-12);
  // Torque over the disc inertia m r^2/2.
  EXPECT_NEAR(s.omega[0] / (1e-9 / (0.5 * m0 * kRadius * kRadius) * 1e-3), 1.0, 1e-12);
}

// Checkpoints: the state bytes keep positions, velocities, spins, angles,
// loads and walls, not LAMMPS's contact history (tangential springs). A
// small pile (40 discs, k_t > 0, settling onto a floor between two walls)
// saved at 4000 steps and resumed in a fresh engine for 2000 more departs
// from the uninterrupted run: measured mean 4.0e-7 and largest 1.2e-6
// diameters (the springs restart from zero and reload within a few steps).
// Checked: below 1e-3 diameters on average, and a restore of the same bytes
// twice gives the same run (the restore itself is exact).
TEST(LammpsEngine, ResumedRunDepartsLittle) {
  GrainEngineConfig config;
  config.contact = {
      .k_n = kStiffness, .alpha = 0.3, .beta = 5.0, .mu = 0.4, .k_t = 0.5 * kStiffness};
  auto build = [&]() {
    auto engine = std::make_unique<LammpsEngine>(config);
    for (int k = 0; k < 40; ++k) {
      engine->add_disc({.radius = kRadius * (0.9 + 0.005 * (k % 7)),
                        .density = kDensity,
                        .x = 1.25e-3 * (k % 5) + 1.0e-3,
                        .y = 1.25e-3 * (k / 5) + 0.6e-3});
    }
    engine->add_wall({0, 0, 0.0075, 0});
    engine->add_wall({0, 0, 0, 0.05});
    engine->add_wall({0.0075, 0, 0.0075, 0.05});
    return engine;
  };
  const double h = 0.05 * build()->critical_time_step();
  auto reference = build();
  reference->advance(4000 * h, 4000);
  const std::string checkpoint = reference->save_state();
  reference->advance(2000 * h, 2000);
  auto resume = [&]() {
    auto restored = build();
    restored->restore_state(checkpoint);
    restored->advance(2000 * h, 2000);
    return restored->states();
  };
  const BodyStates a = reference->states();
  const BodyStates b = resume();
  const BodyStates c = resume();
  ASSERT_EQ(a.size(), b.size());
  double mean = 0, worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double shift = std::hypot(a.x[i] - b.x[i], a.y[i] - b.y[i]) / (2 * kRadius);
    mean += shift / static_cast<double>(a.size());
    worst = std::max(worst, shift);
    EXPECT_EQ(b.x[i], c.x[i]);
    EXPECT_EQ(b.y[i], c.y[i]);
  }
  std::printf("lammps resumed run: mean shift %.3e d, largest %.3e d\n", mean, worst);
  EXPECT_LT(mean, 1e-3);
}

}  // namespace
}  // namespace cosim::grain
