// One step: (1) copy periodic ghosts; (2) the fused pull stream-collide over
// the tiles holding liquid, which for interface cells also exchanges mass
// and rebuilds the distributions arriving from gas, and lists the cells to
// convert; (3) conversions, serially in tile order (deterministic): filled
// cells turn their gas neighbours into interface cells, emptied cells turn
// their fluid neighbours into interface cells, and the excess or missing
// mass goes to interface neighbours along the surface normal or into the
// ledger; (4) swap the two lattices.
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
#include <cstring>
#include <stdexcept>
#include <utility>

#include "io/state_bytes.h"
#include "lattice/collision.h"
#include "lattice/d2q9.h"

namespace cosim::fluid {
namespace {

using namespace d2q9;

// Node kinds in the low nibble of the node byte. Real cells use the CellType
// values; the ghost layer around the domain carries the boundary kinds.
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
constexpr uint8_t kKindMask = 0x0F;
// Fluid cell whose eight neighbours are all fluid: the branch-free kernel applies.
constexpr uint8_t kBulkBit = 0x10;
// Interface classes of Thuerey's refined mass exchange.
constexpr uint8_t kNoFluidNeighboursBit = 0x20;
constexpr uint8_t kNoGasNeighboursBit = 0x40;
// Interface cell with no liquid neighbour at all: a one-cell droplet.
constexpr uint8_t kIsolatedBit = 0x80;
constexpr uint8_t kBulkFluid = kNodeFluid | kBulkBit;

// Tiles of the activity map. Wide tiles keep the streams of the pull kernel long.
constexpr int kTileX = 128;
constexpr int kTileY = 8;

inline bool is_liquid(uint8_t node) {
  const uint8_t kind = node & kKindMask;
  return kind == kNodeFluid || kind == kNodeInterface;
}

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

// One link closed by a grain: the momentum it gave the grain this step.
struct GrainLinkLoad {
  int32_t grain;
  double fx, fy, torque;
};

struct TileOutput {
  double peak_speed2 = 0;
  double inflow = 0;
  double grain_wall_mass = 0;  // mass the grains' wall-velocity terms put in
  int64_t updates = 0;
  std::vector<GrainLinkLoad> grain_links;
  std::vector<int64_t> to_fluid;
  std::vector<int64_t> to_gas;
};

template <typename Real>
class FreeSurfaceLbm final : public LbmEngine {
 public:
  explicit FreeSurfaceLbm(const LbmConfig& config);

  void initialise(const std::vector<double>& fill, const std::vector<uint8_t>& obstacle) override;
  void initialise_uniform(double density, double ux, double uy) override;
  void step() override;
  int64_t step_count() const override { return steps_; }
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
  double mass_ledger() const override { return ledger_; }
  double boundary_inflow() const override { return boundary_inflow_; }
  double peak_speed() const override { return peak_speed_; }
  int64_t active_cells() const override { return active_cells_; }
  int64_t total_cell_updates() const override { return total_updates_; }
  bool finite() const override { return finite_; }
  void set_grains(const std::vector<GrainDisc>& grains, bool initial_placement) override;
  const std::vector<GrainLoad>& grain_loads() const override { return loads_; }
  double surface_height(int column) const override;
  double grain_wall_mass() const override { return grain_wall_mass_; }

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y + 1) * width_ + (x + 1); }
  int cell_x(size_t c) const { return static_cast<int>(c % width_) - 1; }
  int cell_y(size_t c) const { return static_cast<int>(c / width_) - 1; }
  size_t tile_of(size_t c) const {
    return static_cast<size_t>(cell_y(c) / kTileY) * tiles_x_ + cell_x(c) / kTileX;
  }
  // Real cell behind an index, following periodic edges; -1 for a wall ghost.
  int64_t resolve(size_t c) const;
  uint8_t kind(size_t c) const { return node_[c] & kKindMask; }

  // Distribution q of cell c in buffer b, as stored: the deviation f - w
  // from the rest state (better resolved in float, and all arithmetic stays
  // on deviations so that round-off scales with them).
  double load_shifted(int b, int q, size_t c) const {
    return static_cast<double>(f_[b][q * plane_ + c]);
  }
  void store_shifted(int b, int q, size_t c, double value) {
    f_[b][q * plane_ + c] = static_cast<Real>(value);
  }
  CellMoments moments(int b, size_t c) const;
  void set_equilibrium(int b, size_t c, double rho, double ux, double uy, bool at_rest_under_force);

  void setup_ghosts();
  void sync_periodic_ghosts(int b);
  void refresh_flags(size_t c);
  void refresh_all_flags();
  void refresh_changed_flags();
  void set_kind(size_t c, uint8_t new_kind);

  template <CollisionKind Op, bool Smag>
  void run_kernel();
  // First cell from c (at most end) that is not bulk fluid.
  size_t end_of_bulk(size_t c, size_t end) const {
    // Eight node bytes at a time: byte by byte, this scan took 5% of a
    // pure-fluid step on the periodic 1024^2 lattice (perf), now 2.8%.
    constexpr uint64_t kEightBulk = 0x0101010101010101ull * kBulkFluid;
    for (uint64_t word; c + 8 <= end; c += 8) {
      std::memcpy(&word, &node_[c], sizeof word);
      if (word != kEightBulk) break;
    }
    while (c < end && node_[c] == kBulkFluid) ++c;
    return c;
  }
  // Returns the largest squared speed of the run.
  template <CollisionKind Op, bool Smag>
  double bulk_run(size_t begin, size_t end);
  template <CollisionKind Op, bool Smag>
  void update_cell(size_t c, TileOutput& out);

  void convert_cells();
  double liquid_fraction(size_t c) const;  // in the new buffer, during conversions
  // Atmospheric reconstruction of the shifted distribution i arriving at an
  // interface cell of fill eps and velocity u: feq_i + feq_opp - f_opp at the
  // surface pressure (see update_cell).
  double atmospheric(int i, double ux, double uy, double eps, double normal_y, double f_out) const {
    // The atmospheric pressure holds at the surface. The rebuilt distribution
    // imposes its density half-way along the link, half a cell above the
    // centre, while the surface sits at eps - 1/2 above the centre along the
    // normal: the link point lies (1 - eps) n_y above the surface and sees
    // rho_A (1 - 3 g (1 - eps) n_y) (hydrostatics, c_s^2 = 1/3). Without this
    // the imposed pressure jumps by 3 g each time the surface crosses a cell,
    // which for small waves is as large as the wave's own pressure signal
    // and damps it; a full top row (eps = 1) imposes rho_A exactly.
    const double rho_a =
        config_.atmospheric_density *
        (1.0 - 3.0 * config_.gravity * (1.0 - std::clamp(eps, 0.0, 1.0)) * normal_y);
    const int o = kOpposite[i];
    return (equilibrium(i, rho_a, ux, uy) - kWeight[i]) +
           (equilibrium(o, rho_a, ux, uy) - kWeight[o]) - f_out;
  }
  // Unit outward surface normal -grad(eps)/|grad(eps)| of an interface
  // cell, from the current fill fractions; (0, 0) where eps is flat.
  std::pair<double, double> interface_normal(size_t c) const;
  void distribute_excess(size_t c, double excess, bool filled);

  // Offset from grain g's centre to lattice point (px, py), with periodic
  // edges taken the short way round, and the grain surface's velocity there.
  struct SurfacePoint {
    double rx, ry, ux, uy;
  };
  SurfacePoint grain_surface(int32_t g, double px, double py) const {
    const GrainDisc& d = grains_[static_cast<size_t>(g)];
    double rx = px - d.x, ry = py - d.y;
    if (periodic_x_) rx -= nx_ * std::round(rx / nx_);
    if (periodic_y_) ry -= ny_ * std::round(ry / ny_);
    return {rx, ry, d.vx - d.omega * ry, d.vy + d.omega * rx};
  }
  // The distribution arriving at cell c along direction i from grain node
  // `source` (bounce-back of f_out with the wall-velocity term), and the
  // momentum that link hands the grain.
  double grain_link(size_t c, int i, size_t source, double f_out, TileOutput& out) const;
  void refill_cell(size_t c, int32_t grain);

  LbmConfig config_;
  RelaxationParameters relaxation_;
  int nx_, ny_;
  size_t width_, height_, cells_;
  size_t plane_;  // stride between the distributions' planes (cells_ padded)
  int tiles_x_, tiles_y_;
  int threads_;
  bool periodic_x_, periodic_y_;
  std::array<int64_t, kQ> offset_{};
  std::vector<Real> f_[2];
  std::vector<double> fill_[2];
  std::vector<double> mass_;
  std::vector<uint8_t> node_;
  std::vector<uint8_t> scratch_;        // conversion markers, always zero between steps
  std::vector<double> inlet_velocity_;  // per row
  std::vector<std::pair<size_t, size_t>> periodic_ghosts_;  // (ghost, real partner)
  std::vector<int> tile_liquid_;
  std::vector<TileOutput> tile_out_;
  std::vector<size_t> active_tiles_;
  // Runs [first, last) of active_tiles_ that share a tile row (run_kernel).
  std::vector<std::pair<size_t, size_t>> tile_bands_;
  std::vector<size_t> changed_;
  // Grains: owner per node (-1 outside grains; periodic ghosts mirror their
  // partner), the list of grain cells, and the previous owner map (all -1
  // between calls to set_grains, where it holds the old map for a moment).
  std::vector<int32_t> owner_;
  std::vector<int32_t> previous_owner_;
  std::vector<size_t> grain_cells_;
  std::vector<size_t> next_grain_cells_;
  std::vector<GrainDisc> grains_;
  std::vector<GrainLoad> pending_loads_;  // from covering and refilling, added at the next step
  std::vector<GrainLoad> loads_;
  double grain_wall_mass_ = 0;
  int cur_ = 0;
  int64_t steps_ = 0;
  double ledger_ = 0;
  double boundary_inflow_ = 0;
  double peak_speed_ = 0;
  int64_t active_cells_ = 0;
  int64_t total_updates_ = 0;
  bool finite_ = true;

 public:
  HealthIssue first_unhealthy_cell(double max_mach) const override;
  std::string save_state() const override;
  void restore_state(const std::string& bytes) override;

 private:
  // THE list of checkpointed state, walked by both save_state and
  // restore_state (add new state here, nowhere else). Not in it: what the
  // config fixes (sizes, offsets, relaxation, ghosts, inlet profile) and the
  // per-step scratch rebuilt at the start of every step (active_tiles_,
  // tile_out_, changed_).
  template <typename Self, typename Visit>
  static void visit_state(Self& self, Visit&& visit) {
    visit(self.f_[0]);
    visit(self.f_[1]);
    visit(self.fill_[0]);
    visit(self.fill_[1]);
    visit(self.mass_);
    visit(self.node_);
    visit(self.scratch_);
    visit(self.tile_liquid_);
    visit(self.cur_);
    visit(self.steps_);
    visit(self.ledger_);
    visit(self.boundary_inflow_);
    visit(self.peak_speed_);
    visit(self.active_cells_);
    visit(self.total_updates_);
    visit(self.finite_);
    visit(self.owner_);
    visit(self.grain_cells_);
    visit(self.grains_);
    visit(self.pending_loads_);
    visit(self.loads_);
    visit(self.grain_wall_mass_);
  }
};

template <typename Real>
FreeSurfaceLbm<Real>::FreeSurfaceLbm(const LbmConfig& config)
    : config_(config), nx_(config.nx), ny_(config.ny) {
  if (nx_ < 2 || ny_ < 2) throw std::invalid_argument("lattice must be at least 2x2 cells");
  if (config.tau <= 0.5) throw std::invalid_argument("tau must exceed 1/2");
  if (config.trt_max_tau_minus > 0 && config.trt_max_tau_minus <= 0.5)
    throw std::invalid_argument("the TRT bound on tau- must exceed 1/2");
  periodic_x_ = config.left == BoundaryKind::kPeriodic || config.right == BoundaryKind::kPeriodic;
  periodic_y_ = config.bottom == BoundaryKind::kPeriodic || config.top == BoundaryKind::kPeriodic;
  if (periodic_x_ && (config.left != config.right))
    throw std::invalid_argument("periodic edges must be set on both left and right");
  if (periodic_y_ && (config.bottom != config.top))
    throw std::invalid_argument("periodic edges must be set on both bottom and top");
  if (config.right == BoundaryKind::kVelocityInlet ||
      config.left == BoundaryKind::kPressureOutlet ||
      config.bottom == BoundaryKind::kVelocityInlet || config.top == BoundaryKind::kVelocityInlet ||
      config.bottom == BoundaryKind::kPressureOutlet || config.top == BoundaryKind::kPressureOutlet)
    throw std::invalid_argument("velocity inlet is left only, pressure outlet right only");

  relaxation_.tau = config.tau;
  relaxation_.trt_magic = config.trt_magic;
  if (config.trt_max_tau_minus > 0) {
    relaxation_.trt_max_tau_minus = config.trt_max_tau_minus;
    // At a fixed tau the bound is a smaller Lambda, so the kernel without
    // Smagorinsky stays as it was; with it, the collision bounds tau- per
    // cell (folding would shrink tau- further wherever the model raises tau).
    if (!config.smagorinsky)
      relaxation_.trt_magic =
          std::min(config.trt_magic, (config.tau - 0.5) * (config.trt_max_tau_minus - 0.5));
  }
  relaxation_.smagorinsky_c2 = config.smagorinsky_constant * config.smagorinsky_constant;
  relaxation_.ax = config.body_force_x;
  relaxation_.ay = -config.gravity;

  width_ = static_cast<size_t>(nx_) + 2;
  height_ = static_cast<size_t>(ny_) + 2;
  cells_ = width_ * height_;
  // Planes a whole number of 64-byte lines apart share one alignment, so the
  // bulk kernel's vector stores to all nine can be aligned at once; a plane
  // of a multiple of 4 KiB would alias the planes' addresses in the caches.
  const size_t per_line = 64 / sizeof(Real);
  plane_ = (cells_ + per_line - 1) / per_line * per_line;
  if (plane_ * sizeof(Real) % 4096 == 0) plane_ += per_line;
  tiles_x_ = (nx_ + kTileX - 1) / kTileX;
  tiles_y_ = (ny_ + kTileY - 1) / kTileY;
  threads_ = config.threads > 0 ? config.threads : omp_get_max_threads();
  for (int i = 0; i < kQ; ++i) offset_[i] = kCx[i] + kCy[i] * static_cast<int64_t>(width_);

  for (auto& buffer : f_) buffer.assign(kQ * plane_, Real(0));
  for (auto& buffer : fill_) buffer.assign(cells_, 0.0);
  mass_.assign(cells_, 0.0);
  node_.assign(cells_, kNodeGas);
  owner_.assign(cells_, -1);
  previous_owner_.assign(cells_, -1);
  scratch_.assign(cells_, 0);
  tile_liquid_.assign(static_cast<size_t>(tiles_x_) * tiles_y_, 0);
  tile_out_.resize(tile_liquid_.size());

  inlet_velocity_.assign(ny_, 0.0);
  for (int y = 0; y < ny_; ++y) {
    const double s = (y + 0.5) / ny_;
    inlet_velocity_[y] = config.inlet_parabolic ? 4.0 * config.inlet_velocity * s * (1.0 - s)
                                                : config.inlet_velocity;
  }
  setup_ghosts();
}

template <typename Real>
std::string FreeSurfaceLbm<Real>::description() const {
  std::string d = config_.collision == CollisionKind::kBgk ? "bgk" : "trt";
  if (config_.smagorinsky) d += "+smagorinsky";
  d += sizeof(Real) == sizeof(double) ? "/double" : "/float";
  return d;
}

template <typename Real>
int64_t FreeSurfaceLbm<Real>::resolve(size_t c) const {
  int x = cell_x(c);
  int y = cell_y(c);
  if (x < 0 || x >= nx_) {
    if (!periodic_x_) return -1;
    x = (x + nx_) % nx_;
  }
  if (y < 0 || y >= ny_) {
    if (!periodic_y_) return -1;
    y = (y + ny_) % ny_;
  }
  return static_cast<int64_t>(index(x, y));
}

template <typename Real>
void FreeSurfaceLbm<Real>::setup_ghosts() {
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
  for (int y = -1; y <= ny_; ++y) {
    for (int x = -1; x <= nx_; ++x) {
      const bool outside_x = x < 0 || x >= nx_;
      const bool outside_y = y < 0 || y >= ny_;
      if (!outside_x && !outside_y) continue;
      const size_t g = index(x, y);
      const int64_t partner = resolve(g);
      if (partner >= 0) {
        periodic_ghosts_.emplace_back(g, static_cast<size_t>(partner));
        continue;
      }
      uint8_t kind;
      if (outside_x && outside_y) {
        // A corner: behind a periodic edge it is the other edge's wall;
        // between two walls, bounce-back (also the double reflection of two free-slip walls).
        const BoundaryKind side_x = x < 0 ? config_.left : config_.right;
        const BoundaryKind side_y = y < 0 ? config_.bottom : config_.top;
        const bool open_x =
            side_x == BoundaryKind::kVelocityInlet || side_x == BoundaryKind::kPressureOutlet;
        if (periodic_x_)
          kind = ghost_kind(side_y, false);
        else if (periodic_y_)
          kind = ghost_kind(side_x, true);
        else if (open_x && side_y == BoundaryKind::kFreeSlip)
          kind = ghost_kind(side_x, true);  // the open side, reflected by the free-slip wall
        else
          kind = kNodeWallNoSlip;
      } else if (outside_x) {
        kind = ghost_kind(x < 0 ? config_.left : config_.right, true);
      } else {
        kind = ghost_kind(y < 0 ? config_.bottom : config_.top, false);
      }
      node_[g] = kind;
    }
  }
}

template <typename Real>
void FreeSurfaceLbm<Real>::sync_periodic_ghosts(int b) {
  // Shared out among the team when called from run_kernel's parallel region
  // (serial, the copy of a 1024^2 lattice's ghosts was 3% of its step, with
  // the other thread waiting); each ghost copies from a real cell only.
  const int64_t count = static_cast<int64_t>(periodic_ghosts_.size());
#pragma omp for schedule(static)
  for (int64_t i = 0; i < count; ++i) {
    const auto [ghost, partner] = periodic_ghosts_[static_cast<size_t>(i)];
    node_[ghost] = node_[partner];
    owner_[ghost] = owner_[partner];
    fill_[b][ghost] = fill_[b][partner];
    for (int q = 0; q < kQ; ++q) f_[b][q * plane_ + ghost] = f_[b][q * plane_ + partner];
  }
}

template <typename Real>
CellMoments FreeSurfaceLbm<Real>::moments(int b, size_t c) const {
  double delta_rho = 0, jx = 0, jy = 0;
  for (int q = 0; q < kQ; ++q) {
    const double f = load_shifted(b, q, c);
    delta_rho += f;
    jx += kCx[q] * f;
    jy += kCy[q] * f;
  }
  const double rho = 1.0 + delta_rho;
  // Stored distributions are post-collision: Guo's collision adds the whole
  // force to the momentum, so the physical velocity is (j - F/2)/rho.
  if (rho <= 0) return {rho, 0, 0};
  return {rho, jx / rho - 0.5 * relaxation_.ax, jy / rho - 0.5 * relaxation_.ay};
}

template <typename Real>
void FreeSurfaceLbm<Real>::set_equilibrium(int b, size_t c, double rho, double ux, double uy,
                                           bool at_rest_under_force) {
  const double fx = rho * relaxation_.ax;
  const double fy = rho * relaxation_.ay;
  for (int q = 0; q < kQ; ++q) {
    const double cu = kCx[q] * ux + kCy[q] * uy;
    double f =
        kWeight[q] * ((rho - 1.0) + rho * (3.0 * cu + 4.5 * cu * cu - 1.5 * (ux * ux + uy * uy)));
    // Post-collision state of a fluid at rest under Guo forcing: feq + S/2,
    // whose pre-collision partner has momentum -F/2 and so velocity 0.
    if (at_rest_under_force) f += 1.5 * kWeight[q] * (kCx[q] * fx + kCy[q] * fy);
    store_shifted(b, q, c, f);
  }
}

template <typename Real>
void FreeSurfaceLbm<Real>::set_kind(size_t c, uint8_t new_kind) {
  const bool was_liquid = is_liquid(node_[c]);
  node_[c] = new_kind;
  const bool now_liquid = is_liquid(new_kind);
  if (was_liquid != now_liquid) tile_liquid_[tile_of(c)] += now_liquid ? 1 : -1;
  changed_.push_back(c);
}

template <typename Real>
void FreeSurfaceLbm<Real>::refresh_flags(size_t c) {
  const uint8_t k = kind(c);
  if (k != kNodeFluid && k != kNodeInterface) {
    node_[c] = k;
    return;
  }
  int fluid = 0, gas = 0, interface = 0;
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = resolve(c + offset_[i]);
    if (n < 0) continue;
    const uint8_t nk = kind(static_cast<size_t>(n));
    fluid += nk == kNodeFluid;
    gas += nk == kNodeGas;
    interface += nk == kNodeInterface;
  }
  uint8_t node = k;
  if (k == kNodeFluid) {
    bool all_fluid = fluid == kQ - 1;
    // A wall ghost next to the cell also needs the general kernel.
    for (int i = 1; i < kQ && all_fluid; ++i)
      if (resolve(c + offset_[i]) < 0) all_fluid = false;
    if (all_fluid) node |= kBulkBit;
  } else {
    if (fluid == 0) node |= kNoFluidNeighboursBit;
    if (gas == 0) node |= kNoGasNeighboursBit;
    if (fluid == 0 && interface == 0) node |= kIsolatedBit;
  }
  node_[c] = node;
}

// Flags in the 3x3 neighbourhood of every cell whose kind changed.
template <typename Real>
void FreeSurfaceLbm<Real>::refresh_changed_flags() {
  for (const size_t c : changed_) {
    for (int i = 0; i < kQ; ++i) {
      const int64_t n = resolve(c + offset_[i]);
      if (n >= 0) refresh_flags(static_cast<size_t>(n));
    }
  }
  changed_.clear();
}

template <typename Real>
void FreeSurfaceLbm<Real>::refresh_all_flags() {
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x) refresh_flags(index(x, y));
  std::fill(tile_liquid_.begin(), tile_liquid_.end(), 0);
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x)
      if (is_liquid(node_[index(x, y)])) ++tile_liquid_[tile_of(index(x, y))];
}

template <typename Real>
void FreeSurfaceLbm<Real>::initialise(const std::vector<double>& fill,
                                      const std::vector<uint8_t>& obstacle) {
  const size_t n = static_cast<size_t>(nx_) * ny_;
  if (fill.size() != n || (!obstacle.empty() && obstacle.size() != n))
    throw std::invalid_argument("initial fill and obstacle fields must have nx*ny values");
  const double rho_a = config_.atmospheric_density;
  for (int x = 0; x < nx_; ++x) {
    double depth_above = 0;  // liquid height above the current cell, cells
    for (int y = ny_ - 1; y >= 0; --y) {
      const size_t k = static_cast<size_t>(y) * nx_ + x;
      const size_t c = index(x, y);
      if (!obstacle.empty() && obstacle[k]) {
        node_[c] = kNodeObstacle;
        set_equilibrium(cur_, c, rho_a, 0, 0, false);
        continue;
      }
      const double eps = std::clamp(fill[k], 0.0, 1.0);
      // Hydrostatic: c_s^2 d(rho)/dy = -rho g, so rho = rho_A exp(3 g d).
      const double rho = rho_a * std::exp(3.0 * config_.gravity * (depth_above + 0.5 * eps));
      depth_above += eps;
      if (eps <= 0) {
        node_[c] = kNodeGas;
        set_equilibrium(cur_, c, rho_a, 0, 0, false);
        mass_[c] = 0;
        fill_[cur_][c] = 0;
      } else {
        node_[c] = eps >= 1 ? kNodeFluid : kNodeInterface;
        set_equilibrium(cur_, c, rho, 0, 0, true);
        mass_[c] = eps * rho;
        fill_[cur_][c] = eps;
      }
    }
  }
  // A fluid cell must not touch gas: such cells become full interface cells.
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const size_t c = index(x, y);
      if (kind(c) != kNodeFluid) continue;
      for (int i = 1; i < kQ; ++i) {
        const int64_t nb = resolve(c + offset_[i]);
        if (nb >= 0 && kind(static_cast<size_t>(nb)) == kNodeGas) {
          node_[c] = kNodeInterface;
          fill_[cur_][c] = 1.0;
          mass_[c] = moments(cur_, c).rho;
          break;
        }
      }
    }
  }
  refresh_all_flags();
  changed_.clear();
  steps_ = 0;
  ledger_ = 0;
  boundary_inflow_ = 0;
  total_updates_ = 0;
}

template <typename Real>
void FreeSurfaceLbm<Real>::initialise_uniform(double density, double ux, double uy) {
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const size_t c = index(x, y);
      node_[c] = kNodeFluid;
      set_equilibrium(cur_, c, density, ux, uy, false);
      mass_[c] = density;
      fill_[cur_][c] = 1.0;
    }
  }
  refresh_all_flags();
  changed_.clear();
  steps_ = 0;
  ledger_ = 0;
  boundary_inflow_ = 0;
  total_updates_ = 0;
}

// The general kernel: every link is resolved by the kind of the node it
// comes from. Interface cells also exchange mass (paper eq. 6-9, with the
// erratum of eq. 8: weight by the mean fill fraction).
template <typename Real>
template <CollisionKind Op, bool Smag>
void FreeSurfaceLbm<Real>::update_cell(size_t c, TileOutput& out) {
  const int b = cur_;
  const int nb = 1 - cur_;
  const bool interface = kind(c) == kNodeInterface;
  const double eps_self = interface ? fill_[b][c] : 1.0;
  const int class_self = interface ? interface_class(node_[c]) : 0;

  double f[kQ];  // shifted: f_i - w_i
  f[0] = load_shifted(b, 0, c);
  double exchanged = 0;
  double inflow = 0;
  bool have_velocity = false;
  double cell_ux = 0, cell_uy = 0;
  // Only the vertical normal component is needed (surface pressure), once.
  bool have_normal = false;
  double normal_y = 0;
  auto cell_velocity = [&]() {
    if (!have_velocity) {
      const CellMoments m = moments(b, c);
      cell_ux = m.ux;
      cell_uy = m.uy;
      have_velocity = true;
    }
  };

  for (int i = 1; i < kQ; ++i) {
    const int o = kOpposite[i];
    const double f_out = load_shifted(b, o, c);  // what this cell sends back along the link
    size_t source = c - offset_[i];
    int direction = i;
    uint8_t source_kind = kind(source);
    if (source_kind == kNodeWallFreeSlipY || source_kind == kNodeWallFreeSlipX) {
      // Specular reflection: the particle left the neighbour beside the wall.
      if (source_kind == kNodeWallFreeSlipY) {
        source = c - kCx[i];
        direction = kMirrorY[i];
      } else {
        source = c - kCy[i] * static_cast<int64_t>(width_);
        direction = kMirrorX[i];
      }
      source_kind = kind(source);
      // Beside an open boundary the mirrored particle comes from it.
      if (!(source_kind == kNodeFluid || source_kind == kNodeInterface || source_kind == kNodeGas ||
            source_kind == kNodeInlet || source_kind == kNodeOutlet))
        source_kind = kNodeWallNoSlip;
    }
    switch (source_kind) {
      case kNodeFluid:
      case kNodeInterface: {
        const double f_in = load_shifted(b, direction, source);
        f[i] = f_in;
        if (interface) {
          if (source_kind == kNodeFluid) {
            exchanged += f_in - f_out;
          } else {
            const double weight = 0.5 * (eps_self + fill_[b][source]);
            exchanged +=
                weight * refined_exchange(class_self, interface_class(node_[source]), f_in, f_out);
          }
        }
        break;
      }
      case kNodeGas: {
        // Atmospheric reconstruction (Koerner et al. 2005).
        cell_velocity();
        if (!have_normal) {
          normal_y = interface_normal(c).second;
          have_normal = true;
        }
        f[i] = atmospheric(i, cell_ux, cell_uy, eps_self, normal_y, f_out);
        break;
      }
      case kNodeGrain: {
        f[i] = grain_link(c, i, source, f_out, out);
        if (interface) exchanged += f[i] - f_out;
        break;
      }
      case kNodeInlet: {
        // Moving-wall bounce-back (Ladd 1994) at the reference density.
        const double u_wall = inlet_velocity_[cell_y(c)];
        f[i] = f_out + 6.0 * kWeight[i] * kCx[i] * u_wall;
        if (interface) exchanged += f[i] - f_out;
        inflow += f[i] - f_out;
        break;
      }
      case kNodeOutlet: {
        // Anti-bounce-back at the outlet density (Ginzburg et al. 2008).
        cell_velocity();
        const double cu = kCx[i] * cell_ux + kCy[i] * cell_uy;
        const double uu = cell_ux * cell_ux + cell_uy * cell_uy;
        f[i] = -f_out +
               2.0 * kWeight[i] * (config_.outlet_density * (1.0 + 4.5 * cu * cu - 1.5 * uu) - 1.0);
        if (interface) exchanged += f[i] - f_out;
        inflow += f[i] - f_out;
        break;
      }
      default:
        f[i] = f_out;  // bounce-back
        break;
    }
  }

  const CellMoments m = collide<Op, Smag>(f, relaxation_);
  for (int q = 0; q < kQ; ++q) store_shifted(nb, q, c, f[q]);
  out.inflow += inflow;
  ++out.updates;
  const double speed2 = m.ux * m.ux + m.uy * m.uy;
  if (!(speed2 <= out.peak_speed2)) out.peak_speed2 = speed2;  // also catches NaN

  if (interface) {
    const double mass = mass_[c] + exchanged;
    mass_[c] = mass;
    fill_[nb][c] = mass / m.rho;
    const double h = config_.conversion_hysteresis;
    const uint8_t node = node_[c];
    const bool no_fluid = (node & kNoFluidNeighboursBit) != 0;
    const bool no_gas = (node & kNoGasNeighboursBit) != 0;
    // Thuerey (2007): besides the hysteresis thresholds, lonely interface
    // cells are emptied (no fluid neighbour, under 10%) so that no stray
    // interface layer survives.
    // A one-cell droplet is below the lattice's resolution: every incoming
    // distribution is rebuilt from the atmosphere, nothing damps it, and at
    // tau near 1/2 its density oscillation grows until it blows up. It turns
    // to gas, and its mass goes to the ledger (it has no interface neighbour
    // to receive it) to be placed with the next conversion.
    // An interface cell with no gas neighbour but a fluid one lies inside the
    // liquid: under a surface smeared over two layers of interface cells, or
    // left behind where a grain went through the surface. It takes no
    // atmospheric link, so its fluid is already full; only its mass says
    // otherwise, and that missing mass would stay as empty volume that floats
    // the surface (+1.7% to +2.8% of a disc's volume pushed into a tank,
    // tests/fluid/test_grain_moving.cpp). It becomes fluid at any fill (Thuerey
    // fills such cells from 90%), the deficit going to the ledger.
    const bool enclosed = no_gas && !no_fluid;
    const bool isolated = (node & kIsolatedBit) != 0;
    if (mass > (1.0 + h) * m.rho || enclosed)
      out.to_fluid.push_back(static_cast<int64_t>(c));
    else if (isolated || mass < -h * m.rho || (no_fluid && !no_gas && mass < 0.1 * m.rho))
      out.to_gas.push_back(static_cast<int64_t>(c));
  }
}

// Branch-free kernel for fluid cells surrounded by fluid.
template <typename Real>
template <CollisionKind Op, bool Smag>
double FreeSurfaceLbm<Real>::bulk_run(size_t begin, size_t end) {
  const Real* __restrict src = f_[cur_].data();
  Real* __restrict dst = f_[1 - cur_].data();
  const size_t n = plane_;
  const int64_t w = static_cast<int64_t>(width_);
  const RelaxationParameters p = relaxation_;
  double peak2 = 0;
#pragma omp simd reduction(max : peak2)
  for (size_t c = begin; c < end; ++c) {
    double f[kQ];
    f[0] = static_cast<double>(src[c]);
    f[1] = static_cast<double>(src[1 * n + c - 1]);
    f[2] = static_cast<double>(src[2 * n + c - w]);
    f[3] = static_cast<double>(src[3 * n + c + 1]);
    f[4] = static_cast<double>(src[4 * n + c + w]);
    f[5] = static_cast<double>(src[5 * n + c - w - 1]);
    f[6] = static_cast<double>(src[6 * n + c - w + 1]);
    f[7] = static_cast<double>(src[7 * n + c + w + 1]);
    f[8] = static_cast<double>(src[8 * n + c + w - 1]);
    const CellMoments m = collide<Op, Smag>(f, p);
    for (int q = 0; q < kQ; ++q) dst[q * n + c] = static_cast<Real>(f[q]);
    // NaN compares false and would be dropped by the max: a NaN speed
    // becomes +inf, which the finite check then reports.
    const double speed2 = m.ux * m.ux + m.uy * m.uy;
    peak2 = std::max(peak2, speed2 == speed2 ? speed2 : HUGE_VAL);
  }
  return peak2;
}

template <typename Real>
template <CollisionKind Op, bool Smag>
void FreeSurfaceLbm<Real>::run_kernel() {
  // One task per band: the active tiles of one tile row, swept a lattice row
  // at a time from the first active tile to the last. A run of bulk cells
  // then goes on across tile edges in one call, and the nine pull streams
  // run the length of the row, as the hardware prefetchers like: with one
  // call per 128-cell tile segment bench/bench_fluid's periodic lattice ran
  // at 0.36-0.39 of the roofline on 2 threads, with whole rows at 0.49-0.60
  // (single-pass bench of the time; docs/fluid-kernel-speed.md has today's).
  // Cells between active tiles are gas and are skipped. Every cell still
  // reports to its own tile, in the same order as before, so the sums do not
  // depend on threads.
  tile_bands_.clear();
  for (size_t i = 0; i < active_tiles_.size(); ++i) {
    if (i == 0 || active_tiles_[i] / tiles_x_ != active_tiles_[i - 1] / tiles_x_)
      tile_bands_.push_back({i, i + 1});
    else
      tile_bands_.back().second = i + 1;
  }
  for (const size_t tile : active_tiles_) {
    TileOutput& out = tile_out_[tile];
    out.peak_speed2 = 0;
    out.inflow = 0;
    out.grain_wall_mass = 0;
    out.grain_links.clear();
    out.updates = 0;
    out.to_fluid.clear();
    out.to_gas.clear();
  }
  const int64_t band_count = static_cast<int64_t>(tile_bands_.size());
  const bool parallel =
      static_cast<int64_t>(active_tiles_.size()) * kTileX * kTileY >= config_.parallel_min_cells;
#pragma omp parallel num_threads(threads_) if (parallel)
  {
    // The bands pull from the ghosts: the loop's closing barrier comes first.
    sync_periodic_ghosts(cur_);
#pragma omp for schedule(dynamic, 1)
    for (int64_t b = 0; b < band_count; ++b) {
      const auto [first, last] = tile_bands_[static_cast<size_t>(b)];
      const size_t row_tile = active_tiles_[first] / tiles_x_ * tiles_x_;
      const int ty = static_cast<int>(active_tiles_[first] / tiles_x_);
      const int x_begin = static_cast<int>(active_tiles_[first] % tiles_x_) * kTileX;
      const int x_end =
          std::min(nx_, (static_cast<int>(active_tiles_[last - 1] % tiles_x_) + 1) * kTileX);
      const int y0 = ty * kTileY, y1 = std::min(ny_, y0 + kTileY);
      for (int y = y0; y < y1; ++y) {
        const size_t row_begin = index(0, y);
        const size_t row_end = index(x_end - 1, y) + 1;
        size_t c = index(x_begin, y);
        while (c < row_end) {
          const uint8_t node = node_[c];
          if (node == kBulkFluid) {
            const size_t run_begin = c;
            c = end_of_bulk(c, row_end);
            const double speed2 = bulk_run<Op, Smag>(run_begin, c);
            // The run's updates go to each tile it crosses; its peak to the
            // first (only the maximum over all tiles is used).
            const size_t x0 = run_begin - row_begin, x1 = c - row_begin;
            TileOutput& head = tile_out_[row_tile + x0 / kTileX];
            if (!(speed2 <= head.peak_speed2)) head.peak_speed2 = speed2;
            for (size_t x = x0; x < x1;) {
              const size_t tile_end = std::min(x1, (x / kTileX + 1) * kTileX);
              tile_out_[row_tile + x / kTileX].updates += static_cast<int64_t>(tile_end - x);
              x = tile_end;
            }
            continue;
          }
          if (is_liquid(node)) {
            const size_t x = c - row_begin;
            update_cell<Op, Smag>(c, tile_out_[row_tile + x / kTileX]);
          }
          ++c;
        }
      }
    }
  }
}

template <typename Real>
std::pair<double, double> FreeSurfaceLbm<Real>::interface_normal(size_t c) const {
  const int b = cur_;
  const double own = std::clamp(fill_[b][c], 0.0, 1.0);
  auto liquid = [&](size_t n, double& value) {
    switch (kind(n)) {
      case kNodeFluid:
        value = 1.0;
        return true;
      case kNodeInterface:
        value = std::clamp(fill_[b][n], 0.0, 1.0);
        return true;
      case kNodeGas:
        value = 0.0;
        return true;
      default:
        return false;
    }
  };
  const int64_t w = static_cast<int64_t>(width_);
  // Behind a wall or solid the fraction is mirrored from the cell beside it
  // along the wall, so the surface meets walls at a right angle and a flat
  // surface has a vertical normal right up to the wall.
  auto fraction = [&](int i) {
    double value = own;
    if (liquid(c + offset_[i], value)) return value;
    if (kCx[i] != 0 && kCy[i] != 0) {
      if (liquid(c + kCy[i] * w, value)) return value;
      if (liquid(c + kCx[i], value)) return value;
    }
    return own;
  };
  // Parker & Youngs style 3x3 stencil: smoother than central differences.
  double gx = 0, gy = 0;
  for (int i = 1; i < kQ; ++i) {
    const double e = fraction(i);
    const double weight = (kCx[i] != 0 && kCy[i] != 0) ? 1.0 : 2.0;
    gx += weight * kCx[i] * e;
    gy += weight * kCy[i] * e;
  }
  const double norm = std::sqrt(gx * gx + gy * gy);
  if (!(norm > 0)) return {0.0, 0.0};
  return {-gx / norm, -gy / norm};
}

template <typename Real>
double FreeSurfaceLbm<Real>::liquid_fraction(size_t c) const {
  switch (kind(c)) {
    case kNodeFluid:
      return 1.0;
    case kNodeInterface:
      return std::clamp(fill_[1 - cur_][c], 0.0, 1.0);
    default:
      return 0.0;
  }
}

// Hands the excess (or missing) mass of a converted cell to its interface
// neighbours, weighted by the surface normal (Thuerey 2007): a filled cell
// pushes its excess outwards, an emptied one takes its deficit from inwards.
// Mass that finds no interface neighbour waits in the ledger and joins the
// next distribution that can place it.
template <typename Real>
void FreeSurfaceLbm<Real>::distribute_excess(size_t c, double excess, bool filled) {
  const int nb = 1 - cur_;
  auto fraction_at = [&](int64_t offset) {
    const int64_t n = resolve(c + offset);
    return n < 0 ? liquid_fraction(c) : liquid_fraction(static_cast<size_t>(n));
  };
  const int64_t w = static_cast<int64_t>(width_);
  const double normal_x = 0.5 * (fraction_at(-1) - fraction_at(1));
  const double normal_y = 0.5 * (fraction_at(-w) - fraction_at(w));

  int64_t receivers[kQ];
  double weights[kQ];
  int count = 0;
  double weight_sum = 0;
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = resolve(c + offset_[i]);
    if (n < 0) continue;
    const size_t nn = static_cast<size_t>(n);
    // Converted cells are fluid or gas by now; new interface cells do receive.
    if (kind(nn) != kNodeInterface) continue;
    const double along = kCx[i] * normal_x + kCy[i] * normal_y;
    receivers[count] = n;
    weights[count] = std::max(0.0, filled ? along : -along);
    weight_sum += weights[count];
    ++count;
  }
  if (count == 0) {
    ledger_ += excess;
    return;
  }
  // Each placement takes at most a tenth of a cell's mass per receiver from
  // the ledger, so a removed droplet returns spread over many conversions
  // instead of flooding one neighbourhood (and triggering conversions there).
  const double limit = 0.1 * config_.atmospheric_density * count;
  const double taken = std::clamp(ledger_, -limit, limit);
  excess += taken;
  ledger_ -= taken;
  if (weight_sum <= 0) {
    for (int k = 0; k < count; ++k) weights[k] = 1.0;
    weight_sum = count;
  }
  double given = 0;
  for (int k = 0; k < count; ++k) {
    const size_t r = static_cast<size_t>(receivers[k]);
    // The last receiver takes the remainder, so the sum is exact.
    const double share = k + 1 == count ? excess - given : excess * weights[k] / weight_sum;
    given += share;
    mass_[r] += share;
    fill_[nb][r] = mass_[r] / moments(nb, r).rho;
  }
}

template <typename Real>
void FreeSurfaceLbm<Real>::convert_cells() {
  const int nb = 1 - cur_;
  std::vector<size_t> to_fluid, to_gas;
  for (const size_t tile : active_tiles_) {
    for (const int64_t c : tile_out_[tile].to_fluid) to_fluid.push_back(static_cast<size_t>(c));
    for (const int64_t c : tile_out_[tile].to_gas) to_gas.push_back(static_cast<size_t>(c));
  }
  if (to_fluid.empty() && to_gas.empty()) return;
  constexpr uint8_t kMarkFluid = 1, kMarkGas = 2, kMarkNew = 4;
  for (const size_t c : to_fluid) scratch_[c] = kMarkFluid;
  for (const size_t c : to_gas) scratch_[c] = kMarkGas;

  // Filled cells: gas neighbours become interface cells, and neighbours about
  // to empty stay interface so that fluid never touches gas.
  std::vector<size_t> created;
  for (const size_t c : to_fluid) {
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = resolve(c + offset_[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (scratch_[nn] == kMarkGas) {
        scratch_[nn] = 0;
      } else if (kind(nn) == kNodeGas && !(scratch_[nn] & kMarkNew)) {
        scratch_[nn] = kMarkNew;
        created.push_back(nn);
      }
    }
  }
  for (const size_t c : to_fluid) set_kind(c, kNodeFluid);
  // New interface cells start at the equilibrium of their liquid neighbours'
  // mean density and velocity, with no mass.
  for (const size_t z : created) {
    double rho = 0, ux = 0, uy = 0;
    int count = 0;
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = resolve(z + offset_[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (!is_liquid(node_[nn]) || (scratch_[nn] & kMarkNew)) continue;
      const CellMoments m = moments(nb, nn);
      rho += m.rho;
      ux += m.ux;
      uy += m.uy;
      ++count;
    }
    if (count > 0) {
      rho /= count;
      ux /= count;
      uy /= count;
    } else {
      rho = config_.atmospheric_density;
    }
    set_equilibrium(nb, z, rho, ux, uy, false);
    mass_[z] = 0;
    fill_[nb][z] = 0;
    set_kind(z, kNodeInterface);
  }
  // Emptied cells: fluid neighbours become interface cells holding their density.
  std::vector<size_t> emptied;
  for (const size_t c : to_gas) {
    if (scratch_[c] != kMarkGas) continue;  // kept by a filling neighbour
    emptied.push_back(c);
    for (int i = 1; i < kQ; ++i) {
      const int64_t n = resolve(c + offset_[i]);
      if (n < 0) continue;
      const size_t nn = static_cast<size_t>(n);
      if (kind(nn) != kNodeFluid || scratch_[nn] == kMarkFluid) continue;
      mass_[nn] = moments(nb, nn).rho;
      fill_[nb][nn] = 1.0;
      set_kind(nn, kNodeInterface);
    }
  }
  for (const size_t c : emptied) set_kind(c, kNodeGas);

  // Excess and missing mass, in list order (deterministic).
  for (const size_t c : to_fluid) {
    const double rho = moments(nb, c).rho;
    const double excess = mass_[c] - rho;
    mass_[c] = rho;
    fill_[nb][c] = 1.0;
    distribute_excess(c, excess, true);
  }
  for (const size_t c : emptied) {
    const double excess = mass_[c];
    mass_[c] = 0;
    fill_[nb][c] = 0;
    distribute_excess(c, excess, false);
  }
  for (const size_t c : to_fluid) scratch_[c] = 0;
  for (const size_t c : to_gas) scratch_[c] = 0;
  for (const size_t z : created) scratch_[z] = 0;

  refresh_changed_flags();
}

template <typename Real>
void FreeSurfaceLbm<Real>::step() {
  active_tiles_.clear();
  for (size_t t = 0; t < tile_liquid_.size(); ++t)
    if (tile_liquid_[t] > 0) active_tiles_.push_back(t);

  const bool bgk = config_.collision == CollisionKind::kBgk;
  if (bgk && config_.smagorinsky)
    run_kernel<CollisionKind::kBgk, true>();
  else if (bgk)
    run_kernel<CollisionKind::kBgk, false>();
  else if (config_.smagorinsky)
    run_kernel<CollisionKind::kTrt, true>();
  else
    run_kernel<CollisionKind::kTrt, false>();

  double peak2 = 0;
  int64_t updates = 0;
  // Grain loads: covering and refilling (from set_grains), then every link,
  // summed in tile order so that the result does not depend on threads.
  loads_.swap(pending_loads_);
  pending_loads_.assign(loads_.size(), GrainLoad{});
  for (const size_t tile : active_tiles_) {
    const TileOutput& out = tile_out_[tile];
    if (!(out.peak_speed2 <= peak2)) peak2 = out.peak_speed2;
    boundary_inflow_ += out.inflow;
    updates += out.updates;
    // The wall-velocity terms create or destroy mass; the ledger holds the
    // opposite, so that the total stays conserved to round-off.
    grain_wall_mass_ += out.grain_wall_mass;
    ledger_ -= out.grain_wall_mass;
    for (const GrainLinkLoad& link : out.grain_links) {
      GrainLoad& load = loads_[static_cast<size_t>(link.grain)];
      load.fx += link.fx;
      load.fy += link.fy;
      load.torque += link.torque;
    }
  }
  convert_cells();
  cur_ = 1 - cur_;
  ++steps_;
  peak_speed_ = std::sqrt(peak2);
  active_cells_ = updates;
  total_updates_ += updates;
  if (!std::isfinite(peak_speed_) || !std::isfinite(ledger_)) finite_ = false;
}

template <typename Real>
CellState FreeSurfaceLbm<Real>::cell(int x, int y) const {
  const size_t c = index(x, y);
  CellState s;
  s.type = static_cast<CellType>(kind(c));
  if (!is_liquid(node_[c])) return s;
  const CellMoments m = moments(cur_, c);
  s.density = m.rho;
  s.ux = m.ux;
  s.uy = m.uy;
  s.fill = s.type == CellType::kFluid ? 1.0 : fill_[cur_][c];
  s.mass = s.type == CellType::kFluid ? m.rho : mass_[c];
  return s;
}

template <typename Real>
std::vector<double> FreeSurfaceLbm<Real>::fill_field() const {
  std::vector<double> out(static_cast<size_t>(nx_) * ny_, 0.0);
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const size_t c = index(x, y);
      const uint8_t k = kind(c);
      out[static_cast<size_t>(y) * nx_ + x] =
          k == kNodeFluid ? 1.0 : (k == kNodeInterface ? fill_[cur_][c] : 0.0);
    }
  }
  return out;
}

template <typename Real>
std::vector<CellType> FreeSurfaceLbm<Real>::type_field() const {
  std::vector<CellType> out(static_cast<size_t>(nx_) * ny_);
  for (int y = 0; y < ny_; ++y)
    for (int x = 0; x < nx_; ++x)
      out[static_cast<size_t>(y) * nx_ + x] = static_cast<CellType>(kind(index(x, y)));
  return out;
}

template <typename Real>
void FreeSurfaceLbm<Real>::macroscopic_fields(std::vector<double>& density, std::vector<double>& ux,
                                              std::vector<double>& uy) const {
  const size_t n = static_cast<size_t>(nx_) * ny_;
  density.assign(n, 0.0);
  ux.assign(n, 0.0);
  uy.assign(n, 0.0);
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const size_t c = index(x, y);
      if (!is_liquid(node_[c])) continue;
      const CellMoments m = moments(cur_, c);
      const size_t k = static_cast<size_t>(y) * nx_ + x;
      density[k] = m.rho;
      ux[k] = m.ux;
      uy[k] = m.uy;
    }
  }
}

// Moving bounce-back on grain links. Pull streaming: the population arriving
// at fluid cell c along c_i comes from the grain node c - c_i; it is what c
// sent towards the grain (f_out, along c_o = -c_i) reflected, plus Ladd's
// wall-velocity term 6 w_i rho_0 c_i.u_w (rho_0 = 1; the ledger absorbs the
// mass it makes). The simple scheme puts the wall half-way along the link.
// The interpolated one (Bouzidi et al. 2001, linear) puts it where the link
// crosses the circle, at q = |x_f - x_w| / |c_i|:
//   q < 1/2:  f_i = 2q f_o(x_f) + (1 - 2q) f_o(x_f + c_i) + 6 w_i c_i.u_w
//   q >= 1/2: f_i = [f_o(x_f) + (2q - 1) f_i(x_f) + 6 w_i c_i.u_w] / (2q)
// (post-collision values). The link hands the grain the momentum
// (c_o - u_w) f_o - (c_i - u_w) f_i (Wen et al. 2014): Ladd's momentum
// exchange plus a correction that makes the force Galilean invariant. Stored
// values are deviations from the rest weights, which removes the uniform
// atmospheric pressure rho_A c_s^2 (its link sum vanishes around a closed
// body anyway): a grain cut by the free surface then feels gauge pressure.
template <typename Real>
double FreeSurfaceLbm<Real>::grain_link(size_t c, int i, size_t source, double f_out,
                                        TileOutput& out) const {
  const int32_t g = owner_[source];
  const int o = kOpposite[i];
  const double cx = cell_x(c) + 0.5, cy = cell_y(c) + 0.5;
  double q = 0.5;
  if (config_.grain_boundary == GrainBoundaryScheme::kInterpolatedBounceBack) {
    // Smallest t in (0, 1] with |x_f + t c_o - X| = R.
    const GrainDisc& d = grains_[static_cast<size_t>(g)];
    double px = cx - d.x, py = cy - d.y;
    if (periodic_x_) px -= nx_ * std::round(px / nx_);
    if (periodic_y_) py -= ny_ * std::round(py / ny_);
    const double ex = kCx[o], ey = kCy[o];
    const double a = ex * ex + ey * ey;
    const double half_b = ex * px + ey * py;
    const double cc = px * px + py * py - d.radius * d.radius;
    const double disc = half_b * half_b - a * cc;
    if (disc >= 0) q = std::clamp((-half_b - std::sqrt(disc)) / a, 1e-3, 1.0);
  }
  const SurfacePoint w = grain_surface(g, cx - q * kCx[i], cy - q * kCy[i]);
  const double wall_term = 6.0 * kWeight[i] * (kCx[i] * w.ux + kCy[i] * w.uy);
  double f_in = f_out + wall_term;
  if (config_.grain_boundary == GrainBoundaryScheme::kInterpolatedBounceBack && q != 0.5) {
    const int b = cur_;
    if (q < 0.5) {
      // Needs the next node away from the wall to be liquid; else simple.
      const size_t behind = c + offset_[i];
      if (is_liquid(node_[behind]))
        f_in = 2.0 * q * f_out + (1.0 - 2.0 * q) * load_shifted(b, o, behind) + wall_term;
    } else {
      f_in = (f_out + (2.0 * q - 1.0) * load_shifted(b, i, c) + wall_term) / (2.0 * q);
    }
  }
  out.grain_wall_mass += f_in - f_out;
  const double fx = -kCx[i] * (f_out + f_in) - w.ux * (f_out - f_in);
  const double fy = -kCy[i] * (f_out + f_in) - w.uy * (f_out - f_in);
  out.grain_links.push_back({g, fx, fy, w.rx * fy - w.ry * fx});
  return f_in;
}

// A cell a grain has left, with liquid around it: the equilibrium at the
// grain surface's velocity there, at the mean density of its liquid
// neighbours, plus the non-equilibrium part of the liquid neighbour that lies
// furthest out from the grain (Caiazzo 2008 calls this the "equilibrium plus
// non-equilibrium" refill). Fluid if it has no gas neighbour, else an empty
// interface cell that the exchange then fills.
template <typename Real>
void FreeSurfaceLbm<Real>::refill_cell(size_t c, int32_t grain) {
  const int b = cur_;
  double rho = 0;
  int liquid = 0, gas = 0;
  size_t donor = 0;
  double donor_score = -HUGE_VAL;
  const SurfacePoint w = grain_surface(grain, cell_x(c) + 0.5, cell_y(c) + 0.5);
  for (int i = 1; i < kQ; ++i) {
    const int64_t n = resolve(c + offset_[i]);
    if (n < 0) continue;
    const size_t nn = static_cast<size_t>(n);
    const uint8_t k = kind(nn);
    if (k == kNodeGas) ++gas;
    if (k != kNodeFluid && k != kNodeInterface) continue;
    ++liquid;
    rho += moments(b, nn).rho;
    // Outward from the grain, fluid before interface.
    const double score =
        (kCx[i] * w.rx + kCy[i] * w.ry) / std::sqrt(kCx[i] * kCx[i] + kCy[i] * kCy[i]) +
        (k == kNodeFluid ? 1e3 : 0.0);
    if (score > donor_score) {
      donor_score = score;
      donor = nn;
    }
  }
  if (liquid == 0) {
    set_equilibrium(b, c, config_.atmospheric_density, 0, 0, false);
    mass_[c] = 0;
    fill_[b][c] = 0;
    set_kind(c, kNodeGas);
    return;
  }
  rho /= liquid;
  const CellMoments dm = moments(b, donor);
  for (int q = 0; q < kQ; ++q) {
    const double neq =
        load_shifted(b, q, donor) - (equilibrium(q, dm.rho, dm.ux, dm.uy) - kWeight[q]);
    store_shifted(b, q, c, equilibrium(q, rho, w.ux, w.uy) - kWeight[q] + neq);
  }
  if (gas == 0) {
    // New fluid: its mass comes from the ledger, and the grain gives it its momentum.
    const double refilled = moments(b, c).rho;
    ledger_ -= refilled;
    mass_[c] = refilled;
    fill_[b][c] = 1.0;
    GrainLoad& load = pending_loads_[static_cast<size_t>(grain)];
    load.fx -= refilled * w.ux;
    load.fy -= refilled * w.uy;
    load.torque -= refilled * (w.rx * w.uy - w.ry * w.ux);
    set_kind(c, kNodeFluid);
  } else {
    mass_[c] = 0;
    fill_[b][c] = 0;
    set_kind(c, kNodeInterface);
  }
}

// Mass of cells a grain covers and creates where it leaves: both go through
// the ledger. The wall-velocity term of the moving bounce-back is what
// pushes the displaced water aside (it adds, per step, the mass of the
// volume the grain sweeps in front of it and removes the same behind), so
// covered water is removed rather than handed to neighbours, which would
// count the displacement twice. Fluid cells covered give the grain their
// momentum (Aidun et al. 1998).
template <typename Real>
void FreeSurfaceLbm<Real>::set_grains(const std::vector<GrainDisc>& grains,
                                      bool initial_placement) {
  if (!initial_placement && grains.size() != grains_.size())
    throw std::invalid_argument("the number of grains changed between steps");
  const int b = cur_;
  grains_ = grains;
  pending_loads_.assign(grains_.size(), GrainLoad{});
  if (loads_.size() != grains_.size()) loads_.assign(grains_.size(), GrainLoad{});

  // New owner map in previous_owner_ (all -1 here), then swap.
  std::vector<int32_t>& next = previous_owner_;
  next_grain_cells_.clear();
  for (size_t g = 0; g < grains_.size(); ++g) {
    const GrainDisc& d = grains_[g];
    if (!(d.radius > 0) || !std::isfinite(d.x) || !std::isfinite(d.y))
      throw std::invalid_argument("grain " + std::to_string(g) +
                                  " has no finite position or radius");
    const int x0 = static_cast<int>(std::floor(d.x - d.radius));
    const int x1 = static_cast<int>(std::ceil(d.x + d.radius));
    const int y0 = static_cast<int>(std::floor(d.y - d.radius));
    const int y1 = static_cast<int>(std::ceil(d.y + d.radius));
    const double r2 = d.radius * d.radius;
    for (int y = y0; y <= y1; ++y) {
      int yy = y;
      if (y < 0 || y >= ny_) {
        if (!periodic_y_) continue;
        yy = ((y % ny_) + ny_) % ny_;
      }
      const double dy = y + 0.5 - d.y;
      for (int x = x0; x <= x1; ++x) {
        const double dx = x + 0.5 - d.x;
        if (dx * dx + dy * dy >= r2) continue;
        int xx = x;
        if (x < 0 || x >= nx_) {
          if (!periodic_x_) continue;
          xx = ((x % nx_) + nx_) % nx_;
        }
        const size_t c = index(xx, yy);
        if (kind(c) == kNodeObstacle) continue;
        if (next[c] < 0) next_grain_cells_.push_back(c);
        next[c] = static_cast<int32_t>(g);
      }
    }
  }
  owner_.swap(previous_owner_);          // owner_: new map; previous_owner_: old map
  grain_cells_.swap(next_grain_cells_);  // next_grain_cells_: old list

  for (const size_t c : grain_cells_) {
    if (previous_owner_[c] >= 0) continue;  // was grain already
    const uint8_t k = kind(c);
    if (k == kNodeFluid || k == kNodeInterface) {
      const CellMoments m = moments(b, c);
      const double mass = k == kNodeFluid ? m.rho : mass_[c];
      if (!initial_placement) {
        ledger_ += mass;
        GrainLoad& load = pending_loads_[static_cast<size_t>(owner_[c])];
        const SurfacePoint w = grain_surface(owner_[c], cell_x(c) + 0.5, cell_y(c) + 0.5);
        load.fx += mass * m.ux;
        load.fy += mass * m.uy;
        load.torque += mass * (w.rx * m.uy - w.ry * m.ux);
      }
    }
    mass_[c] = 0;
    fill_[b][c] = 0;
    set_kind(c, kNodeGrain);
  }
  for (const size_t c : next_grain_cells_) {
    if (owner_[c] < 0) refill_cell(c, previous_owner_[c]);
  }
  for (const size_t c : next_grain_cells_) previous_owner_[c] = -1;

  refresh_changed_flags();
}

template <typename Real>
double FreeSurfaceLbm<Real>::surface_height(int column) const {
  const int x = std::clamp(column, 0, nx_ - 1);
  return column_height_function(ny_, [&](int y) {
    const size_t c = index(x, y);
    return std::pair{static_cast<CellType>(kind(c)), static_cast<double>(fill_[cur_][c])};
  });
}

template <typename Real>
double FreeSurfaceLbm<Real>::total_mass() const {
  // Per-tile sums in a fixed cell order, then the tiles in index order: the
  // result does not depend on the number of threads.
  std::vector<double> tile_sum(tile_liquid_.size(), 0.0);
  const int64_t tiles = static_cast<int64_t>(tile_sum.size());
  // Same rule as the kernel: a small lattice sums serially (a fork-join of
  // spinning threads on a loaded machine costs far more than the sum).
  int64_t liquid_cells = 0;
  for (const int n : tile_liquid_) liquid_cells += n;
  const bool parallel = liquid_cells >= config_.parallel_min_cells;
#pragma omp parallel for num_threads(threads_) schedule(static) if (parallel)
  for (int64_t t = 0; t < tiles; ++t) {
    if (tile_liquid_[t] == 0) continue;
    const int tx = static_cast<int>(t % tiles_x_);
    const int ty = static_cast<int>(t / tiles_x_);
    const int x0 = tx * kTileX, x1 = std::min(nx_, x0 + kTileX);
    const int y0 = ty * kTileY, y1 = std::min(ny_, y0 + kTileY);
    double sum = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const size_t c = index(x, y);
        const uint8_t k = kind(c);
        if (k == kNodeInterface) {
          sum += mass_[c];
        } else if (k == kNodeFluid) {
          double delta_rho = 0;
          for (int q = 0; q < kQ; ++q) delta_rho += load_shifted(cur_, q, c);
          sum += 1.0 + delta_rho;
        }
      }
    }
    tile_sum[t] = sum;
  }
  double total = ledger_;
  for (const double s : tile_sum) total += s;
  return total;
}

template <typename Real>
LbmEngine::HealthIssue FreeSurfaceLbm<Real>::first_unhealthy_cell(double max_mach) const {
  HealthIssue issue;
  issue.step = steps_;
  const double max_speed2 = max_mach * max_mach / 3.0;
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const size_t c = index(x, y);
      if (!is_liquid(node_[c])) continue;
      const CellMoments m = moments(cur_, c);
      const double speed2 = m.ux * m.ux + m.uy * m.uy;
      const char* quantity = nullptr;
      double value = 0;
      if (!std::isfinite(m.rho)) {
        quantity = "density";
        value = m.rho;
      } else if (!std::isfinite(speed2)) {
        quantity = "velocity";
        value = std::sqrt(speed2);
      } else if (kind(c) == kNodeInterface && !std::isfinite(mass_[c])) {
        quantity = "mass";
        value = mass_[c];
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

constexpr uint32_t kLbmCheckpointMagic = 0x314d424c;  // "LBM1"

template <typename Real>
std::string FreeSurfaceLbm<Real>::save_state() const {
  io::StateWriter out;
  out.put(kLbmCheckpointMagic);
  out.put(static_cast<uint32_t>(sizeof(Real)));
  out.put(static_cast<int32_t>(nx_));
  out.put(static_cast<int32_t>(ny_));
  visit_state(*this, [&out](const auto& member) { out.put(member); });
  return out.take();
}

template <typename Real>
void FreeSurfaceLbm<Real>::restore_state(const std::string& bytes) {
  io::StateReader in(bytes, "LBM restore_state");
  if (in.get<uint32_t>() != kLbmCheckpointMagic) in.fail("not an LBM");
  if (in.get<uint32_t>() != sizeof(Real)) in.fail("another storage precision's");
  if (in.get<int32_t>() != nx_ || in.get<int32_t>() != ny_) in.fail("another lattice size's");
  // Fixed-size arrays must come back with the sizes the config gave them.
  const size_t f_size = f_[0].size(), fill_size = fill_[0].size(), tiles = tile_liquid_.size();
  visit_state(*this, [&in](auto& member) { in.get(member); });
  if (!in.done()) in.fail("trailing bytes in the");
  if (f_[0].size() != f_size || f_[1].size() != f_size || fill_[0].size() != fill_size ||
      fill_[1].size() != fill_size || mass_.size() != fill_size || node_.size() != fill_size ||
      scratch_.size() != fill_size || owner_.size() != fill_size || tile_liquid_.size() != tiles ||
      (cur_ != 0 && cur_ != 1)) {
    in.fail("inconsistent");
  }
}

}  // namespace

std::unique_ptr<LbmEngine> make_lbm_engine(const LbmConfig& config, StoragePrecision precision) {
  if (precision == StoragePrecision::kFloat) return std::make_unique<FreeSurfaceLbm<float>>(config);
  return std::make_unique<FreeSurfaceLbm<double>>(config);
}

}  // namespace cosim::fluid
