// The fluid decomposed into slabs over MPI ranks gives, cell for cell, the
// bits of the single-process engine: after K steps every distribution, node
// byte (kind and flags), fill and mass of every rank's slab equals the
// single-process engine's at the same cell. Run under mpirun on 2 and 3
// ranks (tests/CMakeLists.txt); every rank runs the small single-process
// reference itself and compares its own slab. Slabs planned by liquid
// (slab_plan.h) and lopsided ones with a slab one column wide. The fields
// gathered on rank 0 are the single-process engine's.
#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "decomposition/decomposed_lbm.h"
#include "decomposition/slab_plan.h"
#include "engine_state.h"
#include "free_surface_lbm.h"
#include "lattice/lattice.h"

namespace cosim::fluid::decomposition {
namespace {

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}
int world_size() {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

LbmConfig base_config(int nx, int ny) {
  LbmConfig config;
  config.nx = nx;
  config.ny = ny;
  config.tau = 0.56;
  config.threads = 1;
  return config;
}

// Discs and a block of obstacle cells, some on a wall and some across the
// planned cuts, so that links to obstacles and walls cross slab edges.
std::vector<uint8_t> obstacles(int nx, int ny) {
  std::vector<uint8_t> mask(static_cast<size_t>(nx) * ny, 0);
  auto disc = [&](double cx, double cy, double r) {
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x)
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) < r) mask[static_cast<size_t>(y) * nx + x] = 1;
  };
  disc(0.31 * nx, 0.45 * ny, 3.2);
  disc(0.64 * nx, 0.6 * ny, 2.6);
  disc(0.5 * nx, 0.0, 2.5);  // on the bottom wall, across the middle
  for (int y = ny - 5; y < ny - 2; ++y)
    for (int x = nx / 3 - 1; x < nx / 3 + 2; ++x) mask[static_cast<size_t>(y) * nx + x] = 1;
  return mask;
}

// Slabs from cuts (the first column of each slab after the first).
SlabPlan plan_from_cuts(const LbmConfig& config, const std::vector<int>& cuts) {
  SlabPlan plan;
  plan.nx = config.nx;
  plan.ny = config.ny;
  plan.periodic_x = config.left == BoundaryKind::kPeriodic;
  int begin = 0;
  for (size_t k = 0; k <= cuts.size(); ++k) {
    SlabBlock block;
    block.x_begin = begin;
    block.x_end = k < cuts.size() ? cuts[k] : config.nx;
    begin = block.x_end;
    plan.blocks.push_back(block);
  }
  return plan;
}

std::vector<SlabPlan> plans(const LbmConfig& config, const std::vector<uint8_t>& obstacle,
                            StoragePrecision precision) {
  const int ranks = world_size();
  std::vector<int64_t> liquid(static_cast<size_t>(config.nx), 0);
  for (int y = 0; y < config.ny; ++y)
    for (int x = 0; x < config.nx; ++x)
      liquid[static_cast<size_t>(x)] += !obstacle[static_cast<size_t>(y) * config.nx + x];
  std::vector<SlabPlan> result;
  result.push_back(plan_slabs(liquid, config.ny, ranks, config.left == BoundaryKind::kPeriodic, 113,
                              precision == StoragePrecision::kFloat ? 4 : 8));
  // One column wide: the first slab, or a middle one.
  if (ranks == 2) result.push_back(plan_from_cuts(config, {1}));
  if (ranks == 3) result.push_back(plan_from_cuts(config, {config.nx / 2, config.nx / 2 + 1}));
  if (ranks >= 2) {
    std::vector<int> cuts;
    for (int k = 1; k < ranks; ++k)
      cuts.push_back(config.nx - ranks + k);  // thin slabs at the right
    result.push_back(plan_from_cuts(config, cuts));
  }
  return result;
}

template <typename Real>
bool same_bits(const Real& a, const Real& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Cells of this rank's slab whose state differs in any bit from the
// single-process engine's at the same cell.
template <typename Real>
int64_t differing_cells(const DecomposedLbm& slab, const LbmEngine& reference,
                        const LbmConfig& config, bool single_slab, const std::string& label) {
  EngineState<Real> whole(config.nx, config.ny, false, false);
  restore_engine_state(whole, reference.save_state());
  const SlabBlock& block = slab.block();
  EngineState<Real> part(block.width(), config.ny, single_slab, false);
  restore_engine_state(part, slab.save_block_state());
  const Lattice<Real>& w = whole.lattice;
  const Lattice<Real>& p = part.lattice;
  int64_t differing = 0;
  for (int y = 0; y < config.ny; ++y) {
    for (int x = 0; x < block.width(); ++x) {
      const size_t g = w.index(block.x_begin + x, y), l = p.index(x, y);
      bool same = w.node[g] == p.node[l] && same_bits(w.fill[w.cur][g], p.fill[p.cur][l]) &&
                  same_bits(w.mass[g], p.mass[l]) && w.cur == p.cur;
      for (int q = 0; q < d2q9::kQ; ++q)
        same = same && same_bits(w.f[w.location(w.cur, q, g)], p.f[p.location(p.cur, q, l)]);
      if (!same && differing++ < 3)
        std::fprintf(stderr, "%s: rank %d: cell (%d, %d) differs (node %d against %d)\n",
                     label.c_str(), world_rank(), block.x_begin + x, y, p.node[l], w.node[g]);
    }
  }
  return differing;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

int64_t summed_over_ranks(int64_t value) {
  long long local = value, total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  return total;
}

template <typename Real>
void expect_bit_identical(const std::string& name, const LbmConfig& config,
                          StoragePrecision precision, int steps) {
  const std::vector<uint8_t> obstacle = obstacles(config.nx, config.ny);
  const std::vector<double> fill(obstacle.size(), 1.0);
  int index = 0;
  for (const SlabPlan& plan : plans(config, obstacle, precision)) {
    const std::string label = name + " plan " + std::to_string(index++);
    auto reference = make_lbm_engine(config, precision);
    reference->initialise(fill, obstacle);
    auto slab = make_decomposed_lbm(config, precision, plan, MPI_COMM_WORLD);
    slab->initialise(fill, obstacle);
    const bool single = plan.blocks.size() == 1;
    EXPECT_EQ(summed_over_ranks(differing_cells<Real>(*slab, *reference, config, single, label)), 0)
        << label << ": after initialisation";
    for (int k = 1; k <= steps; ++k) {
      reference->step();
      slab->step();
      if (k == 1 || k == steps) {
        EXPECT_EQ(
            summed_over_ranks(differing_cells<Real>(*slab, *reference, config, single, label)), 0)
            << label << ": after step " << k;
      }
    }
    // The fields gathered on rank 0 are the single-process engine's.
    const DecomposedLbm::Fields fields = slab->gather_fields();
    if (world_rank() == 0) {
      std::vector<double> density, ux, uy;
      reference->macroscopic_fields(density, ux, uy);
      EXPECT_TRUE(same_bits(fields.fill, reference->fill_field())) << label;
      EXPECT_TRUE(fields.types == reference->type_field()) << label;
      EXPECT_TRUE(same_bits(fields.density, density) && same_bits(fields.ux, ux) &&
                  same_bits(fields.uy, uy))
          << label;
    } else {
      EXPECT_TRUE(fields.fill.empty() && fields.density.empty()) << label;
    }
    EXPECT_EQ(slab->step_count(), steps);
    EXPECT_EQ(slab->active_cells(), reference->active_cells()) << label;
    EXPECT_EQ(slab->peak_speed(), reference->peak_speed()) << label;
    const double mass = reference->total_mass();
    EXPECT_NEAR(slab->total_mass(), mass, 1e-12 * mass) << label;
    // The halo moved what the planner counts: per edge and step, three
    // distributions a row and the node byte, fill and mass of each row.
    const SlabBlock& block = slab->block();
    const int edges = plan.blocks.size() == 1                            ? 0
                      : config.left == BoundaryKind::kPeriodic           ? 2
                      : (block.x_begin == 0 || block.x_end == config.nx) ? 1
                                                                         : 2;
    EXPECT_EQ(slab->traffic().bytes_sent,
              steps * edges * HaloContents::bytes_per_edge_direction(config.ny, sizeof(Real)))
        << label;
    EXPECT_EQ(slab->traffic().messages_sent,
              steps * edges * HaloContents::kMessagesPerEdgeDirection)
        << label;
  }
}

TEST(DecomposedLbm, PeriodicChannelAroundObstaclesIsBitIdentical) {
  // Periodic along x (the last slab and the first are neighbours), a
  // no-slip bed and a free-slip lid, driven by a body force, TRT with
  // Smagorinsky, double.
  LbmConfig config = base_config(60, 20);
  config.left = config.right = BoundaryKind::kPeriodic;
  config.top = BoundaryKind::kFreeSlip;
  config.body_force_x = 4e-5;
  config.smagorinsky = true;
  expect_bit_identical<double>("periodic channel", config, StoragePrecision::kDouble, 300);
}

TEST(DecomposedLbm, ClosedBoxInFloatIsBitIdentical) {
  // Walls all round (free-slip on the right and the bottom: mirrored links
  // read across a slab edge), gravity and a sideways force stirring the
  // water about the obstacles; BGK in float storage.
  LbmConfig config = base_config(48, 18);
  config.right = BoundaryKind::kFreeSlip;
  config.bottom = BoundaryKind::kFreeSlip;
  config.collision = CollisionKind::kBgk;
  config.gravity = 1e-4;
  config.body_force_x = 3e-5;
  expect_bit_identical<float>("closed box", config, StoragePrecision::kFloat, 300);
}

TEST(DecomposedLbm, PeriodicBothWaysIsBitIdentical) {
  // Periodic along x and y: the corners' values cross a slab edge and a
  // periodic edge at once.
  LbmConfig config = base_config(40, 16);
  config.left = config.right = config.bottom = config.top = BoundaryKind::kPeriodic;
  config.body_force_x = 3e-5;
  config.gravity = 1e-5;
  expect_bit_identical<double>("periodic both ways", config, StoragePrecision::kDouble, 300);
}

TEST(DecomposedLbm, InletToOutletChannelIsBitIdentical) {
  LbmConfig config = base_config(50, 14);
  config.left = BoundaryKind::kVelocityInlet;
  config.right = BoundaryKind::kPressureOutlet;
  config.inlet_velocity = 0.03;
  config.inlet_parabolic = true;
  expect_bit_identical<double>("inlet to outlet", config, StoragePrecision::kDouble, 300);
}

TEST(DecomposedLbm, AFreeSurfaceIsRefusedOnEveryRank) {
  LbmConfig config = base_config(20, 10);
  std::vector<double> fill(200, 1.0);
  fill[150] = 0.5;
  auto slab = make_decomposed_lbm(
      config, StoragePrecision::kDouble,
      plan_slabs(std::vector<int64_t>(20, 10), 10, world_size(), false, 113, 8), MPI_COMM_WORLD);
  EXPECT_THROW(slab->initialise(fill, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cosim::fluid::decomposition

// Every rank runs every test (they are collective); rank 0 alone prints,
// and every rank exits with the verdict of all.
int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  ::testing::InitGoogleTest(&argc, argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS() != 0, any_failed = 0;
  MPI_Allreduce(&failed, &any_failed, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return any_failed;
}
