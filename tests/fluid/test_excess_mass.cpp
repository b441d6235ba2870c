// Excess-mass distribution (free_surface/excess_mass.h) on a hand-made 5x5
// patch, against Thuerey's (2007) rule: the excess of a filled cell goes to
// its interface neighbours in proportion to max(0, c_i . n), n from central
// differences of the liquid fraction; every placement conserves mass to
// round-off, with the ledger adding at most a tenth of a cell per receiver
// and keeping what finds no receiver.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "free_surface/excess_mass.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {
namespace {

// Rows 0-1 fluid, row 2 interface half full, row 3 empty interface above
// x = 1..3 and gas elsewhere, row 4 gas; all at rest at density 1. The
// centre cell (2, 2) has just filled and turned fluid. Buffer 1 is the new
// state (cur = 0), as during the conversions of a step.
struct Patch {
  Patch() : lattice(5, 5, false, false) {
    lattice.cur = 0;
    for (int y = 0; y < 5; ++y) {
      for (int x = 0; x < 5; ++x) {
        const size_t c = lattice.index(x, y);
        uint8_t kind = kNodeGas;
        double fill = 0;
        if (y <= 1 || (x == 2 && y == 2)) {
          kind = kNodeFluid;
          fill = 1;
        } else if (y == 2) {
          kind = kNodeInterface;
          fill = 0.5;
        } else if (y == 3 && x >= 1 && x <= 3) {
          kind = kNodeInterface;
        }
        lattice.node[c] = kind;
        lattice.fill[1][c] = fill;
        lattice.mass[c] = fill;
        lattice.set_equilibrium(1, c, 1.0, 0, 0, false);
      }
    }
  }
  double interface_mass() const {
    double sum = 0;
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        if (lattice.kind(lattice.index(x, y)) == kNodeInterface)
          sum += lattice.mass[lattice.index(x, y)];
    return sum;
  }
  double mass_at(int x, int y) const { return lattice.mass[lattice.index(x, y)]; }
  Lattice<double> lattice;
};

TEST(ExcessMass, FilledCellPushesItsExcessAlongTheNormal) {
  Patch patch;
  double ledger = 0;
  const double before = patch.interface_mass();
  const double excess = 0.3;
  distribute_excess(patch.lattice, ledger, 1.0, patch.lattice.index(2, 2), excess, true);
  // n = (0, 1/2): the three cells above share the excess equally, the two
  // beside the cell (c_i . n = 0) get nothing.
  for (int x = 1; x <= 3; ++x) EXPECT_NEAR(patch.mass_at(x, 3), excess / 3, 1e-16) << x;
  EXPECT_EQ(patch.mass_at(1, 2), 0.5);
  EXPECT_EQ(patch.mass_at(3, 2), 0.5);
  EXPECT_NEAR(patch.interface_mass() + ledger, before + excess, 1e-15);
  EXPECT_EQ(ledger, 0.0);
  // The receivers' fill is their new mass over their density (1 here).
  EXPECT_NEAR(patch.lattice.fill[1][patch.lattice.index(2, 3)], excess / 3, 1e-15);
}

TEST(ExcessMass, EmptiedCellTakesItsDeficitFromInwards) {
  Patch patch;
  double ledger = 0;
  const double before = patch.interface_mass();
  // Emptied: weights from -c_i . n, so none of the cells above receive; all
  // weights vanish beside it and the deficit is shared by all five.
  const double deficit = -0.05;
  distribute_excess(patch.lattice, ledger, 1.0, patch.lattice.index(2, 2), deficit, false);
  EXPECT_NEAR(patch.interface_mass() + ledger, before + deficit, 1e-15);
  EXPECT_NEAR(patch.mass_at(1, 2), 0.5 + deficit / 5, 1e-15);
  EXPECT_NEAR(patch.mass_at(2, 3), deficit / 5, 1e-15);
}

TEST(ExcessMass, LedgerGivesAtMostATenthOfACellPerReceiver) {
  Patch patch;
  double ledger = 2.0;
  const double before = patch.interface_mass() + ledger;
  distribute_excess(patch.lattice, ledger, 1.0, patch.lattice.index(2, 2), 0.3, true);
  // Five interface neighbours: at most 0.5 leaves the ledger.
  EXPECT_DOUBLE_EQ(ledger, 1.5);
  EXPECT_NEAR(patch.interface_mass() + ledger, before + 0.3, 1e-15);
  for (int x = 1; x <= 3; ++x) EXPECT_NEAR(patch.mass_at(x, 3), 0.8 / 3, 1e-15) << x;
}

TEST(ExcessMass, NoInterfaceNeighbourLeavesItInTheLedger) {
  Patch patch;
  double ledger = 0.25;
  // (0, 0) is fluid among fluid cells and the wall.
  distribute_excess(patch.lattice, ledger, 1.0, patch.lattice.index(0, 0), 0.125, true);
  EXPECT_EQ(ledger, 0.375);
}

}  // namespace
}  // namespace cosim::fluid
