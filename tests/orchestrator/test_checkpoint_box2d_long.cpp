// How far a resumed Box2D run departs from the uninterrupted one (Box2D
// cannot save its contact cache, docs/checkpoints.md), on the full dry
// collapse (215 discs, 0.45 s), for resumes early, mid-collapse and late; the
// custom DEM on the same scene departs by exactly zero. Prints key=value
// lines (quoted in docs/checkpoints.md) and checks that a resumed Box2D run
// stays a collapse of the same column: every grain finite and inside the
// domain, the departure shrinking the later the resume (the restored state
// is the saved one; only the lost contact cache perturbs it, and the
// perturbation has less time to grow), and below a tenth of a grain
// diameter on average for the late resume (measured: 0.04). LAMMPS is
// measured and checked as Box2D (its state bytes hold no contact history;
// this scene's law keeps none): measured 2.3, 0.60 and 9.2e-6 diameters on
// average for the resumes at 0.05, 0.15 and 0.35 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "checkpoint.h"
#include "failing_service_core.h"
#include "grain_service_core.h"
#include "in_process_participant.h"
#include "lockstep.h"
#include "scene_loader.h"

namespace fs = std::filesystem;

namespace {

struct Grain {
  double x, y, r;
};

std::vector<Grain> final_state(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("#", 0) == 0) {
  }  // the units line, then the header
  std::vector<Grain> grains;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    grains.push_back({v.at(1), v.at(2), v.at(3)});
  }
  return grains;
}

double summary_number(const fs::path& folder, const std::string& key) {
  std::ifstream in(folder / "summary.json");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  // Facts are JSON numbers.
  const auto at = text.find("\"" + key + "\": ");
  if (at == std::string::npos) return NAN;
  return std::stod(text.substr(at + key.size() + 4));
}

int run(const cosim::LoadedScene& loaded, const fs::path& folder, bool resume,
        int64_t failing_step = 0) {
  cosim::RunOptions options{folder.string(), false, nullptr, resume};
  auto participants = cosim::make_in_process_participants(loaded, options.output_folder);
  if (failing_step > 0) {
    participants.grain = std::make_unique<cosim::coupling::InProcessParticipant>(
        "grain", std::make_unique<cosim::test_support::FailingServiceCore>(
                     std::make_unique<cosim::GrainServiceCore>(loaded, options.output_folder),
                     failing_step));
  }
  return cosim::run_scene(loaded, participants, options);
}

fs::path folder_for(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("cosim_box2d_resume_" + name);
  fs::remove_all(folder);
  return folder;
}

void measure(const std::string& engine) {
  const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/dry_collapse.pbtxt";
  // A checkpoint every 0.05 s (every 6 or so frames of 100 Box2D steps).
  const auto loaded =
      cosim::load_scene(scene, {"grains.engine=" + engine, "run.checkpoint_interval.seconds=0.05"});
  const cosim::GrainServiceCore probe(loaded, "");
  const auto every = cosim::make_checkpoint_schedule(loaded.scene, probe.dt(), 1 << 30).every;
  const fs::path whole = folder_for(engine + "_whole");
  ASSERT_EQ(run(loaded, whole, false), cosim::kExitDone);
  const auto reference = final_state(whole / "final_state.csv");
  const double runout = summary_number(whole, "runout_m");
  double mean_diameter = 0;
  for (const auto& g : reference) mean_diameter += 2 * g.r / static_cast<double>(reference.size());
  std::printf("engine=%s grains=%zu runout_m=%.6g checkpoint_every_steps=%lld\n", engine.c_str(),
              reference.size(), runout, static_cast<long long>(every));

  double previous_shift = INFINITY;
  for (const int checkpoints : {1, 3, 7}) {  // resume at 0.05, 0.15 and 0.35 s
    const fs::path folder = folder_for(engine + "_" + std::to_string(checkpoints));
    ASSERT_EQ(run(loaded, folder, false, checkpoints * every + 1), cosim::kExitRunFailure);
    ASSERT_EQ(run(loaded, folder, true), cosim::kExitDone);
    const auto resumed = final_state(folder / "final_state.csv");
    ASSERT_EQ(resumed.size(), reference.size());
    double max_shift = 0, mean_shift = 0;
    for (size_t i = 0; i < resumed.size(); ++i) {
      ASSERT_TRUE(std::isfinite(resumed[i].x) && std::isfinite(resumed[i].y));
      EXPECT_GE(resumed[i].x, 0);
      EXPECT_LE(resumed[i].x, loaded.scene.domain().length());
      EXPECT_GE(resumed[i].y, 0);
      const double shift = std::hypot(resumed[i].x - reference[i].x, resumed[i].y - reference[i].y);
      max_shift = std::max(max_shift, shift);
      mean_shift += shift / static_cast<double>(resumed.size());
    }
    const double resumed_runout = summary_number(folder, "runout_m");
    std::printf(
        "engine=%s resume_at_s=%.3f mean_shift_diameters=%.4g max_shift_diameters=%.4g "
        "runout_m=%.6g runout_relative_change=%.4g\n",
        engine.c_str(), static_cast<double>(checkpoints * every) * probe.dt(),
        mean_shift / mean_diameter, max_shift / mean_diameter, resumed_runout,
        resumed_runout / runout - 1);
    if (engine == "dem") {
      EXPECT_EQ(max_shift, 0.0) << "the DEM resumes bit-identically";
    } else {
      EXPECT_LT(mean_shift / mean_diameter, previous_shift) << "at " << checkpoints;
      if (checkpoints == 7) {
        EXPECT_LT(mean_shift / mean_diameter, 0.1);
      }
    }
    previous_shift = mean_shift / mean_diameter;
  }
  if (engine == "box2d") {
    // The scale: the same collapse from another sample (seed).
    const auto other = cosim::load_scene(scene, {"grains.engine=box2d", "grains.sample.seed=12"});
    const fs::path folder = folder_for("box2d_seed12");
    ASSERT_EQ(run(other, folder, false), cosim::kExitDone);
    std::printf("engine=box2d seed=12 runout_m=%.6g runout_relative_change=%.4g\n",
                summary_number(folder, "runout_m"),
                summary_number(folder, "runout_m") / runout - 1);
  }
}

TEST(CheckpointBox2d, ResumedRunDepartureIsMeasured) {
  measure("box2d");
}

TEST(CheckpointBox2d, DemOnTheSameSceneDepartsByZero) {
  measure("dem");
}

TEST(CheckpointBox2d, LammpsResumedRunDepartureIsMeasured) {
  measure("lammps");
}

}  // namespace
