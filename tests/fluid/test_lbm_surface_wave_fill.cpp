// fluid.surface_wave: the initial fill follows
// eta(x) = h + a cos(2 pi x / wavelength) column by column, and a first
// standing mode (wavelength twice the tank) holds exactly the flat tank's
// water, since the cosine sums to zero over the column centres.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene_setup.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

TEST(LbmSurfaceWaveFill, ColumnsFollowTheCosineAndKeepTheVolume) {
  // 3.125 h0 long at 16 cells per h0: 50 x 20 cells, h = 16 cells, a = 0.8 cells.
  const scene::Scene scene = lbm_test::parse_scene(R"(
name: "wave_fill"
domain { length: 0.3125 height: 0.125
  left { kind: FREE_SLIP } right { kind: FREE_SLIP } bottom { kind: FREE_SLIP } top { kind: FREE_SLIP } }
fluid {
  density: 1000 kinematic_viscosity: 1e-3 h0: 0.1
  water { x0: 0 x1: 0.3125 y0: 0 y1: 0.1 }
  surface_wave { amplitude: 0.005 wavelength: 0.625 }
  resolution { cells_per_reference: 16 mach: 0.08 peak_velocity: 1.0 }
  collision { op: TRT }
}
)");
  const LatticeUnits units = derive_lattice_units(scene);
  ASSERT_EQ(units.nx, 50);
  const std::vector<double> fill = initial_fill_from_scene(scene, units);
  const double h = 16.0, a = 0.8;
  double total = 0;
  for (int x = 0; x < units.nx; ++x) {
    double column = 0;
    for (int y = 0; y < units.ny; ++y) column += fill[static_cast<size_t>(y) * units.nx + x];
    // The column centre's surface height, to round-off.
    const double expected = h + a * std::cos(std::numbers::pi * (x + 0.5) / units.nx);
    EXPECT_NEAR(column, expected, 1e-12) << "column " << x;
    total += column;
  }
  EXPECT_NEAR(total, h * units.nx, 1e-9);
}

}  // namespace
}  // namespace cosim::fluid
