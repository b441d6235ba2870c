// The fluid's down-sampled monitor field: the block rules of downsample_cells
// and the shallow-water model's side view, whose columns must hold its depth.
#include <gtest/gtest.h>

#include <cmath>

#include "fluid_model.h"
#include "scene_loader.h"

namespace {

using cosim::fluid::MonitorSample;

constexpr uint8_t kGas = 0, kInterface = 1, kFluid = 2, kObstacle = 3, kGrain = 4;

}  // namespace

// A 4 x 2 lattice in blocks of 2: all fluid, fluid over gas (interface), a
// grain cell among fluid, an obstacle among gas.
TEST(MonitorField, BlocksAverageTheFillAndKeepSolidsAndTheSurface) {
  const int nx = 8, ny = 2;
  std::vector<double> fill(nx * ny, 0.0);
  std::vector<uint8_t> type(nx * ny, kGas);
  auto set = [&](int x, int y, double f, uint8_t t) {
    fill[static_cast<size_t>(y * nx + x)] = f;
    type[static_cast<size_t>(y * nx + x)] = t;
  };
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) set(x, y, 1.0, kFluid);  // block 0: fluid
  set(2, 0, 1.0, kFluid);
  set(3, 0, 1.0, kFluid);  // block 1: bottom fluid, top gas
  set(4, 0, 1.0, kFluid);
  set(5, 0, 1.0, kFluid);
  set(4, 1, 1.0, kFluid);
  set(5, 1, 0.0, kGrain);     // block 2: a grain among fluid
  set(6, 0, 0.0, kObstacle);  // block 3: an obstacle among gas
  MonitorSample out;
  cosim::fluid::downsample_cells(fill, type, nx, ny, 0.01, 2, out);
  EXPECT_EQ(out.nx, 4);
  EXPECT_EQ(out.ny, 1);
  EXPECT_DOUBLE_EQ(out.dx, 0.02);
  ASSERT_EQ(out.fill.size(), 4u);
  EXPECT_EQ(out.fill[0], 255);
  EXPECT_EQ(out.fill[1], 128);  // half the block: 127.5 rounds up
  EXPECT_EQ(out.fill[2], 191);  // three of four cells: 191.25
  EXPECT_EQ(out.fill[3], 0);
  EXPECT_EQ(out.type[0], kFluid);
  EXPECT_EQ(out.type[1], kInterface);
  EXPECT_EQ(out.type[2], kGrain);
  EXPECT_EQ(out.type[3], kObstacle);
}

TEST(MonitorField, RaggedEdgesMakePartialBlocks) {
  const int nx = 5, ny = 3;
  std::vector<double> fill(nx * ny, 1.0);
  std::vector<uint8_t> type(nx * ny, kFluid);
  MonitorSample out;
  cosim::fluid::downsample_cells(fill, type, nx, ny, 1.0, 2, out);
  EXPECT_EQ(out.nx, 3);
  EXPECT_EQ(out.ny, 2);
  for (const uint8_t f : out.fill) EXPECT_EQ(f, 255);
  for (const uint8_t t : out.type) EXPECT_EQ(t, kFluid);
}

// The wet-bed shallow-water scene at rest: each sample column's fill adds up
// to the depth the model holds (to the 1/255 quantisation), fluid below the
// surface and gas above.
TEST(MonitorField, ShallowWaterColumnsHoldTheDepth) {
  const auto loaded = cosim::load_scene(
      std::string(COSIM_SOURCE_DIR) + "/scenes/wet_dam_break_shallow_water.pbtxt", {});
  cosim::LatticeUnits units;
  units.gravity = cosim::scene_gravity(loaded.scene);
  units.h0 = loaded.scene.fluid().h0();
  const auto model = cosim::fluid::make_fluid_model(loaded.scene, units);
  const auto profile = model->surface_profile();
  MonitorSample out;
  const int stride = 4;
  model->sample_fields(stride, out);
  ASSERT_EQ(out.nx, static_cast<int>((profile.size() + stride - 1) / stride));
  ASSERT_GT(out.ny, 1);
  const double cell = profile[1].first - profile[0].first;
  EXPECT_NEAR(out.dx, stride * cell, 1e-12);
  EXPECT_GE(out.ny * out.dx, loaded.scene.domain().height() - 1e-12);
  for (int i = 0; i < out.nx; ++i) {
    double expected = 0;
    int cells = 0;
    for (size_t c = static_cast<size_t>(i * stride);
         c < std::min(profile.size(), static_cast<size_t>((i + 1) * stride)); ++c, ++cells)
      expected += profile[c].second;
    expected /= cells;
    double depth = 0;
    for (int j = 0; j < out.ny; ++j) {
      const size_t k = static_cast<size_t>(j * out.nx + i);
      depth += out.fill[k] / 255.0 * out.dx;
      if (out.fill[k] == 255) {
        EXPECT_EQ(out.type[k], kFluid);
      } else if (out.fill[k] == 0) {
        EXPECT_EQ(out.type[k], kGas);
      }
    }
    // One partial sample per column, rounded to 1/255 of a sample.
    EXPECT_NEAR(depth, expected, 0.5 / 255 * out.dx + 1e-12) << "column " << i;
  }
}
