// Non-finite numbers from the wire: a service refuses them with an error
// naming the grain and the quantity (the orchestrator reports it with exit
// code 3), instead of feeding them to its engine. The error is not fatal:
// the engine never saw the numbers, so the service goes on serving. A NaN load once
// crashed the DEM with SIGSEGV in its contact search.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "fluid_service_core.h"
#include "grain_service_core.h"
#include "handshake.h"
#include "scene_loader.h"

namespace {

const std::string kScenes = std::string(COSIM_SOURCE_DIR) + "/scenes/";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

cosim::wire::Reply send(cosim::ServiceCore& core, const cosim::wire::Request& request) {
  cosim::wire::Reply reply;
  core.handle(request, reply);
  return reply;
}

cosim::wire::Request step_request(int64_t step) {
  cosim::wire::Request request;
  request.mutable_step()->set_step(step);
  return request;
}

}  // namespace

TEST(HostileMessages, ANonFiniteLoadIsRefusedByTheGrainServiceNamingTheGrain) {
  const auto loaded = cosim::load_scene(
      kScenes + "dry_collapse.pbtxt", {"run.end.seconds=0.02", "grains.sample.column_height=0.005",
                                       "grains.sample.column_width=0.005", "grains.gate_x=0.005"});
  cosim::GrainServiceCore core(loaded, "");
  cosim::wire::Request hello;
  hello.mutable_hello()->set_protocol_version(cosim::wire::PROTOCOL_CURRENT);
  hello.mutable_hello()->set_scene_digest(cosim::scene_digest(loaded.scene));
  hello.mutable_hello()->set_engine("dem");
  const auto greeting = send(core, hello);
  ASSERT_TRUE(greeting.has_hello()) << greeting.error().message();
  const int n = greeting.hello().bodies();
  ASSERT_GT(n, 2);
  ASSERT_TRUE(send(core, step_request(0)).has_step());
  auto request = step_request(1);
  auto* loads = request.mutable_step()->mutable_loads();
  for (int k = 0; k < n; ++k) {
    loads->add_id(100 + k);
    loads->add_fx(0);
    loads->add_fy(k == 2 ? kNaN : 0.0);
    loads->add_torque(0);
  }
  const auto reply = send(core, request);
  ASSERT_TRUE(reply.has_error());
  EXPECT_FALSE(reply.error().fatal());
  const std::string message = reply.error().message();
  EXPECT_NE(message.find("grain 102"), std::string::npos) << message;
  EXPECT_NE(message.find("fy = nan"), std::string::npos) << message;
}

TEST(HostileMessages, ANonFiniteGrainStateIsRefusedByTheFluidServiceNamingTheGrain) {
  const auto loaded =
      cosim::load_scene(kScenes + "settling/settling_grain.pbtxt",
                        {"fluid.resolution.cells_per_reference=8", "run.end.seconds=0.01",
                         "coupling.force=AVERAGE_TWO_STEPS"});
  cosim::FluidServiceCore core(loaded, "");
  auto request = step_request(0);
  auto* bodies = request.mutable_step()->mutable_bodies();
  bodies->add_id(7);
  bodies->add_x(kNaN);
  bodies->add_y(0.01);
  bodies->add_angle(0);
  bodies->add_vx(0);
  bodies->add_vy(0);
  bodies->add_omega(0);
  bodies->add_radius(0.001);
  const auto reply = send(core, request);
  ASSERT_TRUE(reply.has_error());
  EXPECT_FALSE(reply.error().fatal());
  EXPECT_NE(reply.error().message().find("grain 7"), std::string::npos) << reply.error().message();
}

// Finite but absurd numbers, found by tests/fuzz: a grain state far from the
// tank once reached an undefined int conversion in the fluid's grain
// mapping, and a huge load carried a grain through the walls to -1.7e36 m,
// where the deposit analysis indexed its bins by it. The failed core then
// refuses a Finish (it once answered it with the failed model's facts).
TEST(HostileMessages, AGrainStateADomainAwayIsRefusedByTheFluidServiceNamingTheGrain) {
  const auto loaded =
      cosim::load_scene(kScenes + "settling/settling_grain.pbtxt",
                        {"fluid.resolution.cells_per_reference=8", "run.end.seconds=0.01",
                         "coupling.force=AVERAGE_TWO_STEPS"});
  for (const auto& [x, radius] : {std::pair{2.25e15, 0.0005}, std::pair{0.01, 9e5}}) {
    cosim::FluidServiceCore core(loaded, "");
    auto request = step_request(0);
    auto* bodies = request.mutable_step()->mutable_bodies();
    bodies->add_id(7);
    bodies->add_x(x);
    bodies->add_y(0.01);
    bodies->add_angle(0);
    bodies->add_vx(0);
    bodies->add_vy(0);
    bodies->add_omega(0);
    bodies->add_radius(radius);
    const auto reply = send(core, request);
    ASSERT_TRUE(reply.has_error()) << x;
    EXPECT_TRUE(reply.error().fatal());
    const std::string message = reply.error().message();
    EXPECT_NE(message.find("grain 7"), std::string::npos) << message;
    EXPECT_NE(message.find("a domain away from the tank"), std::string::npos) << message;
    // A failed model has nothing to finish: no facts of a broken state.
    cosim::wire::Request finish;
    finish.mutable_finish()->set_step(0);
    const auto finished = send(core, finish);
    ASSERT_TRUE(finished.has_error()) << finished.ShortDebugString();
    EXPECT_NE(finished.error().message().find("failed earlier"), std::string::npos)
        << finished.error().message();
  }
}

TEST(HostileMessages, AHugeLoadThatThrowsAGrainOutOfTheTankIsAFatalErrorAndNothingIsFinished) {
  const auto loaded = cosim::load_scene(
      kScenes + "dry_collapse.pbtxt", {"run.end.seconds=0.02", "grains.sample.column_height=0.005",
                                       "grains.sample.column_width=0.005", "grains.gate_x=0.005"});
  cosim::GrainServiceCore core(loaded, testing::TempDir());
  cosim::wire::Request hello;
  hello.mutable_hello()->set_protocol_version(cosim::wire::PROTOCOL_CURRENT);
  hello.mutable_hello()->set_scene_digest(cosim::scene_digest(loaded.scene));
  hello.mutable_hello()->set_engine("dem");
  const auto greeting = send(core, hello);
  ASSERT_TRUE(greeting.has_hello()) << greeting.error().message();
  const int n = greeting.hello().bodies();
  ASSERT_TRUE(send(core, step_request(0)).has_step());
  auto request = step_request(1);
  auto* loads = request.mutable_step()->mutable_loads();
  for (int k = 0; k < n; ++k) {
    loads->add_id(k);
    loads->add_fx(k == 1 ? -1e30 : 0.0);
    loads->add_fy(0);
    loads->add_torque(0);
  }
  const auto reply = send(core, request);
  ASSERT_TRUE(reply.has_error());
  EXPECT_TRUE(reply.error().fatal());
  EXPECT_NE(reply.error().message().find("the grains went unstable"), std::string::npos)
      << reply.error().message();
  cosim::wire::Request finish;
  finish.mutable_finish()->set_step(1);
  const auto finished = send(core, finish);
  ASSERT_TRUE(finished.has_error());
  EXPECT_NE(finished.error().message().find("failed earlier"), std::string::npos)
      << finished.error().message();
}
