// Mass exchange of interface cells (Koerner et al. 2005, eq. 6-9 with the
// erratum of eq. 8: weight by the mean fill fraction), refined by Thuerey's
// (2007) table so that a surface layer does not leave stray interface cells.
#pragma once

#include <cstdint>

#include "lattice/node_flags.h"

namespace cosim::fluid {

// 0 standard, 1 no fluid neighbours, 2 no gas neighbours.
inline int interface_class(uint8_t node) {
  if ((node & kNoFluidNeighboursBit) && !(node & kNoGasNeighboursBit)) return 1;
  if ((node & kNoGasNeighboursBit) && !(node & kNoFluidNeighboursBit)) return 2;
  return 0;
}

// Thuerey (2007) table 4.1: a cell without fluid neighbours only gives, a
// cell without gas neighbours only receives. The table is antisymmetric, so
// what one cell gains its neighbour loses.
inline double refined_exchange(int class_self, int class_other, double f_in, double f_out) {
  if (class_self == class_other) return f_in - f_out;
  switch (class_self) {
    case 0:
      return class_other == 1 ? f_in : -f_out;
    case 1:
      return -f_out;
    default:
      return f_in;
  }
}

// Mass an interface cell (fill eps_self, class class_self) gains along one
// link from a liquid neighbour, added to `exchanged`: f_in arrives from the
// neighbour, f_out leaves towards it. A fluid neighbour exchanges freely; an
// interface one by the mean fill fraction and the refined table.
inline void exchange_with_liquid(double& exchanged, bool source_is_fluid, double eps_self,
                                 double eps_source, int class_self, uint8_t source_node,
                                 double f_in, double f_out) {
  if (source_is_fluid) {
    exchanged += f_in - f_out;
  } else {
    const double weight = 0.5 * (eps_self + eps_source);
    exchanged += weight * refined_exchange(class_self, interface_class(source_node), f_in, f_out);
  }
}

}  // namespace cosim::fluid
