// The rough bed of the scene builder (grains.rough_bed): a row of
// fixed grains side by side on the floor, diameters from the sample's
// distribution (here a grain file's diameters), the column lifted above it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "grain_scene.h"
#include "scene_loader.h"

namespace cosim::grain {
namespace {

std::string scene_text(const std::string& engine, const std::string& bed) {
  return R"(
name: "rough_bed_test"
domain { length: 0.1 height: 0.1 gravity: 9.81 }
grains {
  engine: ")" +
         engine + R"("
  material { density: 2500 }
  contact { k_n: 5.0e5 alpha: 0.3 beta: 1.0 mu: 0.5 mu_wall: 0.5 mu_r: 0.1 rolling_model: EPSD }
  grain_file: ")" +
         std::string(COSIM_SOURCE_DIR) + R"(/scenes/samples/spl05.csv"
  dem { max_dt_fraction: 0.045 }
  gate_x: 0.010
  )" + bed +
         R"(
}
run { end { seconds: 0.1 } }
)";
}

// Reference: the bed's grains touch their neighbours (centre distance = sum
// of radii, to round-off), lie on the floor (y = r), stay inside [x0, x1],
// leave less than one largest diameter free at the end, and take their
// diameters from the file's [0.8, 1.2] mm; the column sits above the bed.
TEST(RoughBed, BuilderLaysTouchingGrainsAndLiftsTheColumn) {
  for (const std::string engine : {"dem", "box2d"}) {
    const LoadedScene loaded =
        parse_scene_text(scene_text(engine, "rough_bed { x0: 0.002 x1: 0.08 seed: 4 }"), "t.pbtxt");
    const GrainSetup setup = build_grain_setup(loaded.scene, loaded.directory);
    ASSERT_GT(setup.rough_bed.size(), 60u);
    EXPECT_EQ(setup.engine->fixed_disc_count(), setup.rough_bed.size());
    EXPECT_EQ(setup.engine->body_count(), 229u);  // the bed is not among the bodies
    double r_min = 1, r_max = 0;
    for (std::size_t k = 0; k < setup.rough_bed.size(); ++k) {
      const SampleGrain& g = setup.rough_bed[k];
      r_min = std::min(r_min, g.r);
      r_max = std::max(r_max, g.r);
      EXPECT_DOUBLE_EQ(g.y, g.r);
      if (k > 0) {
        const SampleGrain& p = setup.rough_bed[k - 1];
        EXPECT_NEAR(g.x - p.x, g.r + p.r, 1e-12);
      }
    }
    EXPECT_NEAR(setup.rough_bed.front().x - setup.rough_bed.front().r, 0.002, 1e-12);
    const SampleGrain& last = setup.rough_bed.back();
    EXPECT_LE(last.x + last.r, 0.08);
    EXPECT_GT(last.x + last.r, 0.08 - 2 * r_max);
    EXPECT_GE(r_min, 0.4e-3 * (1 - 1e-9));
    EXPECT_LE(r_max, 0.6e-3 * (1 + 1e-9));
    EXPECT_NEAR(setup.bed_height, 2 * r_max, 1e-12);
    double lowest = 1;
    for (const SampleGrain& g : setup.initial_grains) lowest = std::min(lowest, g.y - g.r);
    // (the file was compacted on the floor: its grains overlap it by < 1 % of r)
    EXPECT_GE(lowest, setup.bed_height - 0.01 * r_max);
    // column_height is the column's own, not counting the bed.
    double top = 0;
    for (const SampleGrain& g : setup.initial_grains) top = std::max(top, g.y + g.r);
    EXPECT_NEAR(setup.column_height, top - setup.bed_height, 1e-12);
    EXPECT_NEAR(setup.config.contact.mu_r, 0.1, 0);
    EXPECT_TRUE(setup.config.contact.rolling_model == RollingModel::kEpsd);
  }
  // Without the option: no fixed grains.
  const LoadedScene flat = parse_scene_text(scene_text("dem", ""), "t.pbtxt");
  const GrainSetup setup = build_grain_setup(flat.scene, flat.directory);
  EXPECT_EQ(setup.engine->fixed_disc_count(), 0u);
  EXPECT_EQ(setup.bed_height, 0.0);
}

}  // namespace
}  // namespace cosim::grain
