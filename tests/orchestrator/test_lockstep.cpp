// The lockstep orchestrator, in-process: outputs on integer steps, the
// failure path (exit 3, outputs kept valid), and handshake refusals (exit 2
// before anything is written).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

}  // namespace
