// The slab planner of the decomposed fluid: slabs along x sized by the
// liquid and interface cells of the initial state, their memory and the
// halo bytes each step moves across their edges.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "decomposition/slab_plan.h"

namespace cosim::fluid::decomposition {
namespace {

constexpr double kBytesPerCell = 113;  // 9 doubles and 41 bytes, as `cosim check` counts

int64_t covered_columns(const SlabPlan& plan) {
  int64_t columns = 0;
  int expected_begin = 0;
  for (const SlabBlock& block : plan.blocks) {
    EXPECT_EQ(block.x_begin, expected_begin);
    EXPECT_GE(block.width(), 1);
    expected_begin = block.x_end;
    columns += block.width();
  }
  EXPECT_EQ(expected_begin, plan.nx);
  return columns;
}

TEST(SlabPlan, OneRankIsTheWholeLatticeWithNoHalo) {
  const SlabPlan plan = plan_slabs(std::vector<int64_t>(50, 7), 20, 1, true, kBytesPerCell, 8);
  ASSERT_EQ(plan.blocks.size(), 1u);
  EXPECT_EQ(plan.blocks[0].x_begin, 0);
  EXPECT_EQ(plan.blocks[0].x_end, 50);
  EXPECT_EQ(plan.blocks[0].cells, 1000);
  EXPECT_EQ(plan.blocks[0].liquid_cells, 350);
  EXPECT_EQ(plan.blocks[0].neighbours, 0);
  EXPECT_EQ(plan.halo_bytes_per_step, 0);
  EXPECT_DOUBLE_EQ(plan.blocks[0].memory_bytes, kBytesPerCell * 1000);
}

TEST(SlabPlan, UniformLiquidIsCutIntoEqualWidths) {
  const SlabPlan plan = plan_slabs(std::vector<int64_t>(120, 10), 10, 4, false, kBytesPerCell, 8);
  ASSERT_EQ(plan.blocks.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(plan.blocks[k].x_begin, 30 * k);
    EXPECT_EQ(plan.blocks[k].liquid_cells, 300);
  }
  EXPECT_DOUBLE_EQ(plan.liquid_imbalance, 1.0);
  EXPECT_EQ(covered_columns(plan), 120);
}

TEST(SlabPlan, ADamBreakColumnIsSharedByLiquidNotByWidth) {
  // A column of water 40 columns wide and 30 deep at the left of a 400-column
  // tank, dry beyond: equal widths would give one rank all the water.
  std::vector<int64_t> liquid(400, 0);
  for (int x = 0; x < 40; ++x) liquid[x] = 30;
  const SlabPlan plan = plan_slabs(liquid, 60, 2, false, kBytesPerCell, 8);
  ASSERT_EQ(plan.blocks.size(), 2u);
  EXPECT_EQ(plan.blocks[0].x_end, 20);
  EXPECT_EQ(plan.blocks[0].liquid_cells, 600);
  EXPECT_EQ(plan.blocks[1].liquid_cells, 600);
  // The all-gas tail goes to the last slab: its memory, not its work.
  EXPECT_EQ(plan.blocks[1].cells, 380 * 60);
  EXPECT_GT(plan.blocks[1].memory_bytes, plan.blocks[0].memory_bytes);
  EXPECT_DOUBLE_EQ(plan.liquid_imbalance, 1.0);
}

TEST(SlabPlan, ACutInARunOfGasColumnsTakesTheRunsMiddle) {
  // Two pools of water separated by 50 dry columns: the cut may be anywhere
  // in the dry run, and the middle evens the slabs' memory.
  std::vector<int64_t> liquid(100, 0);
  for (int x = 0; x < 25; ++x) liquid[x] = 4;
  for (int x = 75; x < 100; ++x) liquid[x] = 4;
  const SlabPlan plan = plan_slabs(liquid, 8, 2, false, kBytesPerCell, 8);
  EXPECT_EQ(plan.blocks[0].x_end, 50);
  EXPECT_EQ(plan.blocks[0].liquid_cells, plan.blocks[1].liquid_cells);
}

TEST(SlabPlan, MoreRanksThanLiquidColumnsStillGivesEverySlabAColumn) {
  // One wet column among ten, five ranks: every slab keeps a column, and
  // one of them holds all the water.
  std::vector<int64_t> liquid(10, 0);
  liquid[3] = 9;
  const SlabPlan plan = plan_slabs(liquid, 9, 5, false, kBytesPerCell, 8);
  ASSERT_EQ(plan.blocks.size(), 5u);
  EXPECT_EQ(covered_columns(plan), 10);
  int64_t liquid_total = 0;
  for (const SlabBlock& block : plan.blocks) liquid_total += block.liquid_cells;
  EXPECT_EQ(liquid_total, 9);
  EXPECT_DOUBLE_EQ(plan.liquid_imbalance, 5.0);
}

TEST(SlabPlan, AsManyRanksAsColumnsGivesOneColumnEach) {
  const SlabPlan plan = plan_slabs({5, 0, 0, 1, 9, 2}, 9, 6, false, kBytesPerCell, 8);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(plan.blocks[k].x_begin, k);
}

TEST(SlabPlan, MoreRanksThanColumnsIsRefused) {
  EXPECT_THROW(plan_slabs(std::vector<int64_t>(3, 1), 4, 4, false, kBytesPerCell, 8),
               std::invalid_argument);
  EXPECT_THROW(plan_slabs(std::vector<int64_t>(3, 1), 4, 0, false, kBytesPerCell, 8),
               std::invalid_argument);
}

TEST(SlabPlan, ADryLatticeIsCutByWidth) {
  const SlabPlan plan = plan_slabs(std::vector<int64_t>(9, 0), 4, 3, false, kBytesPerCell, 8);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(plan.blocks[k].width(), 3);
}

TEST(SlabPlan, HaloBytesCountThreeDistributionsAndTheScalarsOfEachRowEachWay) {
  // ny = 10: 10 rows of three distributions and one more, 12 rows of node
  // byte, fill and mass (with both ghost rows), per edge and direction.
  const int64_t per_edge_double = 31 * 8 + 12 * (1 + 8 + 8);
  const int64_t per_edge_float = 31 * 4 + 12 * (1 + 8 + 8);
  EXPECT_EQ(HaloContents::bytes_per_edge_direction(10, 8), per_edge_double);
  EXPECT_EQ(HaloContents::bytes_per_edge_direction(10, 4), per_edge_float);

  const std::vector<int64_t> liquid(30, 10);
  const SlabPlan walls = plan_slabs(liquid, 10, 3, false, kBytesPerCell, 8);
  EXPECT_EQ(walls.blocks[0].neighbours, 1);
  EXPECT_EQ(walls.blocks[1].neighbours, 2);
  EXPECT_EQ(walls.blocks[2].neighbours, 1);
  EXPECT_EQ(walls.blocks[1].halo_bytes_sent_per_step, 2 * per_edge_double);
  EXPECT_EQ(walls.halo_bytes_per_step, 4 * per_edge_double);  // two edges, both ways
  EXPECT_EQ(walls.halo_messages_per_step, 8);
  EXPECT_DOUBLE_EQ(walls.blocks[1].memory_bytes, kBytesPerCell * (10 + 2) * 10);

  // Periodic along x, the last slab and the first are neighbours too.
  const SlabPlan ring = plan_slabs(liquid, 10, 3, true, kBytesPerCell, 8);
  for (const SlabBlock& block : ring.blocks) EXPECT_EQ(block.neighbours, 2);
  EXPECT_EQ(ring.halo_bytes_per_step, 6 * per_edge_double);
}

}  // namespace
}  // namespace cosim::fluid::decomposition
