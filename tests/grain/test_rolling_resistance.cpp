// Rolling resistance: a single disc rolling on a flat floor.
//
// Reference, constant model: a disc of mass m, radius r and inertia
// I = m r^2/2 rolls without slip on the floor (v = -omega*r) under its weight
// N = m g and a rolling torque of magnitude mu_r*R*N against its spin, with
// R = r against a wall. The friction force F at the contact gives
//   m dv/dt = F,   I domega/dt = r F + mu_r r m g   (omega < 0 for v > 0),
// and with domega/dt = -(dv/dt)/r:
//   dv/dt = -mu_r g r^2 m/(m r^2 + I) = -(2/3) mu_r g,
// so the disc stops after t_stop = 3 v0/(2 mu_r g).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "dem_engine.h"
#include "grain_engine.h"

namespace cosim::grain {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kDensity = 2500.0;
constexpr double kGravity = 9.81;
constexpr double kStiffness = 1e5;

GrainEngineConfig disc_config(double mu_r, RollingModel model) {
  GrainEngineConfig config;
  config.gravity = kGravity;
  // beta = 5 N s/m per m: the friction needed to decelerate the disc,
  // (2/3) mu_r m g, creeps at (2/3) mu_r m g / beta = 2.6e-5 m/s (mu_r = 0.1),
  // constant while it rolls, so the deceleration is unchanged.
  config.contact = {.k_n = kStiffness, .alpha = 0.3, .beta = 5.0, .mu = 0.4};
  config.contact.mu_r = mu_r;
  config.contact.rolling_model = model;
  config.box2d_reference_radius = kRadius;
  return config;
}

struct Trace {
  std::vector<double> t, v, omega_r, energy;
};

// A disc launched rolling without slip at v0 along +x on a floor, sampled
// every `interval` seconds.
Trace roll(const std::string& engine_name, const GrainEngineConfig& config, double v0,
           double duration, double interval, int substeps_per_interval) {
  auto engine = make_grain_engine(engine_name, config);
  engine->add_wall({-1.0, 0, 2.0, 0});
  const double mass = kDensity * std::numbers::pi * kRadius * kRadius;
  // The DEM disc starts at its equilibrium overlap, so that N = m g at once.
  const double rest = engine_name == "dem" ? kRadius - mass * kGravity / kStiffness : kRadius;
  engine->add_disc({.radius = kRadius,
                    .density = kDensity,
                    .x = 0,
                    .y = rest,
                    .vx = v0,
                    .omega = -v0 / kRadius});
  Trace trace;
  const double inertia = 0.5 * mass * kRadius * kRadius;
  const int samples = static_cast<int>(std::lround(duration / interval));
  for (int k = 0; k <= samples; ++k) {
    if (k > 0) engine->advance(interval, substeps_per_interval);
    const BodyStates s = engine->states();
    trace.t.push_back(k * interval);
    trace.v.push_back(s.vx[0]);
    trace.omega_r.push_back(s.omega[0] * kRadius);
    trace.energy.push_back(0.5 * mass * (s.vx[0] * s.vx[0] + s.vy[0] * s.vy[0]) +
                           0.5 * inertia * s.omega[0] * s.omega[0]);
  }
  return trace;
}

// Least-squares slope of v(t) over samples with t in [t0, t1].
double deceleration(const Trace& trace, double t0, double t1) {
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  for (std::size_t k = 0; k < trace.t.size(); ++k) {
    if (trace.t[k] < t0 || trace.t[k] > t1) continue;
    n += 1;
    st += trace.t[k];
    sv += trace.v[k];
    stt += trace.t[k] * trace.t[k];
    stv += trace.t[k] * trace.v[k];
  }
  return -(n * stv - st * sv) / (n * stt - st * st);
}

// First sample time at which |v| and |omega r| stay below `still` to the end.
double stop_time(const Trace& trace, double still) {
  std::size_t k = trace.t.size();
  while (k > 0 && std::abs(trace.v[k - 1]) < still && std::abs(trace.omega_r[k - 1]) < still) --k;
  return k < trace.t.size() ? trace.t[k] : -1.0;
}

// DEM: deceleration (2/3) mu_r g (fitted between 10 % and 80 % of t_stop)
// to round-off: the rolling torque is constant while the disc rolls, so the
// velocity falls linearly (measured 3e-14 to 1.3e-13 relative; 1e-11 leaves
// room for another compiler's rounding). The disc is still (|v|, |omega r| < 1e-6 m/s) from a time
// between 0.95 and `stop_margin` t_stop to the end at 2 t_stop.
void expect_dem_deceleration(double mu_r, RollingModel model, double stop_margin) {
  const double v0 = 0.1;
  const double expected = 2.0 / 3.0 * mu_r * kGravity;
  const double t_stop = v0 / expected;
  DemEngine probe(disc_config(mu_r, model));
  probe.add_disc({.radius = kRadius, .density = kDensity});
  const double interval = 1e-3;
  const int substeps = static_cast<int>(std::ceil(interval / (0.05 * probe.critical_time_step())));
  const Trace trace = roll("dem", disc_config(mu_r, model), v0, 2 * t_stop, interval, substeps);
  const double a = deceleration(trace, 0.1 * t_stop, 0.8 * t_stop);
  const double stopped = stop_time(trace, 1e-6);
  std::printf(
      "dem mu_r=%g model=%d: deceleration %.6f (expected %.6f, error %+.3e), stopped at "
      "%.4f s (t_stop %.4f s)\n",
      mu_r, static_cast<int>(model), a, expected, a / expected - 1, stopped, t_stop);
  EXPECT_NEAR(a / expected, 1.0, 1e-11);
  ASSERT_GT(stopped, 0) << "the disc never comes to rest";
  EXPECT_LT(stopped, stop_margin * t_stop);
  EXPECT_GT(stopped, 0.95 * t_stop);
}

// Constant model: the regularisation (a cap that stops the spin in eight
// sub-steps) ends the motion within 5 % of t_stop (measured 2.0 % at
// mu_r = 0.1, 0.3 % at 0.02: the 1 ms sampling).
TEST(RollingResistance, DemConstantModelDeceleratesAtTwoThirdsMuRGAndStops) {
  expect_dem_deceleration(0.1, RollingModel::kConstant, 1.05);
  expect_dem_deceleration(0.02, RollingModel::kConstant, 1.05);
}

// EPSD: once rolling, its spring is at the cap mu_r*R*N, so the same
// deceleration applies (2 %). At t_stop the spring unloads and the disc rocks
// back and forth on it (k_r = 2.25 k_n mu_r^2 r^2 on the rolling inertia
// 3/2 m r^2: a period of 0.23 s here, damped at eta_r = 0.3), so it is still
// only from 1.25 t_stop (measured: 1.17 t_stop).
TEST(RollingResistance, DemEpsdModelDeceleratesAtTwoThirdsMuRGAndStops) {
  expect_dem_deceleration(0.1, RollingModel::kEpsd, 1.25);
}

// mu_r = 0: rolling without slip on a flat floor dissipates nothing but
// round-off (measured 1.3e-15 of the kinetic energy in 1 s); 1e-12 leaves
// room for another compiler's rounding and still tells any dissipation.
TEST(RollingResistance, DemWithoutRollingResistanceKeepsRolling) {
  DemEngine probe(disc_config(0, RollingModel::kConstant));
  probe.add_disc({.radius = kRadius, .density = kDensity});
  const double interval = 1e-2;
  const int substeps = static_cast<int>(std::ceil(interval / (0.05 * probe.critical_time_step())));
  const Trace trace =
      roll("dem", disc_config(0, RollingModel::kConstant), 0.1, 1.0, interval, substeps);
  const double loss = 1 - trace.energy.back() / trace.energy.front();
  std::printf("dem mu_r=0: kinetic energy lost in 1 s: %.3e of it\n", loss);
  EXPECT_LT(std::abs(loss), 1e-12);
  EXPECT_NEAR(trace.v.back(), 0.1, 1e-4);
}

// Box2D: the adapter's torque lags by one sub-step and Box2D's solver shares
// it through its friction constraint (box2d_engine.h); the disc stops (before
// 1.2 t_stop; measured 1.10), and its deceleration is within 0.5 % of
// (2/3) mu_r g (measured +0.17 %).
TEST(RollingResistance, Box2dDiscStopsWithRollingResistance) {
  const double mu_r = 0.1, v0 = 0.1;
  const double expected = 2.0 / 3.0 * mu_r * kGravity;
  const double t_stop = v0 / expected;
  const double interval = 1e-3;
  const Trace trace =
      roll("box2d", disc_config(mu_r, RollingModel::kConstant), v0, 2 * t_stop, interval, 10);
  const double a = deceleration(trace, 0.1 * t_stop, 0.8 * t_stop);
  const double stopped = stop_time(trace, 1e-6);
  std::printf(
      "box2d mu_r=%g: deceleration %.6f (expected %.6f, error %+.3e), stopped at %.4f s "
      "(t_stop %.4f s)\n",
      mu_r, a, expected, a / expected - 1, stopped, t_stop);
  EXPECT_NEAR(a / expected, 1.0, 0.005);
  ASSERT_GT(stopped, 0) << "the disc never comes to rest";
  EXPECT_LT(stopped, 1.2 * t_stop);
  // Without it, Box2D keeps the disc rolling (within 1 %).
  const Trace free_roll =
      roll("box2d", disc_config(0, RollingModel::kConstant), v0, t_stop, interval, 10);
  EXPECT_NEAR(free_roll.v.back() / v0, 1.0, 0.01);
}

// Checkpoints keep the new per-contact state: a small pile on a rough bed of
// fixed discs, with the EPSD rolling springs, restored into a fresh engine
// and continued, is bit-identical with the uninterrupted run (reference).
TEST(RollingResistance, DemCheckpointWithRollingSpringsAndFixedDiscsIsBitIdentical) {
  GrainEngineConfig config = disc_config(0.2, RollingModel::kEpsd);
  config.contact.k_t = 0.5 * kStiffness;
  auto build = [&]() {
    auto engine = std::make_unique<DemEngine>(config);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> size(0.8, 1.2);
    for (int k = 0; k < 40; ++k) {
      engine->add_disc({.radius = kRadius * size(rng),
                        .density = kDensity,
                        .x = 1.25e-3 * (k % 5) + 1.0e-3,
                        .y = 1.25e-3 * (k / 5) + 1.8e-3,
                        .vx = 0.05 * (size(rng) - 1.0)});
    }
    for (int k = 0; k < 12; ++k) engine->add_fixed_disc(0.6e-3 * (2 * k + 1), 0.6e-3, 0.6e-3);
    engine->add_wall({0, 0, 0, 0.05});
    engine->add_wall({0.0075, 0, 0.0075, 0.05});
    return engine;
  };
  const double h = 0.05 * build()->critical_time_step();
  auto reference = build();
  reference->advance(4000 * h, 4000);
  const std::string checkpoint = reference->save_state();
  reference->advance(2000 * h, 2000);
  auto restored = build();
  restored->restore_state(checkpoint);
  restored->advance(2000 * h, 2000);
  const BodyStates a = reference->states();
  const BodyStates b = restored->states();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(reference->contact_count(), 0u);
  EXPECT_EQ(reference->fixed_disc_count(), 12u);
  for (const auto member : {&BodyStates::x, &BodyStates::y, &BodyStates::angle, &BodyStates::vx,
                            &BodyStates::vy, &BodyStates::omega}) {
    EXPECT_EQ(std::memcmp((a.*member).data(), (b.*member).data(), a.size() * sizeof(double)), 0);
  }
  EXPECT_EQ(reference->save_state(), restored->save_state());
}

// The fixed discs hold a disc up: one resting on two fixed discs of radius r
// touching each other sits at height sqrt(3) r above their centres
// (equilateral triangle), less the overlap of its weight. Measured -9.4e-5
// (DEM: its overlap, 1.3e-7 m, the contact force over k_n) and -3.5e-5
// (Box2D) of that height; within 2e-4.
TEST(RollingResistance, FixedDiscsSupportADisc) {
  for (const std::string name : {"dem", "box2d"}) {
    auto engine = make_grain_engine(name, disc_config(0.1, RollingModel::kConstant));
    engine->add_fixed_disc(-kRadius, kRadius, kRadius);
    engine->add_fixed_disc(kRadius, kRadius, kRadius);
    engine->add_disc({.radius = kRadius, .density = kDensity, .x = 0, .y = 3.0 * kRadius});
    engine->advance(0.2, name == "dem" ? 20000 : 2000);
    const BodyStates s = engine->states();
    std::printf("%s: disc on two fixed discs at y = %.6e (expected %.6e)\n", name.c_str(), s.y[0],
                kRadius + std::sqrt(3.0) * kRadius);
    EXPECT_EQ(engine->fixed_disc_count(), 2u);
    EXPECT_EQ(engine->body_count(), 1u);
    EXPECT_NEAR(s.y[0] / (kRadius + std::sqrt(3.0) * kRadius), 1.0, 2e-4);
    EXPECT_NEAR(s.x[0], 0.0, 1e-3 * kRadius);
  }
}

}  // namespace
}  // namespace cosim::grain
