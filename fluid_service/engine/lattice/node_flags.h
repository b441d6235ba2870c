// The node byte: the kind of a node in the low nibble, flags about its
// neighbourhood in the high one (refreshed by Lattice::refresh_flags).
#pragma once

#include <cstdint>

namespace cosim::fluid {

// Real cells use the CellType values; the ghost layer around the domain
// carries the boundary kinds.
enum NodeKind : uint8_t {
  kNodeGas = 0,
  kNodeInterface = 1,
  kNodeFluid = 2,
  kNodeObstacle = 3,
  kNodeGrain = 4,
  kNodeWallNoSlip = 5,
  kNodeWallFreeSlipY = 6,  // wall of normal y (bottom, top)
  kNodeWallFreeSlipX = 7,  // wall of normal x (left, right)
  kNodeInlet = 8,
  kNodeOutlet = 9,
};
inline constexpr uint8_t kKindMask = 0x0F;
// Fluid cell whose eight neighbours are all fluid: the branch-free kernel applies.
inline constexpr uint8_t kBulkBit = 0x10;
// Interface classes of Thuerey's refined mass exchange.
inline constexpr uint8_t kNoFluidNeighboursBit = 0x20;
inline constexpr uint8_t kNoGasNeighboursBit = 0x40;
// Interface cell with no liquid neighbour at all: a one-cell droplet.
inline constexpr uint8_t kIsolatedBit = 0x80;
inline constexpr uint8_t kBulkFluid = kNodeFluid | kBulkBit;

inline bool is_liquid(uint8_t node) {
  const uint8_t kind = node & kKindMask;
  return kind == kNodeFluid || kind == kNodeInterface;
}

}  // namespace cosim::fluid
