// The distributions are streamed in place: the engine holds one copy of
// them, so its state (all of the lattice's arrays) takes 9 values per node
// plus the per-node bookkeeping, not the 18 values of two lattices.
#include <gtest/gtest.h>

#include <cstdio>

#include "free_surface_lbm.h"

namespace cosim::fluid {
namespace {

double state_bytes_per_node(StoragePrecision precision, double value_bytes) {
  LbmConfig config;
  config.nx = 126;
  config.ny = 62;
  config.left = config.right = BoundaryKind::kPeriodic;
  auto engine = make_lbm_engine(config, precision);
  engine->initialise_uniform(1.0, 0.01, 0.0);
  engine->step();
  const double nodes = (config.nx + 2.0) * (config.ny + 2.0);
  const double per_node = static_cast<double>(engine->save_state().size()) / nodes;
  std::printf("%s: %.1f state bytes per node, %.0f of them distributions for one copy\n",
              engine->description().c_str(), per_node, 9 * value_bytes);
  return per_node;
}

TEST(LbmInPlace, StateHoldsOneCopyOfTheDistributions) {
  // Besides the distributions each node holds two fill fractions and a mass
  // (24 bytes), its node byte, conversion mark and owner (6), and the
  // grain map before the last move is not state: 30 bytes, plus padding of
  // the planes. Two copies would be 144 (double) and 72 (float) bytes alone.
  EXPECT_LT(state_bytes_per_node(StoragePrecision::kDouble, 8), 9 * 8 + 40);
  EXPECT_LT(state_bytes_per_node(StoragePrecision::kFloat, 4), 9 * 4 + 40);
}

}  // namespace
}  // namespace cosim::fluid
