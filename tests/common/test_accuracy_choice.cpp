// --accuracy: the scene-kind classifier, the sweep table's parsing, and the
// choice of the cheapest row per target (common/accuracy_choice.h), against
// the fixture tests/common/accuracy_choices_fixture.csv (made-up numbers in
// the sweep's schema).
#include "accuracy_choice.h"

#include <google/protobuf/descriptor.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "scene_loader.h"

namespace cosim {
namespace {

const std::string kSource = COSIM_SOURCE_DIR;
const std::string kFixture = kSource + "/tests/common/accuracy_choices_fixture.csv";

LoadedScene scene_file(const std::string& relative,
                       const std::vector<std::string>& overrides = {}) {
  return parse_scene(kSource + "/scenes/" + relative, overrides);
}

std::string bad_input_message(const std::function<void()>& action) {
  try {
    action();
  } catch (const BadInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected BadInput";
  return "";
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

TEST(AccuracyTarget, OnlyTheSweepsTargets) {
  EXPECT_DOUBLE_EQ(parse_accuracy_target("1%"), 0.01);
  EXPECT_DOUBLE_EQ(parse_accuracy_target("3%"), 0.03);
  EXPECT_DOUBLE_EQ(parse_accuracy_target("10%"), 0.10);
  for (const std::string bad : {"5%", "0.03", "3", "", "3 %", "-1%"}) {
    const std::string message = bad_input_message([&] { parse_accuracy_target(bad); });
    EXPECT_NE(message.find("choose 1%, 3% or 10%"), std::string::npos) << bad << ": " << message;
  }
}

TEST(SceneKind, TheRepositoryScenes) {
  struct Expected {
    const char* scene;
    SceneKind kind;
    const char* sweep_case;
  } const cases[] = {
      {"dam_break.pbtxt", SceneKind::kDamBreak, "wet_dam_break"},
      {"wet_dam_break.pbtxt", SceneKind::kDamBreak, "wet_dam_break"},
      {"tank_at_rest.pbtxt", SceneKind::kStandingWave, "standing_wave"},
      {"settling/settling_grain.pbtxt", SceneKind::kSettlingGrain, "settling_grain"},
      {"collapse/spl09.pbtxt", SceneKind::kCollapse, "spl09_collapse"},
      {"collapse/spl05.pbtxt", SceneKind::kCollapse, "spl09_collapse"},
      {"dry_collapse.pbtxt", SceneKind::kDry, ""},
      {"wet_dam_break_shallow_water.pbtxt", SceneKind::kShallowWater, ""},
  };
  for (const auto& c : cases) {
    const SceneClassification k = classify_scene(scene_file(c.scene));
    EXPECT_EQ(k.kind, c.kind) << c.scene << ": " << k.reason;
    EXPECT_EQ(k.sweep_case, c.sweep_case) << c.scene;
    EXPECT_FALSE(k.reason.empty()) << c.scene;
  }
  // The dry bed is named as such: the wet-bed case only stands in for it.
  EXPECT_NE(classify_scene(scene_file("dam_break.pbtxt")).reason.find("dry-bed"),
            std::string::npos);
  // spl09's cells count per mean grain diameter (0.8 to 1.2 mm).
  const SceneClassification spl09 = classify_scene(scene_file("collapse/spl09.pbtxt"));
  EXPECT_NEAR(spl09.sweep_reference_length, 1e-3, 0.1e-3);
  EXPECT_NE(spl09.reason.find("407 grains"), std::string::npos) << spl09.reason;
}

const char* kOpenChannel = R"(
name: "channel"
domain { length: 1 height: 0.2
  left { kind: PERIODIC } right { kind: PERIODIC } bottom { kind: NO_SLIP } top { kind: NO_SLIP } }
fluid { density: 1000 kinematic_viscosity: 1e-6 h0: 0.2
  water { x0: 0 x1: 1 y0: 0 y1: 0.2 }
  resolution { cells_per_reference: 20 } }
run { end { T: 1 } }
)";

const char* kGeneratedColumnInWater = R"(
name: "column"
domain { length: 0.1 height: 0.05 }
fluid { density: 1000 kinematic_viscosity: 1e-6 h0: 0.04
  water { x0: 0 x1: 0.1 y0: 0 y1: 0.04 }
  resolution { cells_per_reference: 8 reference_length: 0.001 } }
grains { engine: "dem" material { density: 2500 } contact { k_n: 5e5 alpha: 0.3 }
  sample { beta_a: 2 beta_b: 2 d_min: 0.8e-3 d_max: 1.2e-3 column_width: 0.01
           column_height: 0.02 count: 0 seed: 1 } }
run { end { T: 1 } }
)";

TEST(SceneKind, SceneTextCases) {
  const SceneClassification channel = classify_scene(parse_scene_text(kOpenChannel, "channel"));
  EXPECT_EQ(channel.kind, SceneKind::kNotCovered);
  EXPECT_TRUE(channel.sweep_case.empty());
  const SceneClassification column =
      classify_scene(parse_scene_text(kGeneratedColumnInWater, "column"));
  EXPECT_EQ(column.kind, SceneKind::kCollapse);
  EXPECT_DOUBLE_EQ(column.sweep_reference_length, 1e-3);
  // One box of level water with a step in it is still level; one beside a
  // dry strip is not.
  LoadedScene split = scene_file("tank_at_rest.pbtxt");
  auto* fluid = split.scene.mutable_fluid();
  fluid->mutable_water(0)->set_x1(0.04);
  auto* second = fluid->add_water();
  *second = fluid->water(0);
  second->set_x0(0.04);
  second->set_x1(0.1);
  EXPECT_EQ(classify_scene(split).kind, SceneKind::kStandingWave);
  second->set_x0(0.05);
  EXPECT_EQ(classify_scene(split).kind, SceneKind::kDamBreak);
}

// fluid.surface_wave comes with the standing-wave scene of the sweep; until
// the schema has it, there is no way to write such a scene.
TEST(SceneKind, SurfaceWaveMakesAStandingWave) {
  LoadedScene scene = scene_file("wet_dam_break.pbtxt");
  auto* fluid = scene.scene.mutable_fluid();
  const auto* field = fluid->GetDescriptor()->FindFieldByName("surface_wave");
  if (field == nullptr) GTEST_SKIP() << "fluid.surface_wave is not in the schema yet";
  fluid->GetReflection()->MutableMessage(fluid, field);
  EXPECT_EQ(classify_scene(scene).kind, SceneKind::kStandingWave);
}

TEST(AccuracyTable, ParsesTheFixture) {
  const AccuracyTable table = read_accuracy_table(kFixture);
  ASSERT_EQ(table.rows.size(), 10u);
  const AccuracyRow& dam = table.rows[3];
  EXPECT_EQ(dam.sweep_case, "wet_dam_break");
  EXPECT_DOUBLE_EQ(dam.target, 0.03);
  EXPECT_EQ(dam.method, "trt+smagorinsky, double");  // quoted, with a comma
  EXPECT_EQ(dam.resolution, "20");
  EXPECT_DOUBLE_EQ(dam.error, 0.021);
  EXPECT_DOUBLE_EQ(dam.cpu_s, 41);
  ASSERT_EQ(dam.overrides.size(), 5u);
  EXPECT_EQ(dam.overrides[0], "fluid.resolution.cells_per_reference=20");
  EXPECT_EQ(dam.overrides[4], "run.end.T=5");
  EXPECT_EQ(dam.source, kFixture + ":8");
}

TEST(AccuracyTable, CheapestRowPerTarget) {
  const AccuracyTable table = read_accuracy_table(kFixture);
  // Two rows meet 3%, and the 1% row does too: the cheapest is taken.
  const auto settling3 = cheapest_row(table, "settling_grain", 0.03);
  ASSERT_TRUE(settling3);
  EXPECT_DOUBLE_EQ(settling3->cpu_s, 80);
  const auto settling1 = cheapest_row(table, "settling_grain", 0.01);
  ASSERT_TRUE(settling1);
  EXPECT_DOUBLE_EQ(settling1->cpu_s, 300);
  const auto settling10 = cheapest_row(table, "settling_grain", 0.10);
  ASSERT_TRUE(settling10);
  EXPECT_DOUBLE_EQ(settling10->cpu_s, 40);
  EXPECT_FALSE(cheapest_row(table, "wet_dam_break", 0.01));
  EXPECT_FALSE(cheapest_row(table, "spl09_collapse", 0.03));
}

TEST(AccuracyChoice, TakesOnlyResolutionPrecisionOperatorBoundary) {
  const LoadedScene scene = scene_file("settling/settling_grain.pbtxt");
  const AccuracyTable table = read_accuracy_table(kFixture);
  const AccuracyChoice choice = choose_accuracy(scene, 0.03, table, {});
  ASSERT_TRUE(choice.row);
  EXPECT_DOUBLE_EQ(choice.row->cpu_s, 80);
  EXPECT_EQ(choice.applied, (std::vector<std::string>{"fluid.resolution.cells_per_reference=10",
                                                      "coupling.boundary=INTERPOLATED_BOUNCE_BACK",
                                                      "fluid.precision=DOUBLE"}));
  EXPECT_EQ(choice.not_taken,
            (std::vector<std::string>{"grains.engine=box2d", "coupling.scheme=PARALLEL"}));
  EXPECT_TRUE(choice.yours.empty());
  ASSERT_EQ(choice.alternatives.size(), 3u);
  EXPECT_TRUE(choice.warnings.empty());
  const std::string text = describe_accuracy_choice(choice);
  for (const char* expected : {"one grain in water", "error 2.8%", "cpu 80 s",
                               "--set fluid.resolution.cells_per_reference=10",
                               "1%: ", "10%: ", "not taken", "--set grains.engine=box2d"}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected << "\n" << text;
  }
}

TEST(AccuracyChoice, TheCommittedTableGivesARunnableSettlingScene) {
  // docs/figures/accuracy_choices.csv, as scripts/cosim sweep wrote it: the
  // settling rows carry the force treatment they ran with, and the chosen
  // scene passes validation and the guard (HOLD would be refused there).
  const std::string committed = kSource + "/docs/figures/accuracy_choices.csv";
  const AccuracyTable table = read_accuracy_table(committed);
  const AccuracyChoice choice =
      choose_accuracy(scene_file("settling/settling_grain.pbtxt"), 0.03, table, {});
  ASSERT_TRUE(choice.row);
  EXPECT_TRUE(contains(choice.applied, "coupling.force=AVERAGE_TWO_STEPS"));
  const LoadedScene loaded =
      load_scene(kSource + "/scenes/settling/settling_grain.pbtxt", choice.applied);
  EXPECT_EQ(loaded.scene.coupling().force(), scene::AVERAGE_TWO_STEPS);
}

TEST(AccuracyChoice, UserSetWins) {
  const std::vector<std::string> user = {"fluid.precision=FLOAT",
                                         "fluid.resolution.cells_per_reference=12"};
  const LoadedScene parsed = scene_file("settling/settling_grain.pbtxt", user);
  const AccuracyChoice choice = choose_accuracy(parsed, 0.03, read_accuracy_table(kFixture), user);
  EXPECT_EQ(choice.applied,
            (std::vector<std::string>{"coupling.boundary=INTERPOLATED_BOUNCE_BACK"}));
  EXPECT_TRUE(contains(choice.yours, "fluid.precision=DOUBLE"));
  EXPECT_TRUE(contains(choice.yours, "fluid.resolution.cells_per_reference=10"));
  // Through the --set path: validation and the guard run on the result.
  std::vector<std::string> overrides = choice.applied;
  overrides.insert(overrides.end(), user.begin(), user.end());
  const LoadedScene loaded =
      load_scene(kSource + "/scenes/settling/settling_grain.pbtxt", overrides);
  EXPECT_EQ(loaded.scene.fluid().precision(), scene::FLOAT);
  EXPECT_DOUBLE_EQ(loaded.scene.fluid().resolution().cells_per_reference(), 12);
  EXPECT_EQ(loaded.scene.coupling().boundary(), scene::INTERPOLATED_BOUNCE_BACK);
}

TEST(AccuracyChoice, UnmetTargetNamesTheBestAvailable) {
  const std::string message = bad_input_message([] {
    choose_accuracy(scene_file("wet_dam_break.pbtxt"), 0.01, read_accuracy_table(kFixture), {});
  });
  EXPECT_NE(message.find("met 1%"), std::string::npos) << message;
  EXPECT_NE(message.find("best target available is 3%"), std::string::npos) << message;
  const std::string collapse = bad_input_message([] {
    choose_accuracy(scene_file("collapse/spl09.pbtxt"), 0.03, read_accuracy_table(kFixture), {});
  });
  EXPECT_NE(collapse.find("best target available is 10%"), std::string::npos) << collapse;
}

TEST(AccuracyChoice, MissingTableMeansTheSweepHasNotRun) {
  const std::string missing = kSource + "/tests/common/no_such_accuracy_choices.csv";
  const std::string message = bad_input_message(
      [&] { choose_accuracy(scene_file("wet_dam_break.pbtxt"), 0.03, missing, {}); });
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_NE(message.find("has not been run"), std::string::npos) << message;
  // A dry scene has nothing to choose and needs no table.
  const AccuracyChoice dry = choose_accuracy(scene_file("dry_collapse.pbtxt"), 0.03, missing, {});
  EXPECT_FALSE(dry.row);
  EXPECT_TRUE(dry.applied.empty());
  // A scene no case covers says so, not that the table is missing.
  const std::string channel = bad_input_message(
      [&] { choose_accuracy(parse_scene_text(kOpenChannel, "channel"), 0.03, missing, {}); });
  EXPECT_NE(channel.find("no swept case"), std::string::npos) << channel;
}

TEST(AccuracyTable, BadLinesNameFileLineAndColumn) {
  const std::string header = "case,target,overrides,method,resolution,error,cpu_s\n";
  const std::string good =
      "standing_wave,0.03,fluid.resolution.cells_per_reference=16,m,16,0.02,3\n";
  struct Bad {
    std::string line;
    std::string expected;
  } const cases[] = {
      {"standing_wave,0.03,fluid.precision=FLOAT,m,16,two,3", "error: 'two' is not a number"},
      {"standing_wave,0.05,fluid.precision=FLOAT,m,16,0.02,3", "target: 0.05"},
      {"sloshing,0.03,fluid.precision=FLOAT,m,16,0.02,3", "case: unknown case 'sloshing'"},
      {"standing_wave,0.03,fluid.precision,m,16,0.02,3", "overrides: 'fluid.precision'"},
      {"standing_wave,0.01,fluid.precision=FLOAT,m,16,0.02,3", "does not meet the row's target"},
      {"standing_wave,0.03,fluid.precision=FLOAT,m,16", "error: missing"},
      {"standing_wave,0.03,fluid.precision=FLOAT,\"m,16,0.02,3", "unclosed quote"},
  };
  for (const auto& c : cases) {
    const std::string message = bad_input_message(
        [&] { parse_accuracy_table(header + good + c.line + "\n", "choices.csv"); });
    EXPECT_NE(message.find("choices.csv:3: "), std::string::npos) << c.line << ": " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.line << ": " << message;
  }
  const std::string header_message = bad_input_message(
      [&] { parse_accuracy_table("case,target,overrides,method,error,cpu_s\n", "choices.csv"); });
  EXPECT_NE(header_message.find("choices.csv:1: the header lacks the column 'resolution'"),
            std::string::npos)
      << header_message;
}

TEST(AccuracyChoice, ResolutionOverAnotherLengthIsFlagged) {
  // The settling sweep counts cells per grain diameter; this scene counts
  // them per tank height.
  const std::vector<std::string> user = {"fluid.resolution.reference_length=0.03"};
  const LoadedScene parsed = scene_file("settling/settling_grain.pbtxt", user);
  const AccuracyChoice choice = choose_accuracy(parsed, 0.10, read_accuracy_table(kFixture), user);
  ASSERT_EQ(choice.warnings.size(), 1u);
  EXPECT_NE(choice.warnings[0].find("cells per the grain diameter"), std::string::npos)
      << choice.warnings[0];
}

}  // namespace
}  // namespace cosim
