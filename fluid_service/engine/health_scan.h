// The runtime health scan: the first unhealthy liquid or interface cell,
// rows from the bed up and x fastest (see LbmEngine::first_unhealthy_cell).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "free_surface_lbm.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

template <typename Real>
LbmEngine::HealthIssue first_unhealthy_cell(const Lattice<Real>& lattice, int64_t step,
                                            double max_mach) {
  LbmEngine::HealthIssue issue;
  issue.step = step;
  const double max_speed2 = max_mach * max_mach / 3.0;
  for (int y = 0; y < lattice.ny; ++y) {
    for (int x = 0; x < lattice.nx; ++x) {
      const size_t c = lattice.index(x, y);
      if (!is_liquid(lattice.node[c])) continue;
      const CellMoments m = lattice.moments(lattice.cur, c);
      const double speed2 = m.ux * m.ux + m.uy * m.uy;
      const char* quantity = nullptr;
      double value = 0;
      if (!std::isfinite(m.rho)) {
        quantity = "density";
        value = m.rho;
      } else if (!std::isfinite(speed2)) {
        quantity = "velocity";
        value = std::sqrt(speed2);
      } else if (lattice.kind(c) == kNodeInterface && !std::isfinite(lattice.mass[c])) {
        quantity = "mass";
        value = lattice.mass[c];
      } else if (m.rho <= 0) {
        quantity = "density";
        value = m.rho;
      } else if (speed2 > max_speed2) {
        quantity = "mach";
        value = std::sqrt(3.0 * speed2);
      }
      if (quantity != nullptr) {
        issue.found = true;
        issue.x = x;
        issue.y = y;
        issue.quantity = quantity;
        issue.value = value;
        return issue;
      }
    }
  }
  return issue;
}

}  // namespace cosim::fluid
