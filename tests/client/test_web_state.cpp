// What the web viewer and the recorder derive from monitoring frames: the
// water surface with grains under water counted as water, grain samples not
// drawn as sand, and a new run on the same endpoint starting a new history.
#include <gtest/gtest.h>

#include <string>

#include "frame_subscriber.h"
#include "web_state.h"

namespace cosim::client {
namespace {

constexpr uint8_t kGas = 0, kInterface = 1, kFluid = 2, kGrain = 4;

// A 3 x 4 field of 1 cm samples: column 0 water 3 samples deep, column 1 the
// same with a grain in its bottom two samples, column 2 a dry grain on the
// bed under gas.
wire::MonitorFrame frame_with_grains(uint64_t sequence, int64_t step) {
  wire::MonitorFrame f;
  f.set_scene("tank");
  f.set_sequence(sequence);
  f.set_step(step);
  f.set_t_nondimensional(0.1 * static_cast<double>(step));
  f.set_domain_length(0.03);
  f.set_domain_height(0.04);
  f.set_h0(0.03);
  f.set_has_fluid(true);
  auto* field = f.mutable_field();
  field->set_nx(3);
  field->set_ny(4);
  field->set_dx(0.01);
  // Rows from the bed up, x fastest.
  const uint8_t types[12] = {kFluid,     kGrain,     kGrain, kFluid, kGrain, kGas,
                             kInterface, kInterface, kGas,   kGas,   kGas,   kGas};
  const uint8_t fills[12] = {255, 0, 0, 255, 0, 0, 255, 255, 0, 0, 0, 0};
  field->set_type(std::string(reinterpret_cast<const char*>(types), 12));
  field->set_fill(std::string(reinterpret_cast<const char*>(fills), 12));
  auto* probe = f.add_probes();
  probe->set_name("gauge_H");
  probe->set_value(1.0);
  f.add_grain_x(0.015);
  f.add_grain_y(0.01);
  f.add_grain_radius(0.01);
  return f;
}

TEST(SurfaceHeights, GrainSamplesUnderWaterCountAsWater) {
  const std::vector<double> heights = column_surface_heights(frame_with_grains(1, 0));
  ASSERT_EQ(heights.size(), 3u);
  EXPECT_NEAR(heights[0], 0.03, 1e-12);
  EXPECT_NEAR(heights[1], 0.03, 1e-12) << "the grain would show as a dip in the surface";
  EXPECT_NEAR(heights[2], 0.0, 1e-12) << "a dry grain is no water";
}

TEST(SurfaceHeights, TheServedFrameCarriesThem) {
  const std::string json = frame_json(frame_with_grains(1, 0), 1);
  EXPECT_NE(json.find("\"height\":[0.03,0.03,0]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"run\":1"), std::string::npos) << json;
}

TEST(RenderFrame, GrainSamplesShowTheWaterAroundTheGrainNotSand) {
  wire::MonitorFrame f = frame_with_grains(1, 0);
  // Move the disc away so that the grain samples themselves show.
  f.set_grain_x(0, 10.0);
  const io::RgbImage image = render_frame(f, 300);
  const int pixels_per_sample = image.width() / 3;
  // Column 1, bottom row: a grain sample under water.
  const io::Rgb under_water = image.pixel(pixels_per_sample + pixels_per_sample / 2,
                                          image.height() - pixels_per_sample / 2);
  const io::Rgb water = image.pixel(pixels_per_sample / 2, image.height() - pixels_per_sample / 2);
  EXPECT_EQ(under_water, water);
}

TEST(RenderFrame, RecordedFramesCarryAxesAndTheTimeAtOneEvenSize) {
  wire::MonitorFrame early = frame_with_grains(1, 0);
  early.set_t(0.01);
  early.set_t_nondimensional(0.5);
  wire::MonitorFrame late = early;
  late.set_t(0.25);
  late.set_t_nondimensional(12.5);
  const io::RgbImage bare = render_frame(early, 300);
  const io::RgbImage a = render_frame_with_axes(early, 300);
  const io::RgbImage b = render_frame_with_axes(late, 300);
  // Room for tick numbers, titles and the time around the picture; even
  // sizes for the video encoder, the same for every frame of the run.
  EXPECT_GT(a.width(), bare.width() + 20);
  EXPECT_GT(a.height(), bare.height() + 20);
  EXPECT_EQ(a.width() % 2, 0);
  EXPECT_EQ(a.height() % 2, 0);
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_NE(a.data(), b.data()) << "the time stamp differs between the frames";
}

TEST(WebRunState, ANewRunOnTheSameEndpointClearsTheHistory) {
  WebRunState state;
  for (int k = 1; k <= 5; ++k) state.update(frame_with_grains(static_cast<uint64_t>(k), k * 10));
  EXPECT_EQ(state.run(), 1u);
  EXPECT_EQ(state.history_rows(), 5u);
  // The next run numbers its frames from 1 again.
  state.update(frame_with_grains(1, 0));
  EXPECT_EQ(state.run(), 2u);
  EXPECT_EQ(state.history_rows(), 1u);
  const std::string initial = state.initial_state();
  EXPECT_EQ(initial.rfind("{\"run\":2,", 0), 0u) << initial;
  EXPECT_NE(state.latest().find("\"run\":2"), std::string::npos);
}

TEST(WebRunState, NewRunSigns) {
  const wire::MonitorFrame a = frame_with_grains(7, 70);
  EXPECT_FALSE(starts_new_run(a, frame_with_grains(8, 80)));
  EXPECT_TRUE(starts_new_run(a, frame_with_grains(7, 70))) << "sequence repeated";
  EXPECT_TRUE(starts_new_run(a, frame_with_grains(8, 60))) << "step backwards";
  wire::MonitorFrame other_scene = frame_with_grains(8, 80);
  other_scene.set_scene("dam_break");
  EXPECT_TRUE(starts_new_run(a, other_scene));
  wire::MonitorFrame other_domain = frame_with_grains(8, 80);
  other_domain.set_domain_length(0.06);
  EXPECT_TRUE(starts_new_run(a, other_domain));
  wire::MonitorFrame last = a;
  last.set_final(true);
  EXPECT_TRUE(starts_new_run(last, frame_with_grains(8, 80))) << "after the final frame";
  EXPECT_FALSE(starts_new_run(last, last)) << "the publisher repeats the final frame";
}

}  // namespace
}  // namespace cosim::client
