// The fused stream-collide sweep of one step, in place, over the tiles
// holding liquid. Bulk fluid goes through the branch-free kernel
// (lattice/bulk_kernel.h); every other liquid cell through update_cell,
// which closes each incoming link by the kind of the node it comes from
// (liquid, gas: atmospheric reconstruction, grain: moving bounce-back and
// momentum exchange, inlet, outlet, walls), exchanges the mass of interface
// cells and lists the cells to convert. update_cell reads what its
// neighbours sent it and what it sent them (mass exchange, velocity,
// interpolated links): values whose places a neighbour's update overwrites.
// So the sweep runs every update_cell first, keeping its results aside,
// and then the bulk runs, each kept result written in place as the scan
// meets its cell again.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "free_surface/atmosphere.h"
#include "free_surface/cell_conversion.h"
#include "free_surface/mass_exchange.h"
#include "free_surface/surface_normal.h"
#include "free_surface_lbm.h"
#include "lattice/bulk_kernel.h"
#include "lattice/collision.h"
#include "lattice/d2q9.h"
#include "lattice/edges.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"
#include "particle_coupling/link_closure.h"
#include "particle_coupling/momentum_exchange.h"

namespace cosim::fluid {

// What the cells of one tile produced in a sweep.
struct TileOutput {
  double peak_speed2 = 0;
  double inflow = 0;
  double grain_wall_mass = 0;  // mass the grains' wall-velocity terms put in
  int64_t updates = 0;
  std::vector<GrainLinkLoad> grain_links;
  std::vector<int64_t> to_fluid;
  std::vector<int64_t> to_gas;
  // The general kernel's nine results per cell, in the order the sweep
  // meets its cells, written in place once every cell has read the old
  // state (its neighbours' old values are places the bulk kernel
  // overwrites); how many the bulk pass has written back so far.
  std::vector<double> general_f;
  size_t general_written = 0;
};

// Per-step scratch of the sweep: the tiles holding liquid (in index order),
// every tile's output, and the runs [first, last) of active tiles that share
// a tile row.
struct ActiveTiles {
  std::vector<size_t> tiles;
  std::vector<TileOutput> out;
  std::vector<std::pair<size_t, size_t>> bands;

  // The tiles holding liquid, in index order.
  void list(const std::vector<int>& tile_liquid) {
    tiles.clear();
    for (size_t t = 0; t < tile_liquid.size(); ++t)
      if (tile_liquid[t] > 0) tiles.push_back(t);
  }
};

// Calls sweep.template operator()<Op, Smag>() for the configured collision:
// the sweep is compiled once per operator and Smagorinsky choice.
template <typename Sweep>
void dispatch_collision(CollisionKind collision, bool smagorinsky, Sweep&& sweep) {
  const bool bgk = collision == CollisionKind::kBgk;
  if (bgk && smagorinsky)
    sweep.template operator()<CollisionKind::kBgk, true>();
  else if (bgk)
    sweep.template operator()<CollisionKind::kBgk, false>();
  else if (smagorinsky)
    sweep.template operator()<CollisionKind::kTrt, true>();
  else
    sweep.template operator()<CollisionKind::kTrt, false>();
}

// What the sweep needs besides the lattice, fixed by the config.
struct SweepParameters {
  RelaxationParameters relaxation;
  AtmosphereParameters atmosphere;
  double outlet_density = 1.0;
  double conversion_hysteresis = 1e-3;
  GrainBoundaryScheme grain_boundary = GrainBoundaryScheme::kSimpleBounceBack;
  int threads = 1;
  int64_t parallel_min_cells = 0;
};

template <typename Real>
class StreamCollideSweep {
 public:
  StreamCollideSweep(Lattice<Real>& lattice, const LatticeEdges& edges,
                     const GrainCoupling& coupling, const SweepParameters& parameters,
                     ActiveTiles& active)
      : lattice_(lattice),
        edges_(edges),
        coupling_(coupling),
        parameters_(parameters),
        active_(active) {}

  // Streams and collides state cur into 1 - cur over the active tiles.
  template <CollisionKind Op, bool Smag>
  void run();

 private:
  template <CollisionKind Op, bool Smag>
  void update_cell(size_t c, TileOutput& out);

  Lattice<Real>& lattice_;
  const LatticeEdges& edges_;
  const GrainCoupling& coupling_;
  const SweepParameters& parameters_;
  ActiveTiles& active_;
};

// The general kernel: every link is resolved by the kind of the node it
// comes from. Interface cells also exchange mass (mass_exchange.h).
template <typename Real>
template <CollisionKind Op, bool Smag>
void StreamCollideSweep<Real>::update_cell(size_t c, TileOutput& out) {
  using namespace d2q9;
  Lattice<Real>& lat = lattice_;
  const int b = lat.cur;
  const int nb = 1 - lat.cur;
  const bool interface = lat.kind(c) == kNodeInterface;
  const double eps_self = interface ? lat.fill[b][c] : 1.0;
  const int class_self = interface ? interface_class(lat.node[c]) : 0;

  double f[kQ];  // shifted: f_i - w_i
  f[0] = lat.load_shifted(b, 0, c);
  double exchanged = 0;
  double inflow = 0;
  bool have_velocity = false;
  double cell_ux = 0, cell_uy = 0;
  // Only the vertical normal component is needed (surface pressure), once.
  bool have_normal = false;
  double normal_y = 0;
  auto cell_velocity = [&]() {
    if (!have_velocity) {
      const CellMoments m = lat.moments(b, c);
      cell_ux = m.ux;
      cell_uy = m.uy;
      have_velocity = true;
    }
  };

  for (int i = 1; i < kQ; ++i) {
    const int o = kOpposite[i];
    const double f_out = lat.load_shifted(b, o, c);  // what this cell sends back along the link
    size_t source = c - lat.offset[i];
    // Where the source's values are addressed from: a periodic ghost's own
    // places mirror its partner's, but not those it pushes into other ghosts.
    size_t source_home = source;
    int direction = i;
    uint8_t source_kind = lat.kind(source);
    if (source_kind == kNodeWallFreeSlipY || source_kind == kNodeWallFreeSlipX) {
      // Specular reflection: the particle left the neighbour beside the wall.
      if (source_kind == kNodeWallFreeSlipY) {
        source = c - kCx[i];
        direction = kMirrorY[i];
      } else {
        source = c - kCy[i] * static_cast<int64_t>(lat.width);
        direction = kMirrorX[i];
      }
      source_kind = lat.kind(source);
      source_home = source;
      if (Lattice<Real>::pushed(direction)) {
        const int64_t home = lat.resolve(source);
        if (home >= 0) source_home = static_cast<size_t>(home);
      }
      // Beside an open boundary the mirrored particle comes from it.
      if (!(source_kind == kNodeFluid || source_kind == kNodeInterface || source_kind == kNodeGas ||
            source_kind == kNodeInlet || source_kind == kNodeOutlet))
        source_kind = kNodeWallNoSlip;
    }
    switch (source_kind) {
      case kNodeFluid:
      case kNodeInterface: {
        const double f_in = lat.load_shifted(b, direction, source_home);
        f[i] = f_in;
        if (interface)
          exchange_with_liquid(exchanged, source_kind == kNodeFluid, eps_self, lat.fill[b][source],
                               class_self, lat.node[source], f_in, f_out);
        break;
      }
      case kNodeGas: {
        cell_velocity();
        if (!have_normal) {
          normal_y = interface_normal(lat, c).second;
          have_normal = true;
        }
        f[i] = atmospheric(parameters_.atmosphere, i, cell_ux, cell_uy, eps_self, normal_y, f_out);
        break;
      }
      case kNodeGrain: {
        f[i] = grain_link(lat, coupling_.grains, parameters_.grain_boundary, c, i, source, f_out,
                          out.grain_wall_mass, out.grain_links);
        if (interface) exchanged += f[i] - f_out;
        break;
      }
      case kNodeInlet: {
        f[i] = inlet_link(i, f_out, edges_.inlet_velocity[lat.cell_y(c)]);
        if (interface) exchanged += f[i] - f_out;
        inflow += f[i] - f_out;
        break;
      }
      case kNodeOutlet: {
        cell_velocity();
        f[i] = outlet_link(i, f_out, cell_ux, cell_uy, parameters_.outlet_density);
        if (interface) exchanged += f[i] - f_out;
        inflow += f[i] - f_out;
        break;
      }
      default:
        f[i] = f_out;  // bounce-back
        break;
    }
  }

  const CellMoments m = collide<Op, Smag>(f, parameters_.relaxation);
  out.general_f.insert(out.general_f.end(), f, f + kQ);
  out.inflow += inflow;
  ++out.updates;
  const double speed2 = m.ux * m.ux + m.uy * m.uy;
  if (!(speed2 <= out.peak_speed2)) out.peak_speed2 = speed2;  // also catches NaN

  if (interface) {
    const double mass = lat.mass[c] + exchanged;
    lat.mass[c] = mass;
    lat.fill[nb][c] = mass / m.rho;
    switch (interface_conversion(lat.node[c], mass, m.rho, parameters_.conversion_hysteresis)) {
      case Conversion::kToFluid:
        out.to_fluid.push_back(static_cast<int64_t>(c));
        break;
      case Conversion::kToGas:
        out.to_gas.push_back(static_cast<int64_t>(c));
        break;
      case Conversion::kNone:
        break;
    }
  }
}

template <typename Real>
template <CollisionKind Op, bool Smag>
void StreamCollideSweep<Real>::run() {
  // One task per band: the active tiles of one tile row, swept a lattice row
  // at a time from the first active tile to the last. A run of bulk cells
  // then goes on across tile edges in one call, and the nine pull streams
  // run the length of the row, as the hardware prefetchers like (one call
  // per 128-cell tile segment is markedly slower;
  // docs/fluid-kernel-speed.md). Cells between active tiles are gas and are
  // skipped. Every cell reports to its own tile, the general cells in row
  // order, so the sums do not depend on threads.
  Lattice<Real>& lat = lattice_;
  const std::vector<size_t>& tiles = active_.tiles;
  std::vector<TileOutput>& tile_out = active_.out;
  std::vector<std::pair<size_t, size_t>>& bands = active_.bands;
  const int tiles_x = lat.tiles_x;
  const int nx = lat.nx, ny = lat.ny;
  bands.clear();
  for (size_t i = 0; i < tiles.size(); ++i) {
    if (i == 0 || tiles[i] / tiles_x != tiles[i - 1] / tiles_x)
      bands.push_back({i, i + 1});
    else
      bands.back().second = i + 1;
  }
  for (const size_t tile : tiles) {
    TileOutput& out = tile_out[tile];
    out.peak_speed2 = 0;
    out.inflow = 0;
    out.grain_wall_mass = 0;
    out.grain_links.clear();
    out.updates = 0;
    out.to_fluid.clear();
    out.to_gas.clear();
    out.general_f.clear();
    out.general_written = 0;
  }
  const int64_t band_count = static_cast<int64_t>(bands.size());
  const bool parallel =
      static_cast<int64_t>(tiles.size()) * kTileX * kTileY >= parameters_.parallel_min_cells;
  // The rows of band b: calls visit(y, row_begin, first cell, row_end).
  auto for_rows = [&](int64_t b, auto&& visit) {
    const auto [first, last] = bands[static_cast<size_t>(b)];
    const int ty = static_cast<int>(tiles[first] / tiles_x);
    const int x_begin = static_cast<int>(tiles[first] % tiles_x) * kTileX;
    const int x_end = std::min(nx, (static_cast<int>(tiles[last - 1] % tiles_x) + 1) * kTileX);
    const int y0 = ty * kTileY, y1 = std::min(ny, y0 + kTileY);
    for (int y = y0; y < y1; ++y)
      visit(tiles[first] / tiles_x * tiles_x, lat.index(0, y), lat.index(x_begin, y),
            lat.index(x_end - 1, y) + 1);
  };
  const int nb = 1 - lat.cur;
#pragma omp parallel num_threads(parameters_.threads) if (parallel)
  {
    // The bands pull from the ghosts: the loop's closing barrier comes first.
    sync_periodic_ghosts(lat, edges_, lat.cur);
    // First every cell of the general kernel, which reads its neighbours'
    // old values, into its tile's list.
#pragma omp for schedule(dynamic, 1)
    for (int64_t b = 0; b < band_count; ++b) {
      for_rows(b, [&](size_t row_tile, size_t row_begin, size_t c, size_t row_end) {
        while (c < row_end) {
          const uint8_t node = lat.node[c];
          if (node == kBulkFluid) {
            c = end_of_bulk(lat, c, row_end);
            continue;
          }
          if (is_liquid(node))
            update_cell<Op, Smag>(c, tile_out[row_tile + (c - row_begin) / kTileX]);
          ++c;
        }
      });
    }
    // Then the bulk runs, and the general cells' results written in place
    // where the scan meets them again (same order as the first pass), while
    // the bulk has their lines in the cache.
#pragma omp for schedule(dynamic, 1)
    for (int64_t b = 0; b < band_count; ++b) {
      for_rows(b, [&](size_t row_tile, size_t row_begin, size_t c, size_t row_end) {
        while (c < row_end) {
          const uint8_t node = lat.node[c];
          if (node != kBulkFluid) {
            if (is_liquid(node)) {
              TileOutput& out = tile_out[row_tile + (c - row_begin) / kTileX];
              const double* kept = &out.general_f[out.general_written * d2q9::kQ];
              for (int q = 0; q < d2q9::kQ; ++q) lat.store_shifted(nb, q, c, kept[q]);
              ++out.general_written;
            }
            ++c;
            continue;
          }
          const size_t run_begin = c;
          c = end_of_bulk(lat, c, row_end);
          const double speed2 = bulk_run<Op, Smag>(lat, parameters_.relaxation, run_begin, c);
          // The run's updates go to each tile it crosses; its peak to the
          // first (only the maximum over all tiles is used).
          const size_t x0 = run_begin - row_begin, x1 = c - row_begin;
          TileOutput& head = tile_out[row_tile + x0 / kTileX];
          if (!(speed2 <= head.peak_speed2)) head.peak_speed2 = speed2;
          for (size_t x = x0; x < x1;) {
            const size_t tile_end = std::min(x1, (x / kTileX + 1) * kTileX);
            tile_out[row_tile + x / kTileX].updates += static_cast<int64_t>(tile_end - x);
            x = tile_end;
          }
        }
      });
    }
  }
}

}  // namespace cosim::fluid
