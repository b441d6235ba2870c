// One rank's slab of the decomposed engine: the same rooms as
// free_surface_lbm.cpp (edges, the stream-collide sweep, the initial state)
// on a lattice of the slab's width, whose ghost columns at the slab's inner
// edges mirror the neighbours' edge columns (Lattice::halo_low/high).
#include "decomposition/decomposed_lbm.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine_state.h"
#include "free_surface/initial_state.h"
#include "lattice/edges.h"
#include "lattice/halo.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "stream_collide.h"
#include "sweep_parameters.h"

namespace cosim::fluid::decomposition {
namespace {

bool periodic_along_x(const LbmConfig& config) {
  return config.left == BoundaryKind::kPeriodic;
}
bool periodic_along_y(const LbmConfig& config) {
  return config.bottom == BoundaryKind::kPeriodic;
}

// The slab's own config: the whole lattice's, its width, and at an edge
// another slab owns a placeholder wall that the halo replaces.
LbmConfig slab_config(const LbmConfig& config, const SlabBlock& block, bool first, bool last,
                      bool single) {
  LbmConfig slab = config;
  slab.nx = block.width();
  if (single) return slab;
  if (!first || periodic_along_x(config)) slab.left = BoundaryKind::kNoSlip;
  if (!last || periodic_along_x(config)) slab.right = BoundaryKind::kNoSlip;
  return slab;
}

template <typename Real>
class SlabLbm final : public DecomposedLbm {
 public:
  SlabLbm(const LbmConfig& config, const SlabPlan& plan, MPI_Comm comm);

  void initialise(const std::vector<double>& fill, const std::vector<uint8_t>& obstacle) override;
  void step() override;
  int64_t step_count() const override { return state_.counters.steps; }
  const SlabBlock& block() const override { return block_; }
  std::string save_block_state() const override { return save_engine_state(state_); }
  double total_mass() const override;
  double peak_speed() const override;
  int64_t active_cells() const override;
  HaloTraffic traffic() const override { return traffic_; }
  Fields gather_fields() const override;

 private:
  static int rank_of(MPI_Comm comm) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    return rank;
  }
  template <CollisionKind Op, bool Smag>
  void sweep() {
    StreamCollideSweep<Real>(state_.lattice, edges_, state_.grains, parameters_, active_)
        .template run<Op, Smag>();
  }
  // Both ways across both edges: the pushed values of state b, or the copies.
  void exchange(bool pushed, int b);

  LbmConfig config_;  // the whole lattice's
  MPI_Comm comm_;
  int rank_ = 0;
  SlabBlock block_;
  std::vector<SlabBlock> plan_blocks_;
  int low_rank_ = MPI_PROC_NULL, high_rank_ = MPI_PROC_NULL;
  LbmConfig slab_;
  SweepParameters parameters_;
  EngineState<Real> state_;
  LatticeEdges edges_;
  ActiveTiles active_;
  std::vector<unsigned char> send_, receive_;
  HaloTraffic traffic_;
};

template <typename Real>
SlabLbm<Real>::SlabLbm(const LbmConfig& config, const SlabPlan& plan, MPI_Comm comm)
    : config_(validated(config)),
      comm_(comm),
      rank_(rank_of(comm)),
      block_(plan.blocks.at(static_cast<size_t>(rank_))),
      plan_blocks_(plan.blocks),
      slab_(slab_config(config_, block_, rank_ == 0,
                        rank_ + 1 == static_cast<int>(plan.blocks.size()),
                        plan.blocks.size() == 1)),
      parameters_(sweep_parameters(config_)),
      state_(slab_.nx, slab_.ny, plan.blocks.size() == 1 && periodic_along_x(config_),
             periodic_along_y(config_)) {
  const int ranks = static_cast<int>(plan.blocks.size());
  Lattice<Real>& lattice = state_.lattice;
  lattice.accel_x = parameters_.relaxation.ax;
  lattice.accel_y = parameters_.relaxation.ay;
  active_.out.resize(lattice.tile_liquid.size());
  edges_ = setup_edges(lattice, slab_);
  if (ranks > 1) {
    const bool ring = periodic_along_x(config_);
    if (rank_ > 0 || ring) low_rank_ = (rank_ + ranks - 1) % ranks;
    if (rank_ + 1 < ranks || ring) high_rank_ = (rank_ + 1) % ranks;
    // After setup_edges, which would take the halo columns for periodic ghosts.
    lattice.halo_low = low_rank_ != MPI_PROC_NULL;
    lattice.halo_high = high_rank_ != MPI_PROC_NULL;
  }
}

template <typename Real>
void SlabLbm<Real>::exchange(bool pushed, int b) {
  using Halo = LatticeHalo<Real>;
  const double started = MPI_Wtime();
  Lattice<Real>& lattice = state_.lattice;
  for (const HaloSide side : {HaloSide::kHigh, HaloSide::kLow}) {
    // Across `side` to the neighbour there; from the neighbour beyond the
    // other edge, which sends across its own `side`: the same sizes.
    const int to = side == HaloSide::kHigh ? high_rank_ : low_rank_;
    const int from = side == HaloSide::kHigh ? low_rank_ : high_rank_;
    const size_t bytes =
        pushed ? Halo::pushed_bytes(lattice.ny, side) : Halo::copies_bytes(lattice.ny, side);
    if (to != MPI_PROC_NULL) {
      if (pushed)
        Halo::pack_pushed(lattice, side, b, send_);
      else
        Halo::pack_copies(lattice, side, b, send_);
      traffic_.bytes_sent += static_cast<int64_t>(bytes);
      ++traffic_.messages_sent;
    }
    receive_.resize(bytes);
    const int tag = (pushed ? 0 : 2) + (side == HaloSide::kHigh ? 0 : 1);
    MPI_Sendrecv(send_.data(), to != MPI_PROC_NULL ? static_cast<int>(bytes) : 0, MPI_BYTE, to, tag,
                 receive_.data(), from != MPI_PROC_NULL ? static_cast<int>(bytes) : 0, MPI_BYTE,
                 from, tag, comm_, MPI_STATUS_IGNORE);
    if (from != MPI_PROC_NULL) {
      if (pushed)
        Halo::unpack_pushed(lattice, opposite(side), b, receive_.data());
      else
        Halo::unpack_copies(lattice, opposite(side), b, receive_.data());
    }
  }
  traffic_.seconds += MPI_Wtime() - started;
}

template <typename Real>
void SlabLbm<Real>::initialise(const std::vector<double>& fill,
                               const std::vector<uint8_t>& obstacle) {
  const int nx = config_.nx, ny = config_.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  if (fill.size() != n || (!obstacle.empty() && obstacle.size() != n))
    throw std::invalid_argument("initial fill and obstacle fields must have nx*ny values");
  for (size_t k = 0; k < n; ++k) {
    if ((obstacle.empty() || !obstacle[k]) && !(fill[k] >= 1.0)) {
      throw std::invalid_argument(
          "the decomposed engine runs lattices without a free surface so far: cell (" +
          std::to_string(k % static_cast<size_t>(nx)) + ", " +
          std::to_string(k / static_cast<size_t>(nx)) + ") is neither liquid nor an obstacle");
    }
  }
  const int width = block_.width();
  std::vector<double> slab_fill(static_cast<size_t>(width) * ny);
  std::vector<uint8_t> slab_obstacle(obstacle.empty() ? 0 : slab_fill.size());
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t global = static_cast<size_t>(y) * nx + (block_.x_begin + x);
      const size_t local = static_cast<size_t>(y) * width + x;
      slab_fill[local] = fill[global];
      if (!obstacle.empty()) slab_obstacle[local] = obstacle[global];
    }
  }
  Lattice<Real>& lattice = state_.lattice;
  initialise_hydrostatic(lattice, slab_fill, slab_obstacle, config_.atmospheric_density,
                         config_.gravity);
  // The edge cells' flags depend on the neighbours' kinds.
  exchange(false, lattice.cur);
  lattice.refresh_all_flags();
  lattice.changed.clear();
  state_.counters = StepCounters{};
  state_.ledger = 0;
  traffic_ = HaloTraffic{};
}

template <typename Real>
void SlabLbm<Real>::step() {
  Lattice<Real>& lattice = state_.lattice;
  StepCounters& counters = state_.counters;
  const int b = lattice.cur;
  // The pushed values first: a top ghost row copies its partner next, and
  // the copies carry the ghost rows.
  exchange(true, b);
  sync_periodic_ghosts(lattice, edges_, b);
  exchange(false, b);

  active_.list(lattice.tile_liquid);
  dispatch_collision(config_.collision, config_.smagorinsky,
                     [this]<CollisionKind Op, bool Smag>() { sweep<Op, Smag>(); });

  double peak2 = 0;
  int64_t updates = 0;
  for (const size_t tile : active_.tiles) {
    const TileOutput& out = active_.out[tile];
    if (!(out.peak_speed2 <= peak2)) peak2 = out.peak_speed2;
    counters.boundary_inflow += out.inflow;
    updates += out.updates;
  }
  lattice.cur = 1 - b;
  ++counters.steps;
  counters.peak_speed = std::sqrt(peak2);
  counters.active_cells = updates;
  counters.total_updates += updates;
  if (!std::isfinite(counters.peak_speed)) counters.finite = false;
}

template <typename Real>
double SlabLbm<Real>::total_mass() const {
  const Lattice<Real>& lattice = state_.lattice;
  double sum = state_.ledger;
  for (int y = 0; y < lattice.ny; ++y) {
    for (int x = 0; x < lattice.nx; ++x) {
      const size_t c = lattice.index(x, y);
      const uint8_t k = lattice.kind(c);
      if (k == kNodeInterface) {
        sum += lattice.mass[c];
      } else if (k == kNodeFluid) {
        double delta_rho = 0;
        for (int q = 0; q < d2q9::kQ; ++q) delta_rho += lattice.load_shifted(lattice.cur, q, c);
        sum += 1.0 + delta_rho;
      }
    }
  }
  int ranks = 1;
  MPI_Comm_size(comm_, &ranks);
  std::vector<double> sums(static_cast<size_t>(ranks), 0.0);
  MPI_Allgather(&sum, 1, MPI_DOUBLE, sums.data(), 1, MPI_DOUBLE, comm_);
  double total = 0;
  for (const double s : sums) total += s;
  return total;
}

template <typename Real>
double SlabLbm<Real>::peak_speed() const {
  double local = state_.counters.peak_speed, peak = 0;
  MPI_Allreduce(&local, &peak, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return peak;
}

template <typename Real>
int64_t SlabLbm<Real>::active_cells() const {
  long long local = state_.counters.active_cells, total = 0;
  MPI_Allreduce(&local, &total, 1, MPI_LONG_LONG, MPI_SUM, comm_);
  return total;
}

template <typename Real>
DecomposedLbm::Fields SlabLbm<Real>::gather_fields() const {
  // Five values per cell of the slab, one slab after the other in x order:
  // the same arithmetic per cell as the single-process engine's fields.
  const Lattice<Real>& lattice = state_.lattice;
  const int width = lattice.nx, ny = lattice.ny;
  const size_t cells = static_cast<size_t>(width) * ny;
  constexpr int kValues = 5;  // fill, type, density, ux, uy
  std::vector<double> local(kValues * cells, 0.0);
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < width; ++x) {
      const size_t c = lattice.index(x, y);
      const size_t k = static_cast<size_t>(y) * width + x;
      const uint8_t kind = lattice.kind(c);
      local[k] =
          kind == kNodeFluid ? 1.0 : (kind == kNodeInterface ? lattice.fill[lattice.cur][c] : 0.0);
      local[cells + k] = kind;
      if (!is_liquid(lattice.node[c])) continue;
      const CellMoments m = lattice.moments(lattice.cur, c);
      local[2 * cells + k] = m.rho;
      local[3 * cells + k] = m.ux;
      local[4 * cells + k] = m.uy;
    }
  }
  int ranks = 1;
  MPI_Comm_size(comm_, &ranks);
  std::vector<int> counts, displacements;
  std::vector<double> all;
  if (rank_ == 0) {
    counts.resize(static_cast<size_t>(ranks));
    displacements.resize(static_cast<size_t>(ranks));
    for (int k = 0; k < ranks; ++k) {
      const SlabBlock& b = plan_blocks_[static_cast<size_t>(k)];
      counts[static_cast<size_t>(k)] = kValues * b.width() * ny;
      displacements[static_cast<size_t>(k)] = kValues * b.x_begin * ny;
    }
    all.resize(static_cast<size_t>(kValues) * config_.nx * ny);
  }
  MPI_Gatherv(local.data(), static_cast<int>(local.size()), MPI_DOUBLE, all.data(), counts.data(),
              displacements.data(), MPI_DOUBLE, 0, comm_);
  Fields fields;
  if (rank_ != 0) return fields;
  const int nx = config_.nx;
  const size_t n = static_cast<size_t>(nx) * ny;
  fields.fill.assign(n, 0.0);
  fields.types.assign(n, CellType::kGas);
  fields.density.assign(n, 0.0);
  fields.ux.assign(n, 0.0);
  fields.uy.assign(n, 0.0);
  for (const SlabBlock& b : plan_blocks_) {
    const size_t slab_cells = static_cast<size_t>(b.width()) * ny;
    const double* from = all.data() + static_cast<size_t>(kValues) * b.x_begin * ny;
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < b.width(); ++x) {
        const size_t k = static_cast<size_t>(y) * b.width() + x;
        const size_t g = static_cast<size_t>(y) * nx + (b.x_begin + x);
        fields.fill[g] = from[k];
        fields.types[g] = static_cast<CellType>(static_cast<int>(from[slab_cells + k]));
        fields.density[g] = from[2 * slab_cells + k];
        fields.ux[g] = from[3 * slab_cells + k];
        fields.uy[g] = from[4 * slab_cells + k];
      }
    }
  }
  return fields;
}

}  // namespace

std::unique_ptr<DecomposedLbm> make_decomposed_lbm(const LbmConfig& config,
                                                   StoragePrecision precision, const SlabPlan& plan,
                                                   MPI_Comm comm) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  if (static_cast<int>(plan.blocks.size()) != ranks)
    throw std::invalid_argument("the plan has " + std::to_string(plan.blocks.size()) +
                                " slabs for " + std::to_string(ranks) + " ranks");
  if (plan.nx != config.nx || plan.ny != config.ny)
    throw std::invalid_argument("the plan is for another lattice size");
  if (precision == StoragePrecision::kFloat)
    return std::make_unique<SlabLbm<float>>(config, plan, comm);
  return std::make_unique<SlabLbm<double>>(config, plan, comm);
}

}  // namespace cosim::fluid::decomposition
