// Free-surface D2Q9 lattice Boltzmann engine in lattice units.
//
// Structure-of-arrays distributions, one fused pull-stream-collide kernel,
// mass tracking for the free surface (Koerner et al. 2005; Thuerey 2007) and
// Guo forcing for gravity. The engine knows nothing about scenes or SI units:
// fluid_service/model/scene_setup.h builds it from a scene, and the models
// there convert its outputs.
//
// Storage precision (float or double) is a template parameter of the
// implementation; LbmEngine is the precision-free interface at the level of
// "advance one step", so no virtual call happens per cell.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cosim::fluid {

enum class CellType : uint8_t {
  kGas = 0,
  kInterface = 1,
  kFluid = 2,
  kObstacle = 3,  // resting no-slip solid inside the domain
  kGrain = 4,     // inside a moving grain (see LbmEngine::set_grains)
};

// Free-surface elevation of one column of cells, in cells, as a height
// function: summed from the bed up to the highest fluid or interface cell,
// fluid, grain and obstacle cells count full, interface cells their fill
// fraction and gas cells nothing. Where the surface is one layer of
// interface cells this is that cell's y plus its fill; where a disturbed
// surface is smeared over two layers, or holds a sub-cell gas pocket, only
// the liquid is counted (taking the top cell's y would count the partly
// filled and empty cells under it as water). cell_at(y) returns the pair
// (CellType, fill fraction) of the column's cell at height y.
template <class CellAt>
double column_height_function(int ny, const CellAt& cell_at) {
  int top = -1;
  for (int y = ny - 1; y >= 0 && top < 0; --y) {
    const CellType t = cell_at(y).first;
    if (t == CellType::kFluid || t == CellType::kInterface) top = y;
  }
  double h = 0;
  for (int y = 0; y <= top; ++y) {
    const auto [t, fill] = cell_at(y);
    if (t == CellType::kInterface) {
      h += fill < 0 ? 0.0 : (fill > 1 ? 1.0 : fill);
    } else if (t != CellType::kGas) {
      h += 1;
    }
  }
  return h;
}

enum class CollisionKind { kBgk, kTrt };
// How links that end inside a grain are closed: Ladd's bounce-back with the
// wall half-way along the link, or Bouzidi's linear interpolation with the
// wall where the link crosses the circle.
enum class GrainBoundaryScheme { kSimpleBounceBack, kInterpolatedBounceBack };
enum class StoragePrecision { kDouble, kFloat };

enum class BoundaryKind {
  kNoSlip,          // bounce-back, wall half-way between the last cell and the ghost
  kFreeSlip,        // specular reflection
  kPeriodic,        // both opposite sides must be periodic
  kVelocityInlet,   // left side only: moving-wall bounce-back (Ladd)
  kPressureOutlet,  // right side only: anti-bounce-back at the reference density
};

struct LbmConfig {
  int nx = 0, ny = 0;  // cells
  double tau = 0.6;
  CollisionKind collision = CollisionKind::kTrt;
  double trt_magic = 0.25;  // Lambda
  // Upper bound on TRT's odd relaxation time tau- (0 or less: none, Lambda
  // alone sets it). Near tau = 1/2 Lambda makes tau- huge (7,000 at water's
  // tau = 0.500035): the odd non-equilibrium moments then barely relax, and
  // what the free surface feeds them every step piles up as surface noise.
  double trt_max_tau_minus = 0;
  bool smagorinsky = false;
  double smagorinsky_constant = 0.1;
  double gravity = 0;       // lattice units, points -y
  double body_force_x = 0;  // lattice acceleration along +x (driven channels)
  BoundaryKind left = BoundaryKind::kNoSlip;
  BoundaryKind right = BoundaryKind::kNoSlip;
  BoundaryKind bottom = BoundaryKind::kNoSlip;
  BoundaryKind top = BoundaryKind::kNoSlip;
  double inlet_velocity = 0;  // lattice units; peak velocity when parabolic
  bool inlet_parabolic = false;
  double outlet_density = 1.0;
  // Interface conversions happen at m > (1 + h) rho and m < -h rho (Thuerey 2007).
  double conversion_hysteresis = 1e-3;
  // Atmospheric density at the free surface; the hydrostatic initialisation uses it too.
  double atmospheric_density = 1.0;
  GrainBoundaryScheme grain_boundary = GrainBoundaryScheme::kSimpleBounceBack;
  int threads = 0;  // OpenMP threads; 0 keeps the runtime default
  // Steps with fewer active-tile cells than this run serially: below it the
  // fork-join of the team costs more than it saves on a shared machine.
  int64_t parallel_min_cells = 32768;
};

struct CellState {
  CellType type = CellType::kGas;
  double fill = 0;  // eps = m/rho, 1 in fluid, 0 in gas
  double mass = 0;  // lattice mass
  double density = 0;
  double ux = 0, uy = 0;
};

// A disc the fluid flows around, in lattice units: cell (i, j) spans
// [i, i+1] x [j, j+1], so its centre is at (i + 1/2, j + 1/2).
struct GrainDisc {
  double x = 0, y = 0;    // centre
  double vx = 0, vy = 0;  // cells per step
  double omega = 0;       // radians per step, counter-clockwise
  double radius = 0;      // cells: the hydraulic radius the fluid sees
};

// What the fluid did to one grain over the last step, lattice units: force
// (momentum per step) and torque about the grain's centre.
struct GrainLoad {
  double fx = 0, fy = 0, torque = 0;
};

class LbmEngine {
 public:
  virtual ~LbmEngine() = default;

  // Initial liquid: fill fraction per cell (x fastest, y up, nx*ny values),
  // obstacle mask (same layout, may be empty). Cells with fill >= 1 become
  // fluid, 0 < fill < 1 interface. The density is hydrostatic in each column
  // (rho = rho_A exp(3 g d), d the liquid depth above the cell centre) and the
  // distributions are those of a fluid at rest under Guo forcing.
  virtual void initialise(const std::vector<double>& fill,
                          const std::vector<uint8_t>& obstacle) = 0;
  // Periodic or pressure-driven flows without a free surface start uniform.
  virtual void initialise_uniform(double density, double ux, double uy) = 0;

  virtual void step() = 0;
  virtual int64_t step_count() const = 0;

  virtual const LbmConfig& config() const = 0;
  virtual StoragePrecision precision() const = 0;
  virtual std::string description() const = 0;  // e.g. "trt+smagorinsky/double"

  virtual CellState cell(int x, int y) const = 0;
  // Fill fraction of every cell (x fastest); obstacles report 0.
  virtual std::vector<double> fill_field() const = 0;
  virtual std::vector<CellType> type_field() const = 0;
  // Density and velocity per cell; gas and obstacle cells report 0.
  virtual void macroscopic_fields(std::vector<double>& density, std::vector<double>& ux,
                                  std::vector<double>& uy) const = 0;

  // Liquid mass: fluid density plus interface mass plus the ledger of excess
  // mass not yet placed. Deterministic whatever the thread count.
  virtual double total_mass() const = 0;
  virtual double mass_ledger() const = 0;
  // Net mass that entered through the inlet and outlet since the start.
  virtual double boundary_inflow() const = 0;
  // Peak lattice speed over liquid and interface cells, from the last step.
  virtual double peak_speed() const = 0;
  virtual int64_t active_cells() const = 0;        // liquid + interface cells updated last step
  virtual int64_t total_cell_updates() const = 0;  // summed over all steps
  virtual bool finite() const = 0;

  // Moves the grains to these states before the next step(). Cells whose
  // centre lies inside a disc become grain cells. Cells a grain leaves are
  // refilled: with liquid around, equilibrium at the grain-surface velocity
  // plus a neighbour's non-equilibrium part (fluid, or an empty interface
  // cell if gas is next to it); with none, gas. The mass of covered cells
  // goes to the ledger and refilled cells take theirs from it: the
  // wall-velocity term of the moving bounce-back is what pushes the
  // displaced water aside and raises the free surface
  // (particle_coupling/grain_mapping.h). With initial_placement covered
  // liquid is simply removed (the scene's water is given with the grains
  // already in it).
  // The number and order of grains must stay the same between calls.
  virtual void set_grains(const std::vector<GrainDisc>& grains, bool initial_placement) = 0;
  // Per grain, from the last step (momentum exchange with Wen et al.'s 2014
  // Galilean-invariant correction, plus the momentum of covered and
  // refilled cells). Zero before the first step.
  virtual const std::vector<GrainLoad>& grain_loads() const = 0;
  // Free-surface elevation in a column of cells (column_height_function).
  virtual double surface_height(int column) const = 0;
  // Mass that moving walls (grain links) put into the fluid so far; the
  // ledger takes it back, so total_mass() is unaffected.
  virtual double grain_wall_mass() const = 0;

  // The runtime detector (health_scan.h): the first unhealthy liquid or
  // interface cell, scanning rows from the bed up and x fastest. Unhealthy: a
  // non-finite density, velocity or interface mass, a density <= 0, or a
  // speed above max_mach * c_s (c_s = 1/sqrt(3)). A full scan of the lattice;
  // call it when peak_speed() trips, and every few tens of steps.
  struct HealthIssue {
    bool found = false;
    int64_t step = 0;      // step_count() at the scan
    int x = -1, y = -1;    // cell
    std::string quantity;  // "density", "velocity", "mass" or "mach"
    double value = 0;      // the offending value (density, speed, mass or Mach)
  };
  virtual HealthIssue first_unhealthy_cell(double max_mach) const = 0;

  // Checkpoints: the whole evolving state (distributions, fill, mass, cell
  // kinds, activity map, counters) as bytes, restored bit for bit into an
  // engine built with the same config. restore_state throws
  // std::invalid_argument for bytes of another lattice or precision.
  virtual std::string save_state() const = 0;
  virtual void restore_state(const std::string& bytes) = 0;
};

std::unique_ptr<LbmEngine> make_lbm_engine(const LbmConfig& config, StoragePrecision precision);

}  // namespace cosim::fluid
