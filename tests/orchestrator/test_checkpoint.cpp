// Checkpoint and restart, in-process: a run stopped after a checkpoint and
// resumed with --resume gives byte-identical outputs (probes.csv, field
// frames and series, profiles, snapshots, final grain state, deposit) to the
// uninterrupted run, for the custom DEM (dry collapse), the LBM (dam break)
// and the shallow-water model; bad resumes are refused as bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>

#include "bad_input.h"
#include "checkpoint.h"
#include "failing_service_core.h"
#include "fluid_service_core.h"
#include "grain_service_core.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "output_schedule.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

const std::string kScenes = std::string(COSIM_SOURCE_DIR) + "/scenes/";

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("cosim_checkpoint_" + name);
  fs::remove_all(folder);
  return folder;
}

// Every file a run wrote, by relative path, but summary.json (wall times) and
// the checkpoints themselves.
std::map<std::string, std::string> outputs_of(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), folder).generic_string();
    if (relative == "summary.json" || relative.rfind(cosim::kCheckpointsFolder, 0) == 0) continue;
    files[relative] = read(entry.path());
  }
  return files;
}

// summary.json without its wall-time lines (one key a line): what remains
// (steps, conservation, the services' facts: run-out, settling time, mass
// drift...) must be the same for a resumed run.
std::string summary_without_timing(const std::string& text) {
  std::stringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    bool timing = false;
    for (const char* key : {"\"wall_time_s\"", "\"steps_per_second\"", "\"compute_s\"",
                            "\"messaging_and_waiting_s\"", "\"fluid_wall_seconds\"", "\"mlups\"",
                            "\"date\""}) {  // the provenance's date: when this part started
      timing = timing || line.find(key) != std::string::npos;
    }
    if (!timing) out += line + "\n";
  }
  return out;
}

// Records the first step the run performs.
class FirstStep : public cosim::RunObserver {
 public:
  void observe(const cosim::StepObservation& o) override {
    if (first < 0) first = o.step;
  }
  void finished(const std::string&, const std::string&) override {}
  int64_t first = -1;
};

// Runs the scene in-process into folder; the `failing` participant ("fluid"
// or "grain") fails at failing_step (0: none), as an engine blowing up would.
int run(const cosim::LoadedScene& loaded, const fs::path& folder, bool resume,
        const std::string& failing = "", int64_t failing_step = 0,
        cosim::RunObserver* observer = nullptr) {
  cosim::RunOptions options{folder.string(), false, observer, resume};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  if (failing == "fluid") {
    participants.fluid = std::make_unique<cosim::coupling::InProcessParticipant>(
        "fluid", std::make_unique<cosim::test_support::FailingServiceCore>(
                     std::make_unique<cosim::FluidServiceCore>(loaded, options.output_folder),
                     failing_step));
  } else if (failing == "grain") {
    participants.grain = std::make_unique<cosim::coupling::InProcessParticipant>(
        "grain", std::make_unique<cosim::test_support::FailingServiceCore>(
                     std::make_unique<cosim::GrainServiceCore>(loaded, options.output_folder),
                     failing_step));
  }
  return cosim::run_scene(loaded, participants, options);
}

struct Plan {
  int64_t total_steps = 0;
  int64_t checkpoint_every = 0;
};

Plan plan_of(const cosim::LoadedScene& loaded, double dt) {
  Plan plan;
  plan.total_steps = cosim::make_output_schedule(loaded.scene, dt).total_steps;
  plan.checkpoint_every = cosim::make_checkpoint_schedule(loaded.scene, dt, plan.total_steps).every;
  return plan;
}

// The uninterrupted run, then the same scene failing 3.5 checkpoint
// intervals in and resumed: identical outputs, and the resumed run starts
// right after the third checkpoint.
void expect_resume_is_identical(const cosim::LoadedScene& loaded, const Plan& plan,
                                const std::string& failing, const std::string& name) {
  ASSERT_GT(plan.checkpoint_every, 0);
  const int64_t failing_step = 3 * plan.checkpoint_every + plan.checkpoint_every / 2;
  ASSERT_LT(failing_step, plan.total_steps) << "the scene is too short for the test";

  const fs::path whole = fresh_folder(name + "_whole");
  ASSERT_EQ(run(loaded, whole, false), cosim::kExitDone);

  const fs::path interrupted = fresh_folder(name + "_interrupted");
  ASSERT_EQ(run(loaded, interrupted, false, failing, failing_step), cosim::kExitRunFailure);
  // Only the last two complete checkpoints are kept.
  std::vector<std::string> kept;
  for (const auto& e : fs::directory_iterator(interrupted / cosim::kCheckpointsFolder)) {
    kept.push_back(e.path().filename().string());
  }
  std::sort(kept.begin(), kept.end());
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(fs::path(cosim::checkpoint_folder(".", 3 * plan.checkpoint_every)).filename(), kept[1]);

  FirstStep first;
  ASSERT_EQ(run(loaded, interrupted, true, "", 0, &first), cosim::kExitDone);
  EXPECT_EQ(first.first, 3 * plan.checkpoint_every + 1);

  const auto expected = outputs_of(whole);
  const auto resumed = outputs_of(interrupted);
  ASSERT_GT(expected.size(), 2u);
  EXPECT_EQ(resumed.size(), expected.size());
  for (const auto& [path, content] : expected) {
    auto it = resumed.find(path);
    ASSERT_NE(it, resumed.end()) << path << " missing from the resumed run";
    EXPECT_TRUE(it->second == content) << path << " differs from the uninterrupted run";
  }
  // summary.json covers the whole run.
  const std::string summary = read(interrupted / "summary.json");
  EXPECT_EQ(summary_without_timing(summary), summary_without_timing(read(whole / "summary.json")));
  EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"steps\": " + std::to_string(plan.total_steps) + ","), std::string::npos)
      << summary;
}

// A small dry column (a few dozen discs), 0.02 s in DEM frames.
cosim::LoadedScene small_dry_collapse(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {"run.end.seconds=0.02",
                                        "grains.sample.column_height=0.005",
                                        "grains.sample.column_width=0.005",
                                        "grains.gate_x=0.005",
                                        "run.checkpoint_interval.seconds=0.004",
                                        "outputs.field_interval.seconds=0.003"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return cosim::load_scene(kScenes + "dry_collapse.pbtxt", overrides);
}

TEST(Checkpoint, DryCollapseWithTheDemResumesBitIdentically) {
  const auto loaded = small_dry_collapse();
  const cosim::GrainServiceCore probe(loaded, "");
  const Plan plan = plan_of(loaded, probe.dt());
  expect_resume_is_identical(loaded, plan, "grain", "dem");
}

// The coarse dam break of the lockstep tests, with field frames.
cosim::LoadedScene short_dam_break(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides = {
      "fluid.resolution.cells_per_reference=20", "run.end.T=0.5", "outputs.probe_interval.T=0.02",
      "outputs.field_interval.T=0.05", "run.checkpoint_interval.T=0.1"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return cosim::load_scene(kScenes + "dam_break.pbtxt", overrides);
}

TEST(Checkpoint, LbmDamBreakResumesBitIdentically) {
  const auto loaded = short_dam_break();
  const cosim::FluidServiceCore probe(loaded, "");
  expect_resume_is_identical(loaded, plan_of(loaded, probe.dt()), "fluid", "lbm");
}

// Grains in water: the two settling discs of the drafting test, coarse and
// short. The fluid's checkpoint carries the grain map and the loads of the
// last two steps (the force is averaged over two), the grain's its engine.
TEST(Checkpoint, CoupledSettlingResumesBitIdentically) {
  const auto loaded = cosim::load_scene(
      kScenes + "settling/settling_grain.pbtxt",
      {"grains.grain_file=two_grains.csv", "domain.length=0.012", "fluid.water[0].x1=0.012",
       "fluid.resolution.cells_per_reference=8", "coupling.hydraulic_radius_factor=0.75",
       "coupling.force=AVERAGE_TWO_STEPS", "run.end.seconds=0.02",
       "outputs.probe_interval.seconds=0.001", "run.checkpoint_interval.seconds=0.004"});
  const cosim::FluidServiceCore probe(loaded, "");
  expect_resume_is_identical(loaded, plan_of(loaded, probe.dt()), "fluid", "coupled");
}

TEST(Checkpoint, ShallowWaterResumesBitIdentically) {
  const auto loaded = cosim::load_scene(kScenes + "wet_dam_break_shallow_water.pbtxt",
                                        {"run.checkpoint_interval.T=3"});
  const cosim::FluidServiceCore probe(loaded, "");
  expect_resume_is_identical(loaded, plan_of(loaded, probe.dt()), "fluid", "shallow_water");
}

// A service's state saved, restored into a fresh core and saved again gives
// the same bytes: nothing it saves is lost on the way back (engine, step,
// gate, front history, frame series, initial mass).
template <typename Core>
void expect_state_round_trip(const cosim::LoadedScene& loaded, int64_t steps,
                             const std::string& name) {
  const fs::path folder = fresh_folder(name + "_round_trip");
  fs::create_directories(folder);
  Core core(loaded, folder.string());
  cosim::wire::Request request;
  cosim::wire::Reply reply;
  for (int64_t step = 0; step <= steps; ++step) {
    request.mutable_step()->set_step(step);
    request.mutable_step()->mutable_outputs()->set_probes(true);
    request.mutable_step()->mutable_outputs()->set_fields(step % 3 == 0);
    core.handle(request, reply);
    ASSERT_TRUE(reply.has_step()) << reply.DebugString();
  }
  // Each core derives its file from its run folder; the first save is kept
  // aside before the restored core saves over it.
  const fs::path saved =
      cosim::service_state_path(cosim::checkpoint_folder(folder.string(), steps),
                                std::is_same_v<Core, cosim::GrainServiceCore> ? "grain" : "fluid");
  auto save = [&](Core& c, const fs::path& copy) {
    request.mutable_checkpoint()->set_step(steps);
    c.handle(request, reply);
    ASSERT_TRUE(reply.has_checkpoint()) << reply.DebugString();
    fs::copy_file(saved, copy, fs::copy_options::overwrite_existing);
  };
  save(core, folder / "first.state");
  Core restored(loaded, folder.string());
  request.mutable_restore()->set_step(steps);
  restored.handle(request, reply);
  ASSERT_TRUE(reply.has_restore()) << reply.DebugString();
  save(restored, folder / "second.state");
  const std::string first = read(folder / "first.state");
  EXPECT_GT(first.size(), 100u);
  EXPECT_TRUE(first == read(folder / "second.state"));
  // The state lists the frames written: steps 0, 3, 6, ...
  cosim::wire::ServiceState state;
  ASSERT_TRUE(state.ParseFromString(first));
  EXPECT_EQ(state.series_size(), steps / 3 + 1);
  EXPECT_EQ(state.step(), steps);
}

TEST(Checkpoint, ServiceStatesSurviveARoundTrip) {
  expect_state_round_trip<cosim::GrainServiceCore>(small_dry_collapse(), 10, "grain");
  expect_state_round_trip<cosim::FluidServiceCore>(short_dam_break(), 10, "fluid");
  // The grain state holds the gate and the front history.
  cosim::wire::ServiceState state;
  ASSERT_TRUE(state.ParseFromString(
      read(fs::temp_directory_path() / "cosim_checkpoint_grain_round_trip" / "first.state")));
  EXPECT_TRUE(state.gate_released());
  EXPECT_EQ(state.fronts_size(), 11);
}

TEST(Checkpoint, ResumingAFolderWithoutACheckpointIsBadInput) {
  const auto plain = cosim::load_scene(
      kScenes + "dry_collapse.pbtxt", {"run.end.seconds=0.005", "grains.sample.column_height=0.005",
                                       "grains.sample.column_width=0.005", "grains.gate_x=0.005"});
  const fs::path folder = fresh_folder("none");
  ASSERT_EQ(run(plain, folder, false), cosim::kExitDone);
  const std::string probes = read(folder / "probes.csv");
  try {
    run(plain, folder, true);
    FAIL() << "resumed without a checkpoint";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("no complete checkpoint"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(folder / "probes.csv"), probes);  // nothing touched
  try {
    run(plain, fresh_folder("missing"), true);
    FAIL() << "resumed a missing folder";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("no such folder"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, ResumingWithAnotherSceneIsBadInput) {
  const auto loaded = small_dry_collapse({"run.end.seconds=0.01"});
  const fs::path folder = fresh_folder("other_scene");
  const cosim::GrainServiceCore probe(loaded, "");
  const Plan plan = plan_of(loaded, probe.dt());
  ASSERT_EQ(run(loaded, folder, false, "grain", plan.checkpoint_every + 1), cosim::kExitRunFailure);
  const std::string probes = read(folder / "probes.csv");
  const auto other = small_dry_collapse({"run.end.seconds=0.01", "grains.material.density=2600"});
  try {
    run(other, folder, true);
    FAIL() << "resumed another scene's checkpoint";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(folder / "probes.csv"), probes);
  // A damaged service state is refused by the service, before anything is written.
  const std::string state = cosim::service_state_path(
      cosim::checkpoint_folder(folder.string(), plan.checkpoint_every), "grain");
  std::ofstream(state, std::ios::binary) << "not a checkpoint";
  try {
    run(loaded, folder, true);
    FAIL() << "resumed a damaged checkpoint";
  } catch (const cosim::BadInput& e) {
    EXPECT_NE(std::string(e.what()).find("grain.state: the grain checkpoint is damaged"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(read(folder / "probes.csv"), probes);
}

}  // namespace
