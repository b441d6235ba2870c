// The orchestrator's own outputs: summary.json's closing facts as typed JSON,
// probes.csv's units, and the disk estimate that `cosim check` prints and
// that refuses a run the output folder has no room for.
#include <gtest/gtest.h>

#include <string>

#include "bad_input.h"
#include "disk_estimate.h"
#include "io/json.h"
#include "probe_file.h"
#include "run_summary.h"
#include "scene_loader.h"

namespace {

const std::string kScenes = std::string(COSIM_SOURCE_DIR) + "/scenes/";

TEST(RunSummaryFacts, NumbersAreNumbersAndFlagsBooleans) {
  cosim::io::JsonObject facts;
  cosim::set_fact(facts, "nx", "420");
  cosim::set_fact(facts, "tau", "0.5000347");
  cosim::set_fact(facts, "drift", "-1.3e-14");
  cosim::set_fact(facts, "negative", "-7");
  cosim::set_fact(facts, "flag", "true");
  cosim::set_fact(facts, "off", "false");
  cosim::set_fact(facts, "operator", "trt");
  cosim::set_fact(facts, "bound", "none");
  cosim::set_fact(facts, "not_a_number", "nan");
  cosim::set_fact(facts, "infinite", "inf");
  cosim::set_fact(facts, "partly", "12abc");
  cosim::set_fact(facts, "empty", "");
  EXPECT_EQ(facts.dump(0),
            "{\"nx\":420,\"tau\":0.5000347,\"drift\":-1.3e-14,\"negative\":-7,\"flag\":true,"
            "\"off\":false,\"operator\":\"trt\",\"bound\":\"none\",\"not_a_number\":\"nan\","
            "\"infinite\":\"inf\",\"partly\":\"12abc\",\"empty\":\"\"}");
}

TEST(ProbeUnits, EveryColumnOfTheDamBreakHasItsUnit) {
  const auto loaded = cosim::load_scene(kScenes + "dam_break.pbtxt", {});
  const auto units = cosim::probe_column_units(loaded.scene);
  EXPECT_EQ(units.at("t"), "s");
  EXPECT_EQ(units.at("T"), "1");
  for (const auto& probe : loaded.scene.outputs().probes()) {
    EXPECT_TRUE(units.count(probe.name())) << probe.name();
  }
  EXPECT_EQ(units.at("vmax"), "m/s");
  EXPECT_EQ(units.at("vmax_mach"), "1");
}

TEST(DiskEstimate, DefaultSceneCountsItsFramesCheckpointsAndSnapshots) {
  const auto loaded = cosim::load_scene(kScenes + "collapse/spl09.pbtxt", {});
  const cosim::DiskEstimate e = cosim::estimate_disk(loaded);
  // To T = 4 (17960 steps): frames every 1122 steps (T = 0.25 rounded to
  // whole steps) from 0, and one more at the last step (18, as the run
  // writes them); checkpoints every T = 0.5 inside the run (7), snapshots
  // at T = 0, 0.04, 0.08, 0.5, 1, 2, 4 (7).
  EXPECT_EQ(e.field_frames, 18);
  EXPECT_EQ(e.checkpoints, 7);
  EXPECT_EQ(e.checkpoints_kept, 2);  // coupling/checkpoint.h keeps the newest two
  EXPECT_EQ(e.checkpoints_bytes, 2 * e.checkpoint_bytes);
  EXPECT_EQ(e.peak(), e.total() + e.checkpoint_bytes);
  // A checkpoint of spl09 measured 133.7 MB (2637 x 494 cells in double,
  // streamed in place), and its 18 frames to T = 4 334 MB with raw appended
  // data, so 4/3 of that, 445 MB, in base64 (runs of 20 December 2026; this
  // pins the estimate to those measurements).
  EXPECT_NEAR(e.checkpoint_bytes / 133.7e6, 1.0, 0.05);
  EXPECT_NEAR(e.fields_bytes / 445e6, 1.0, 0.10);
  EXPECT_EQ(e.snapshots, 7);
  EXPECT_GT(e.fields_bytes, 0);
  EXPECT_GT(e.grains_bytes, 0);
  EXPECT_GT(e.checkpoints_bytes, 0);
  EXPECT_NEAR(
      e.total(),
      e.fields_bytes + e.grains_bytes + e.checkpoints_bytes + e.snapshots_bytes + e.tables_bytes,
      1.0);
  const std::string text = cosim::describe_disk(e, "runs/collapse_spl09", 1e12);
  EXPECT_NE(text.find("fields:"), std::string::npos) << text;
  EXPECT_NE(text.find("(18 fluid frames"), std::string::npos) << text;
  EXPECT_NE(text.find("checkpoints:"), std::string::npos) << text;
  EXPECT_NE(text.find("; 1.0 TB free"), std::string::npos) << text;
}

TEST(DiskEstimate, FewerFramesAndNoCheckpointsNeedLess) {
  const auto full = cosim::load_scene(kScenes + "collapse/spl09.pbtxt", {});
  const auto fewer =
      cosim::load_scene(kScenes + "collapse/spl09.pbtxt",
                        {"outputs.field_interval.T=1", "run.checkpoint_interval.T=4"});
  const cosim::DiskEstimate a = cosim::estimate_disk(full), b = cosim::estimate_disk(fewer);
  EXPECT_EQ(b.field_frames, 5);
  EXPECT_EQ(b.checkpoints, 0);
  EXPECT_LT(b.fields_bytes, a.fields_bytes / 3);
  EXPECT_EQ(b.checkpoints_bytes, 0);
}

TEST(DiskEstimate, RefusesWithTheFixWhenTheFolderHasNoRoom) {
  const auto loaded = cosim::load_scene(kScenes + "collapse/spl09.pbtxt", {});
  const cosim::DiskEstimate e = cosim::estimate_disk(loaded);
  EXPECT_NO_THROW(cosim::check_free_space(e, "out", e.peak() * 1.01));
  EXPECT_THROW(cosim::check_free_space(e, "out", e.peak() * 0.99), cosim::BadInput);
  EXPECT_NO_THROW(cosim::check_free_space(e, "out", -1));  // unknown: no refusal
  try {
    cosim::check_free_space(e, "out", e.peak() / 2);
    FAIL() << "no refusal";
  } catch (const cosim::BadInput& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("out: the run needs about"), std::string::npos) << message;
    EXPECT_NE(message.find("--out DIR"), std::string::npos) << message;
    EXPECT_NE(message.find("outputs.field_interval"), std::string::npos) << message;
  }
  EXPECT_GT(cosim::free_bytes_at("/nonexistent/deep/folder"), 0);  // the root's space
  EXPECT_EQ(cosim::format_bytes(1.5e9), "1.5 GB");
  EXPECT_EQ(cosim::format_bytes(35e6), "35.0 MB");
  EXPECT_EQ(cosim::format_bytes(410e3), "410.0 kB");
}

}  // namespace
