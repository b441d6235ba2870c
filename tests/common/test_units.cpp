// Physical-to-lattice conversion (common/units.h).
#include <gtest/gtest.h>

#include <cmath>

#include "scene_loader.h"
#include "units.h"

namespace {

cosim::scene::Scene water_scene(double cells, double mach) {
  auto loaded = cosim::parse_scene_text(R"(
    name: "u"
    domain { length: 0.4 height: 0.1 gravity: 9.81 }
    fluid { density: 1000 kinematic_viscosity: 1e-6 h0: 0.05
            water { x0: 0 x1: 0.1 y0: 0 y1: 0.05 } }
    run { end { T: 1 } })",
                                        "units.pbtxt");
  loaded.scene.mutable_fluid()->mutable_resolution()->set_cells_per_reference(cells);
  loaded.scene.mutable_fluid()->mutable_resolution()->set_mach(mach);
  return loaded.scene;
}

TEST(Units, CellSizeTimeStepAndRelaxationFollowFromResolutionMachAndViscosity) {
  const auto scene = water_scene(50, 0.1);
  const auto u = cosim::derive_lattice_units(scene);
  EXPECT_DOUBLE_EQ(u.dx, 0.05 / 50);
  EXPECT_EQ(u.nx, 400);
  EXPECT_EQ(u.ny, 100);
  // Mach = u_lattice / c_s on the dry-front speed 2 sqrt(g h0).
  const double peak = 2 * std::sqrt(9.81 * 0.05);
  EXPECT_NEAR(u.peak_velocity, peak, 1e-12);
  EXPECT_NEAR(u.lattice_velocity(peak) * std::sqrt(3.0), 0.1, 1e-12);
  EXPECT_NEAR(u.mach, 0.1, 1e-12);
  // nu = (tau - 1/2)/3 in lattice units.
  EXPECT_NEAR((u.tau - 0.5) / 3.0, 1e-6 * u.dt / (u.dx * u.dx), 1e-15);
  EXPECT_NEAR(u.g_lattice, 9.81 * u.dt * u.dt / u.dx, 1e-15);
  // Hydrostatic variation 3 g h (lattice) equals Ma^2 g h / U^2 = Ma^2/4 on the dry-front speed.
  EXPECT_NEAR(u.hydrostatic_variation, 0.1 * 0.1 / 4, 1e-12);
}

TEST(Units, ForcesAndMassesArePerUnitLengthOutOfPlane) {
  const auto u = cosim::derive_lattice_units(water_scene(20, 0.05));
  // One full lattice cell of unit density is rho*dx^2 kg per metre.
  EXPECT_NEAR(u.physical_mass(1.0), 1000 * u.dx * u.dx, 1e-15);
  // Weight of that cell: lattice force rho*g_lattice maps to rho*dx^2*g N/m.
  EXPECT_NEAR(u.physical_force(u.g_lattice), 1000 * u.dx * u.dx * 9.81, 1e-12);
  EXPECT_NEAR(u.lattice_force(u.physical_force(0.37)), 0.37, 1e-12);
  EXPECT_NEAR(u.physical_velocity(u.lattice_velocity(1.25)), 1.25, 1e-12);
}

TEST(Units, NonDimensionalTimeUsesSqrtH0OverG) {
  const auto scene = water_scene(20, 0.1);
  cosim::scene::Time time;
  time.set_t(2.0);
  EXPECT_NEAR(cosim::to_seconds(time, scene), 2.0 * std::sqrt(0.05 / 9.81), 1e-15);
  time.set_seconds(0.3);
  EXPECT_DOUBLE_EQ(cosim::to_seconds(time, scene), 0.3);
  EXPECT_EQ(cosim::to_steps(1.0, 0.3), 3);
  EXPECT_EQ(cosim::to_steps(1.0, 0.25), 4);
}

}  // namespace
