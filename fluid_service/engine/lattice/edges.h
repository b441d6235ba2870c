// The lattice's edges: ghost kinds for walls, inlet and outlet, the copies
// behind periodic edges, and the link closures of the open boundaries.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "free_surface_lbm.h"
#include "lattice/d2q9.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"

namespace cosim::fluid {

// A pushed direction q through which a real node writes into a periodic ghost.
struct GhostReturn {
  size_t ghost, partner;
  int q;
};

struct LatticeEdges {
  std::vector<std::pair<size_t, size_t>> periodic_ghosts;  // (ghost, real partner)
  std::vector<GhostReturn> ghost_returns;
  std::vector<double> inlet_velocity;  // per row
};

// Marks the ghost layer with the boundary kinds of the config and lists the
// ghosts behind periodic edges with their real partners.
template <typename Real>
LatticeEdges setup_edges(Lattice<Real>& lattice, const LbmConfig& config) {
  LatticeEdges edges;
  const int nx = lattice.nx, ny = lattice.ny;
  edges.inlet_velocity.assign(ny, 0.0);
  for (int y = 0; y < ny; ++y) {
    const double s = (y + 0.5) / ny;
    edges.inlet_velocity[y] = config.inlet_parabolic ? 4.0 * config.inlet_velocity * s * (1.0 - s)
                                                     : config.inlet_velocity;
  }

  auto ghost_kind = [](BoundaryKind kind, bool normal_x) -> uint8_t {
    switch (kind) {
      case BoundaryKind::kNoSlip:
        return kNodeWallNoSlip;
      case BoundaryKind::kFreeSlip:
        return normal_x ? kNodeWallFreeSlipX : kNodeWallFreeSlipY;
      case BoundaryKind::kVelocityInlet:
        return kNodeInlet;
      case BoundaryKind::kPressureOutlet:
        return kNodeOutlet;
      case BoundaryKind::kPeriodic:
        return kNodeGas;  // replaced by the partner's kind at every sync
    }
    return kNodeWallNoSlip;
  };
  for (int y = -1; y <= ny; ++y) {
    for (int x = -1; x <= nx; ++x) {
      const bool outside_x = x < 0 || x >= nx;
      const bool outside_y = y < 0 || y >= ny;
      if (!outside_x && !outside_y) continue;
      const size_t g = lattice.index(x, y);
      const int64_t partner = lattice.resolve(g);
      if (partner >= 0) {
        edges.periodic_ghosts.emplace_back(g, static_cast<size_t>(partner));
        continue;
      }
      uint8_t kind;
      if (outside_x && outside_y) {
        // A corner: behind a periodic edge it is the other edge's wall;
        // between two walls, bounce-back (also the double reflection of two free-slip walls).
        const BoundaryKind side_x = x < 0 ? config.left : config.right;
        const BoundaryKind side_y = y < 0 ? config.bottom : config.top;
        const bool open_x =
            side_x == BoundaryKind::kVelocityInlet || side_x == BoundaryKind::kPressureOutlet;
        if (lattice.periodic_x)
          kind = ghost_kind(side_y, false);
        else if (lattice.periodic_y)
          kind = ghost_kind(side_x, true);
        else if (open_x && side_y == BoundaryKind::kFreeSlip)
          kind = ghost_kind(side_x, true);  // the open side, reflected by the free-slip wall
        else
          kind = kNodeWallNoSlip;
      } else if (outside_x) {
        kind = ghost_kind(x < 0 ? config.left : config.right, true);
      } else {
        kind = ghost_kind(y < 0 ? config.bottom : config.top, false);
      }
      lattice.node[g] = kind;
    }
  }
  for (const auto& [g, partner] : edges.periodic_ghosts) {
    for (int q = 1; q < d2q9::kQ; ++q) {
      if (!Lattice<Real>::pushed(q)) continue;
      const size_t from = static_cast<size_t>(static_cast<int64_t>(g) - lattice.offset[q]);
      if (from >= lattice.cells) continue;
      const int x = lattice.cell_x(from), y = lattice.cell_y(from);
      if (x >= 0 && x < nx && y >= 0 && y < ny) edges.ghost_returns.push_back({g, partner, q});
    }
  }
  return edges;
}

// At the start of a sweep from state b: first the values real nodes pushed
// into periodic ghosts (in the last sweep or between steps) go to their
// homes in the partners, whose own updates never write those places; then
// each ghost copies its partner (kind, owner, fill of state b, every
// distribution plane). Shared out among the team when called from a
// parallel region (serial, the copy of a 1024^2 lattice's ghosts costs a few
// percent of its step, with the other thread waiting).
template <typename Real>
void sync_periodic_ghosts(Lattice<Real>& lattice, const LatticeEdges& edges, int b) {
  const size_t plane = lattice.plane;
  const int64_t returns = static_cast<int64_t>(edges.ghost_returns.size());
#pragma omp for schedule(static)
  for (int64_t i = 0; i < returns; ++i) {
    const GhostReturn& r = edges.ghost_returns[static_cast<size_t>(i)];
    const size_t s = static_cast<size_t>(Lattice<Real>::slot(b, r.q)) * plane;
    lattice.f[s + r.partner] = lattice.f[s + r.ghost];
  }
  const int64_t count = static_cast<int64_t>(edges.periodic_ghosts.size());
#pragma omp for schedule(static)
  for (int64_t i = 0; i < count; ++i) {
    const auto [ghost, partner] = edges.periodic_ghosts[static_cast<size_t>(i)];
    lattice.node[ghost] = lattice.node[partner];
    lattice.owner[ghost] = lattice.owner[partner];
    lattice.fill[b][ghost] = lattice.fill[b][partner];
    for (int s = 0; s < d2q9::kQ; ++s)
      lattice.f[static_cast<size_t>(s) * plane + ghost] =
          lattice.f[static_cast<size_t>(s) * plane + partner];
  }
}

// Velocity inlet: moving-wall bounce-back (Ladd 1994) at the reference
// density, for the shifted distribution i arriving from the inlet ghost.
inline double inlet_link(int i, double f_out, double u_wall) {
  return f_out + 6.0 * d2q9::kWeight[i] * d2q9::kCx[i] * u_wall;
}

// Pressure outlet: anti-bounce-back at the outlet density (Ginzburg et al.
// 2008), with the velocity (ux, uy) of the cell the link arrives at.
inline double outlet_link(int i, double f_out, double ux, double uy, double outlet_density) {
  using namespace d2q9;
  const double cu = kCx[i] * ux + kCy[i] * uy;
  const double uu = ux * ux + uy * uy;
  return -f_out + 2.0 * kWeight[i] * (outlet_density * (1.0 + 4.5 * cu * cu - 1.5 * uu) - 1.0);
}

}  // namespace cosim::fluid
