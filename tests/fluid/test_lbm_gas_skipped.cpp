// Gas is never computed ("model no more than a scene needs"): the
// free-surface LBM updates liquid and interface cells only, so a step costs
// what the water holds, not what the domain holds. The engine counts the
// cells it updates; the test holds that count to the liquid and interface
// cells each step started with, through a dam break whose surface moves and
// converts cells every step.
#include <gtest/gtest.h>

#include <cstdio>

#include "free_surface_lbm.h"
#include "scene_setup.h"
#include "test_lbm_support.h"

namespace cosim::fluid {
namespace {

int64_t liquid_and_interface_cells(const LbmEngine& engine) {
  int64_t count = 0;
  for (const CellType type : engine.type_field())
    count += type == CellType::kFluid || type == CellType::kInterface;
  return count;
}

TEST(LbmGasSkipped, UpdatesOnlyLiquidAndInterfaceCells) {
  // Column a = h0 = 0.1 m at 20 cells per h0 in a 0.5 m x 0.15 m tank: 100 x 30
  // cells of which 400 start liquid, run to T = 1 (the surge at Z ~ 2.5).
  const scene::Scene scene =
      lbm_test::parse_scene(lbm_test::dam_break_scene_text("TRT", 20, "DOUBLE", 0.5, 0.15));
  const LatticeUnits units = derive_lattice_units(scene);
  LbmConfig config = lbm_config_from_scene(scene, units);
  config.threads = 1;
  auto engine = make_lbm_engine(config, StoragePrecision::kDouble);
  engine->initialise(initial_fill_from_scene(scene, units), {});
  const int64_t domain_cells = static_cast<int64_t>(config.nx) * config.ny;
  const int64_t steps = to_steps(reference_time(scene), units.dt);
  int64_t expected_total = 0, largest = 0, mismatches = 0;
  for (int64_t s = 0; s < steps; ++s) {
    const int64_t liquid = liquid_and_interface_cells(*engine);
    engine->step();
    if (engine->active_cells() != liquid && ++mismatches <= 5) {
      ADD_FAILURE() << "step " << s << ": updated " << engine->active_cells() << " cells, "
                    << liquid << " were liquid or interface";
    }
    expected_total += liquid;
    largest = std::max(largest, liquid);
  }
  std::printf("%lld steps: %lld cell updates, at most %lld liquid+interface of %lld cells\n",
              static_cast<long long>(steps), static_cast<long long>(engine->total_cell_updates()),
              static_cast<long long>(largest), static_cast<long long>(domain_cells));
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(engine->total_cell_updates(), expected_total);
  // Gas fills most of the tank all along (the water covers 400 of the 3000
  // cells plus its interface): a kernel that ran the gas tiles would show here.
  EXPECT_LT(largest, domain_cells / 3);
}

}  // namespace
}  // namespace cosim::fluid
