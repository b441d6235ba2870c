// The free-surface engine as a composition of its rooms. One step:
// (1) copy periodic ghosts (lattice/edges.h); (2) the fused stream-collide,
// in place, over the tiles holding liquid (stream_collide.h), which for
// interface cells also exchanges mass (free_surface/mass_exchange.h),
// rebuilds the distributions arriving from gas (free_surface/atmosphere.h),
// closes grain links (particle_coupling/) and lists the cells to convert;
// (3) conversions, serially in tile order (free_surface/cell_conversion.h,
// deterministic), with the excess or missing mass placed along the surface
// normal or in the ledger (free_surface/excess_mass.h); (4) flip the state's
// parity (lattice/lattice.h: where each distribution lives). Grains are mapped onto the lattice
// between steps (particle_coupling/grain_mapping.h).
//
// Choices beyond Koerner et al. (2005) and Thuerey (2007), each explained
// where it is made: the atmospheric density is corrected hydrostatically to
// the link point (atmospheric()); one-cell droplets turn to gas with their
// mass in the ledger; the ledger is placed at most 0.1 cell mass per receiver
// per conversion; the normal-based extra reconstruction of Thuerey is not
// used (with the 3x3 normal it rebuilt horizontal links under slightly tilted
// surfaces and detuned the standing wave by 20%).
#include "free_surface_lbm.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "engine_state.h"
#include "free_surface/cell_conversion.h"
#include "free_surface/initial_state.h"
#include "health_scan.h"
#include "lattice/collision.h"
#include "lattice/edges.h"
#include "lattice/lattice.h"
#include "lattice/node_flags.h"
#include "particle_coupling/grain_coupling.h"
#include "particle_coupling/grain_mapping.h"
#include "stream_collide.h"
#include "sweep_parameters.h"

namespace cosim::fluid {

const LbmConfig& validated(const LbmConfig& config) {
  if (config.nx < 2 || config.ny < 2)
    throw std::invalid_argument("lattice must be at least 2x2 cells");
  if (config.tau <= 0.5) throw std::invalid_argument("tau must exceed 1/2");
  if (config.trt_max_tau_minus > 0 && config.trt_max_tau_minus <= 0.5)
    throw std::invalid_argument("the TRT bound on tau- must exceed 1/2");
  const bool periodic_x =
      config.left == BoundaryKind::kPeriodic || config.right == BoundaryKind::kPeriodic;
  const bool periodic_y =
      config.bottom == BoundaryKind::kPeriodic || config.top == BoundaryKind::kPeriodic;
  if (periodic_x && (config.left != config.right))
    throw std::invalid_argument("periodic edges must be set on both left and right");
  if (periodic_y && (config.bottom != config.top))
    throw std::invalid_argument("periodic edges must be set on both bottom and top");
  if (config.right == BoundaryKind::kVelocityInlet ||
      config.left == BoundaryKind::kPressureOutlet ||
      config.bottom == BoundaryKind::kVelocityInlet || config.top == BoundaryKind::kVelocityInlet ||
      config.bottom == BoundaryKind::kPressureOutlet || config.top == BoundaryKind::kPressureOutlet)
    throw std::invalid_argument("velocity inlet is left only, pressure outlet right only");
  return config;
}

SweepParameters sweep_parameters(const LbmConfig& config) {
  SweepParameters p;
  RelaxationParameters& relaxation = p.relaxation;
  relaxation.tau = config.tau;
  relaxation.trt_magic = config.trt_magic;
  if (config.trt_max_tau_minus > 0) {
    relaxation.trt_max_tau_minus = config.trt_max_tau_minus;
    // At a fixed tau the bound is a smaller Lambda, so the kernel without
    // Smagorinsky stays as it was; with it, the collision bounds tau- per
    // cell (folding would shrink tau- further wherever the model raises tau).
    if (!config.smagorinsky)
      relaxation.trt_magic =
          std::min(config.trt_magic, (config.tau - 0.5) * (config.trt_max_tau_minus - 0.5));
  }
  relaxation.smagorinsky_c2 = config.smagorinsky_constant * config.smagorinsky_constant;
  relaxation.ax = config.body_force_x;
  relaxation.ay = -config.gravity;
  p.atmosphere.density = config.atmospheric_density;
  p.atmosphere.gravity = config.gravity;
  p.outlet_density = config.outlet_density;
  p.conversion_hysteresis = config.conversion_hysteresis;
  p.grain_boundary = config.grain_boundary;
  p.threads = config.threads > 0 ? config.threads : omp_get_max_threads();
  p.parallel_min_cells = config.parallel_min_cells;
  return p;
}

namespace {

// The engine: owns the lattice and the coupling state, and runs the rooms
// in the step's order.
template <typename Real>
class FreeSurfaceLbm final : public LbmEngine {
 public:
  explicit FreeSurfaceLbm(const LbmConfig& config);

  void initialise(const std::vector<double>& fill, const std::vector<uint8_t>& obstacle) override;
  void initialise_uniform(double density, double ux, double uy) override;
  void step() override;
  int64_t step_count() const override { return state_.counters.steps; }
  const LbmConfig& config() const override { return config_; }
  StoragePrecision precision() const override {
    return sizeof(Real) == sizeof(double) ? StoragePrecision::kDouble : StoragePrecision::kFloat;
  }
  std::string description() const override;
  CellState cell(int x, int y) const override;
  std::vector<double> fill_field() const override;
  std::vector<CellType> type_field() const override;
  void macroscopic_fields(std::vector<double>& density, std::vector<double>& ux,
                          std::vector<double>& uy) const override;
  double total_mass() const override;
  double mass_ledger() const override { return state_.ledger; }
  double boundary_inflow() const override { return state_.counters.boundary_inflow; }
  double peak_speed() const override { return state_.counters.peak_speed; }
  int64_t active_cells() const override { return state_.counters.active_cells; }
  int64_t total_cell_updates() const override { return state_.counters.total_updates; }
  bool finite() const override { return state_.counters.finite; }
  void set_grains(const std::vector<GrainDisc>& grains, bool initial_placement) override {
    map_grains(state_.lattice, state_.grains, state_.ledger, config_.atmospheric_density, grains,
               initial_placement);
  }
  const std::vector<GrainLoad>& grain_loads() const override { return state_.grains.loads; }
  double surface_height(int column) const override;
  double grain_wall_mass() const override { return state_.grains.wall_mass; }
  HealthIssue first_unhealthy_cell(double max_mach) const override {
    return cosim::fluid::first_unhealthy_cell(state_.lattice, state_.counters.steps, max_mach);
  }
  std::string save_state() const override { return save_engine_state(state_); }
  void restore_state(const std::string& bytes) override { restore_engine_state(state_, bytes); }

 private:
  template <CollisionKind Op, bool Smag>
  void sweep() {
    StreamCollideSweep<Real>(state_.lattice, edges_, state_.grains, parameters_, active_)
        .template run<Op, Smag>();
  }
  void convert_cells();
  void reset_counters();

  LbmConfig config_;
  SweepParameters parameters_;
  EngineState<Real> state_;
  LatticeEdges edges_;
  ActiveTiles active_;
};

template <typename Real>
FreeSurfaceLbm<Real>::FreeSurfaceLbm(const LbmConfig& config)
    : config_(validated(config)),
      parameters_(sweep_parameters(config_)),
      state_(config_.nx, config_.ny,
             config_.left == BoundaryKind::kPeriodic || config_.right == BoundaryKind::kPeriodic,
             config_.bottom == BoundaryKind::kPeriodic || config_.top == BoundaryKind::kPeriodic) {
  state_.lattice.accel_x = parameters_.relaxation.ax;
  state_.lattice.accel_y = parameters_.relaxation.ay;
  active_.out.resize(state_.lattice.tile_liquid.size());
  edges_ = setup_edges(state_.lattice, config_);
}

template <typename Real>
std::string FreeSurfaceLbm<Real>::description() const {
  std::string d = config_.collision == CollisionKind::kBgk ? "bgk" : "trt";
  if (config_.smagorinsky) d += "+smagorinsky";
  d += sizeof(Real) == sizeof(double) ? "/double" : "/float";
  return d;
}

template <typename Real>
void FreeSurfaceLbm<Real>::reset_counters() {
  state_.counters.steps = 0;
  state_.ledger = 0;
  state_.counters.boundary_inflow = 0;
  state_.counters.total_updates = 0;
}

template <typename Real>
void FreeSurfaceLbm<Real>::initialise(const std::vector<double>& fill,
                                      const std::vector<uint8_t>& obstacle) {
  initialise_hydrostatic(state_.lattice, fill, obstacle, config_.atmospheric_density,
                         config_.gravity);
  reset_counters();
}

template <typename Real>
void FreeSurfaceLbm<Real>::initialise_uniform(double density, double ux, double uy) {
  cosim::fluid::initialise_uniform(state_.lattice, density, ux, uy);
  reset_counters();
}

template <typename Real>
void FreeSurfaceLbm<Real>::convert_cells() {
  std::vector<size_t> to_fluid, to_gas;
  for (const size_t tile : active_.tiles) {
    for (const int64_t c : active_.out[tile].to_fluid) to_fluid.push_back(static_cast<size_t>(c));
    for (const int64_t c : active_.out[tile].to_gas) to_gas.push_back(static_cast<size_t>(c));
  }
  cosim::fluid::convert_cells(state_.lattice, to_fluid, to_gas, state_.conversion_marks,
                              state_.ledger, config_.atmospheric_density);
}

template <typename Real>
void FreeSurfaceLbm<Real>::step() {
  Lattice<Real>& lattice = state_.lattice;
  StepCounters& counters = state_.counters;
  GrainCoupling& grains = state_.grains;
  active_.list(lattice.tile_liquid);

  dispatch_collision(config_.collision, config_.smagorinsky,
                     [this]<CollisionKind Op, bool Smag>() { sweep<Op, Smag>(); });

  double peak2 = 0;
  int64_t updates = 0;
  // Grain loads: covering and refilling (from set_grains), then every link,
  // summed in tile order so that the result does not depend on threads.
  grains.loads.swap(grains.pending_loads);
  grains.pending_loads.assign(grains.loads.size(), GrainLoad{});
  for (const size_t tile : active_.tiles) {
    const TileOutput& out = active_.out[tile];
    if (!(out.peak_speed2 <= peak2)) peak2 = out.peak_speed2;
    counters.boundary_inflow += out.inflow;
    updates += out.updates;
    // The wall-velocity terms create or destroy mass; the ledger holds the
    // opposite, so that the total stays conserved to round-off.
    grains.wall_mass += out.grain_wall_mass;
    state_.ledger -= out.grain_wall_mass;
    for (const GrainLinkLoad& link : out.grain_links) {
      GrainLoad& load = grains.loads[static_cast<size_t>(link.grain)];
      load.fx += link.fx;
      load.fy += link.fy;
      load.torque += link.torque;
    }
  }
  convert_cells();
  lattice.cur = 1 - lattice.cur;
  ++counters.steps;
  counters.peak_speed = std::sqrt(peak2);
  counters.active_cells = updates;
  counters.total_updates += updates;
  if (!std::isfinite(counters.peak_speed) || !std::isfinite(state_.ledger)) counters.finite = false;
}

template <typename Real>
CellState FreeSurfaceLbm<Real>::cell(int x, int y) const {
  const Lattice<Real>& lattice = state_.lattice;
  const size_t c = lattice.index(x, y);
  CellState s;
  s.type = static_cast<CellType>(lattice.kind(c));
  if (!is_liquid(lattice.node[c])) return s;
  const CellMoments m = lattice.moments(lattice.cur, c);
  s.density = m.rho;
  s.ux = m.ux;
  s.uy = m.uy;
  s.fill = s.type == CellType::kFluid ? 1.0 : lattice.fill[lattice.cur][c];
  s.mass = s.type == CellType::kFluid ? m.rho : lattice.mass[c];
  return s;
}

template <typename Real>
std::vector<double> FreeSurfaceLbm<Real>::fill_field() const {
  const Lattice<Real>& lattice = state_.lattice;
  const int nx = lattice.nx, ny = lattice.ny;
  std::vector<double> out(static_cast<size_t>(nx) * ny, 0.0);
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t c = lattice.index(x, y);
      const uint8_t k = lattice.kind(c);
      out[static_cast<size_t>(y) * nx + x] =
          k == kNodeFluid ? 1.0 : (k == kNodeInterface ? lattice.fill[lattice.cur][c] : 0.0);
    }
  }
  return out;
}

template <typename Real>
std::vector<CellType> FreeSurfaceLbm<Real>::type_field() const {
  const Lattice<Real>& lattice = state_.lattice;
  const int nx = lattice.nx, ny = lattice.ny;
  std::vector<CellType> out(static_cast<size_t>(nx) * ny);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      out[static_cast<size_t>(y) * nx + x] =
          static_cast<CellType>(lattice.kind(lattice.index(x, y)));
  return out;
}

template <typename Real>
void FreeSurfaceLbm<Real>::macroscopic_fields(std::vector<double>& density, std::vector<double>& ux,
                                              std::vector<double>& uy) const {
  const Lattice<Real>& lattice = state_.lattice;
  const int nx = lattice.nx, ny = lattice.ny;
  const size_t n = static_cast<size_t>(nx) * ny;
  density.assign(n, 0.0);
  ux.assign(n, 0.0);
  uy.assign(n, 0.0);
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      const size_t c = lattice.index(x, y);
      if (!is_liquid(lattice.node[c])) continue;
      const CellMoments m = lattice.moments(lattice.cur, c);
      const size_t k = static_cast<size_t>(y) * nx + x;
      density[k] = m.rho;
      ux[k] = m.ux;
      uy[k] = m.uy;
    }
  }
}

template <typename Real>
double FreeSurfaceLbm<Real>::surface_height(int column) const {
  const Lattice<Real>& lattice = state_.lattice;
  const int x = std::clamp(column, 0, lattice.nx - 1);
  return column_height_function(lattice.ny, [&](int y) {
    const size_t c = lattice.index(x, y);
    return std::pair{static_cast<CellType>(lattice.kind(c)),
                     static_cast<double>(lattice.fill[lattice.cur][c])};
  });
}

template <typename Real>
double FreeSurfaceLbm<Real>::total_mass() const {
  const Lattice<Real>& lattice = state_.lattice;
  const int nx = lattice.nx, ny = lattice.ny;
  // Per-tile sums in a fixed cell order, then the tiles in index order: the
  // result does not depend on the number of threads.
  std::vector<double> tile_sum(lattice.tile_liquid.size(), 0.0);
  const int64_t tiles = static_cast<int64_t>(tile_sum.size());
  // Same rule as the kernel: a small lattice sums serially (a fork-join of
  // spinning threads on a loaded machine costs far more than the sum).
  int64_t liquid_cells = 0;
  for (const int n : lattice.tile_liquid) liquid_cells += n;
  const bool parallel = liquid_cells >= config_.parallel_min_cells;
#pragma omp parallel for num_threads(parameters_.threads) schedule(static) if (parallel)
  for (int64_t t = 0; t < tiles; ++t) {
    if (lattice.tile_liquid[t] == 0) continue;
    const int tx = static_cast<int>(t % lattice.tiles_x);
    const int ty = static_cast<int>(t / lattice.tiles_x);
    const int x0 = tx * kTileX, x1 = std::min(nx, x0 + kTileX);
    const int y0 = ty * kTileY, y1 = std::min(ny, y0 + kTileY);
    double sum = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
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
    tile_sum[t] = sum;
  }
  double total = state_.ledger;
  for (const double s : tile_sum) total += s;
  return total;
}

}  // namespace

std::unique_ptr<LbmEngine> make_lbm_engine(const LbmConfig& config, StoragePrecision precision) {
  if (precision == StoragePrecision::kFloat) return std::make_unique<FreeSurfaceLbm<float>>(config);
  return std::make_unique<FreeSurfaceLbm<double>>(config);
}

}  // namespace cosim::fluid
