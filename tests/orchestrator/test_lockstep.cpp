// The lockstep orchestrator, in-process: outputs on integer steps, the
// failure path (exit 3, outputs kept valid), handshake refusals (exit 2
// before anything is written), and grain-free runs that send a request only
// when something is due, with the same outputs as one request per step.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bad_input.h"
#include "failing_service_core.h"
#include "fluid_service_core.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

const std::string kDamBreak = std::string(COSIM_SOURCE_DIR) + "/scenes/dam_break.pbtxt";

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("cosim_lockstep_" + name);
  fs::remove_all(folder);
  return folder;
}

// A short, coarse dam break: 20 cells per h0, to T = 0.5.
cosim::LoadedScene short_dam_break(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"fluid.resolution.cells_per_reference=20", "run.end.T=0.5",
                                        "outputs.probe_interval.T=0.1"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return cosim::load_scene(kDamBreak, overrides);
}

TEST(Lockstep, WritesProbesOnScheduleAndASummary) {
  const auto loaded = short_dam_break();
  const fs::path folder = fresh_folder("schedule");
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);

  auto rows = lines(read(folder / "probes.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0],
            "# units: step=1,t=s,T=1,front=m,front_Z=1,column=m,column_H=1,mass=kg/m,vmax=m/s,"
            "vmax_mach=1");
  rows.erase(rows.begin());
  EXPECT_EQ(rows[0], "step,t,T,front,front_Z,column,column_H,mass,vmax,vmax_mach");
  // Rows every round(0.1 T / dt) steps, and always at the last step: the
  // interval is rounded once, so rows sit on exact multiples of it.
  std::vector<long> steps;
  for (size_t i = 1; i < rows.size(); ++i) steps.push_back(std::stol(rows[i]));
  ASSERT_GE(steps.size(), 6u);
  const long every = steps[1];
  EXPECT_EQ(steps[0], 0);
  for (size_t i = 1; i + 1 < steps.size(); ++i) EXPECT_EQ(steps[i], every * static_cast<long>(i));
  EXPECT_GT(steps.back(), steps[steps.size() - 2]);
  EXPECT_LE(steps.back() - steps[steps.size() - 2], every);
  const std::string summary = read(folder / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos);
  EXPECT_NE(summary.find("\"relative_mass_drift\""), std::string::npos);
  EXPECT_TRUE(fs::exists(folder / "profiles" / "surface_T0.csv"));
  EXPECT_TRUE(fs::exists(folder / "snapshots" / "snapshot_T0.png"));
  EXPECT_TRUE(fs::exists(folder / "scene.pbtxt"));
}

TEST(Lockstep, SameSceneTwiceGivesIdenticalProbes) {
  const auto loaded = short_dam_break();
  std::string first;
  for (int run = 0; run < 2; ++run) {
    const fs::path folder = fresh_folder("repeat" + std::to_string(run));
    cosim::RunOptions options{folder.string(), false};
    auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
    ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);
    const std::string probes = read(folder / "probes.csv");
    if (run == 0)
      first = probes;
    else
      EXPECT_EQ(probes, first);
  }
}

TEST(Lockstep, AFailingServiceStopsTheRunWithExit3AndKeepsOutputsValid) {
  const auto loaded = short_dam_break({"outputs.probe_interval.seconds=1e-9"});
  const fs::path folder = fresh_folder("failure");
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  // Wrap the real fluid core: reach it through a fresh in-process participant.
  participants.fluid = std::make_unique<cosim::coupling::InProcessParticipant>(
      "fluid", std::make_unique<cosim::test_support::FailingServiceCore>(
                   std::make_unique<cosim::FluidServiceCore>(loaded, options.output_folder), 5));
  EXPECT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitRunFailure);
  const std::string summary = read(folder / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos);
  EXPECT_NE(summary.find("failed at step 5"), std::string::npos) << summary;
  // Probes every step: the units, the header and steps 0 to 4, each row
  // complete.
  auto rows = lines(read(folder / "probes.csv"));
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0].rfind("# units: step=1,", 0), 0u) << rows[0];
  rows.erase(rows.begin());
  for (const auto& row : rows) EXPECT_EQ(std::count(row.begin(), row.end(), ','), 9) << row;
}

// A service that speaks another protocol version.
class OtherVersionCore : public cosim::ServiceCore {
 public:
  void handle(const cosim::wire::Request&, cosim::wire::Reply& reply) override {
    reply.Clear();
    auto* hello = reply.mutable_hello();
    hello->set_protocol_version(cosim::wire::PROTOCOL_CURRENT + 1);
    hello->set_engine("lbm");
  }
};

TEST(Lockstep, AHandshakeMismatchIsRefusedBeforeAnythingIsWritten) {
  const auto loaded = short_dam_break();
  const fs::path folder = fresh_folder("handshake");
  cosim::RunOptions options{folder.string(), false};
  cosim::Participants participants;
  participants.fluid = std::make_unique<cosim::coupling::InProcessParticipant>(
      "fluid", std::make_unique<OtherVersionCore>());
  try {
    cosim::run_scene(loaded, participants, options);
    FAIL() << "the handshake was accepted";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("protocol version mismatch"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(folder));
}

TEST(Lockstep, TheFluidCoreRefusesAnotherScene) {
  const auto loaded = short_dam_break();
  const auto other = short_dam_break({"fluid.resolution.mach=0.05"});
  const fs::path folder = fresh_folder("digest");
  cosim::RunOptions options{folder.string(), false};
  cosim::Participants participants;
  participants.fluid = std::make_unique<cosim::coupling::InProcessParticipant>(
      "fluid", std::make_unique<cosim::FluidServiceCore>(other, options.output_folder));
  try {
    cosim::run_scene(loaded, participants, options);
    FAIL() << "the handshake was accepted";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("scene digest mismatch"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(folder));
}

TEST(Lockstep, ADryGrainSceneRunsThroughTheGrainService) {
  const auto loaded =
      cosim::load_scene(std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt",
                        {"run.end.seconds=0.02", "grains.sample.column_height=0.01"});
  const fs::path folder = fresh_folder("dry");
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);
  const auto rows = lines(read(folder / "probes.csv"));
  ASSERT_GE(rows.size(), 3u);
  EXPECT_EQ(rows[0],
            "# units: step=1,t=s,T=1,grains_front=m,grains_kinetic_energy=J/m,grains_mean_vx=m/s,"
            "grains_mean_vy=m/s");
  EXPECT_EQ(rows[1], "step,t,T,grains_front,grains_kinetic_energy,grains_mean_vx,grains_mean_vy");
  EXPECT_TRUE(fs::exists(folder / "final_state.csv"));
  EXPECT_NE(read(folder / "summary.json").find("\"runout_m\""), std::string::npos);
}

// Counts the step requests that reach the fluid core, and the steps they cover.
class CountingCore : public cosim::ServiceCore {
 public:
  explicit CountingCore(std::unique_ptr<cosim::ServiceCore> inner) : inner_(std::move(inner)) {}
  void handle(const cosim::wire::Request& request, cosim::wire::Reply& reply) override {
    if (request.has_step()) ++requests;
    inner_->handle(request, reply);
  }
  int requests = 0;

 private:
  std::unique_ptr<cosim::ServiceCore> inner_;
};

// Every file under `folder`, by relative path, with its bytes; summary.json
// and the checkpoints, which hold wall times, by name only.
std::map<std::string, std::string> outputs_of(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = fs::relative(entry.path(), folder).string();
    if (name == "summary.json" || name.rfind("checkpoints", 0) == 0) {
      files[name] = "";
      continue;
    }
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    files[name] = bytes.str();
  }
  return files;
}

TEST(Lockstep, AGrainFreeRunSendsARequestOnlyWhenSomethingIsDue) {
  // Probes every 0.1 T, a profile, a snapshot, fields and checkpoints off the
  // probe grid: every output and checkpoint must still land on its step.
  auto loaded =
      short_dam_break({"outputs.field_interval.T=0.25", "run.checkpoint_interval.T=0.17"});
  loaded.scene.mutable_outputs()->add_profiles()->set_t(0.33);
  loaded.scene.mutable_outputs()->add_snapshots()->set_t(0.33);
  std::map<std::string, std::string> reference;
  int64_t total_steps = 0;
  for (const bool batched : {false, true}) {
    const fs::path folder = fresh_folder(batched ? "batched" : "per_step");
    cosim::RunOptions options{folder.string(), false};
    options.batch_grain_free = batched;
    auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
    auto counting = std::make_unique<CountingCore>(
        std::make_unique<cosim::FluidServiceCore>(loaded, options.output_folder));
    CountingCore* counter = counting.get();
    participants.fluid =
        std::make_unique<cosim::coupling::InProcessParticipant>("fluid", std::move(counting));
    ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitDone);
    const auto rows = lines(read(folder / "probes.csv"));
    ASSERT_GT(rows.size(), 2u);
    if (!batched) {
      total_steps = std::stol(rows.back());
      EXPECT_EQ(counter->requests, total_steps + 1);  // steps 0..N
      reference = outputs_of(folder);
      continue;
    }
    // Step 0, then a request per output or checkpoint, plus the few of the
    // ramp that finds how many steps fit in the wall-time budget.
    EXPECT_LT(counter->requests, total_steps / 4) << total_steps << " steps";
    const auto files = outputs_of(folder);
    ASSERT_EQ(files.size(), reference.size());
    for (const auto& [name, bytes] : reference) {
      ASSERT_TRUE(files.count(name)) << name;
      EXPECT_TRUE(files.at(name) == bytes) << name << " differs";
    }
  }
}

TEST(Lockstep, AFailureInsideARequestForSeveralStepsNamesTheFailingStep) {
  // The runtime detector's scene (tests/cli/stability_detector.sh) with
  // probes far apart: the fluid fails inside a request for many steps.
  const auto loaded = cosim::load_scene(
      kDamBreak,
      {"fluid.h0=0.0143", "fluid.resolution.mach=0.25", "fluid.resolution.cells_per_reference=10",
       "outputs.field_interval.T=100", "domain.length=0.2", "outputs.probe_interval.T=1"});
  const fs::path folder = fresh_folder("unstable");
  cosim::RunOptions options{folder.string(), false};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  ASSERT_EQ(cosim::run_scene(loaded, participants, options), cosim::kExitRunFailure);
  const std::string summary = read(folder / "summary.json");
  const std::string marker = "the fluid became unstable at step ";
  const size_t at = summary.find(marker);
  ASSERT_NE(at, std::string::npos) << summary;
  const long step = std::stol(summary.substr(at + marker.size()));
  EXPECT_NE(summary.find("service failed at step " + std::to_string(step) + ":"), std::string::npos)
      << summary;
  EXPECT_NE(summary.find("\"steps\": " + std::to_string(step - 1) + ","), std::string::npos)
      << summary;
}

TEST(Lockstep, TheFluidCoreAdvancesSeveralStepsPerRequestAndRefusesAGap) {
  const auto loaded = short_dam_break();
  cosim::FluidServiceCore core(loaded, fresh_folder("core").string());
  cosim::wire::Request request;
  cosim::wire::Reply reply;
  request.mutable_step()->set_step(0);
  core.handle(request, reply);
  ASSERT_TRUE(reply.has_step());
  request.mutable_step()->set_step(10);
  request.mutable_step()->set_steps(10);
  core.handle(request, reply);
  ASSERT_TRUE(reply.has_step()) << reply.DebugString();
  EXPECT_EQ(reply.step().step(), 10);
  // A request whose first step is not the next one is refused, naming it.
  request.mutable_step()->set_step(30);
  request.mutable_step()->set_steps(10);
  core.handle(request, reply);
  ASSERT_TRUE(reply.has_error());
  EXPECT_NE(reply.error().message().find("step 21 requested after step 10"), std::string::npos)
      << reply.error().message();
  // Nor may one reach past the run's end (it would step without bound).
  request.mutable_step()->set_step(int64_t{1} << 62);
  request.mutable_step()->set_steps((int64_t{1} << 62) - 10);
  core.handle(request, reply);
  ASSERT_TRUE(reply.has_error());
  EXPECT_NE(reply.error().message().find("past the run's last step"), std::string::npos)
      << reply.error().message();
  // The service keeps serving the good peer.
  request.mutable_step()->set_step(11);
  request.mutable_step()->set_steps(1);
  core.handle(request, reply);
  EXPECT_TRUE(reply.has_step()) << reply.DebugString();
}

}  // namespace
