// One-dimensional shallow-water equations by finite volumes: the paper's 1D
// reference model.
//
//   h_t + (hu)_x = 0
//   (hu)_t + (hu^2 + g h^2 / 2)_x = -g h z_x
//
// Scheme:
//  - HLL Riemann solver (for the 1D system without a passive scalar HLLC
//    reduces to HLL) with the wave-speed estimates of Toro (2001), including
//    the dry-bed speeds u - 2c / u + 2c, so that a dry neighbour (h = 0) is
//    handled exactly: no division by h, and a cell is dry when h <= dry_depth;
//  - hydrostatic reconstruction (Audusse, Bouchut, Bristeau, Klein & Perthame,
//    SIAM J. Sci. Comput. 25, 2004) at each face, which keeps a lake at rest
//    over any bed at rest to round-off, wet or partly dry, and keeps h >= 0
//    under the CFL condition;
//  - second order in space by MUSCL reconstruction of h, u and the surface
//    h + z with the monotonised central (MC) limiter, plus Audusse's centred
//    bed-slope term;
//    cells next to a dry cell fall back to first order (zero slopes), which
//    keeps the shoreline of a lake at rest exact;
//  - second order in time by SSP-RK2 (Heun: two Euler stages, averaged),
//    whose convexity carries positivity over from the Euler stage.
//    Scheme::kFirstOrder gives the plain Godunov-type scheme with forward
//    Euler, for comparison.
//
// Positivity needs dt * (largest wave speed) <= dx / 2 for the second-order
// scheme (the half-cell faces), dx for the first-order one.
//
// Boundaries are ghost cells: a wall mirrors the velocity (zero mass flux,
// imposed exactly), transmissive copies the state, periodic wraps around.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace cosim::fluid {

class ShallowWater1D {
 public:
  enum class Boundary { kWall, kTransmissive, kPeriodic };
  enum class Scheme { kMusclSspRk2, kFirstOrder };

  // cells >= 2 over [0, length]; gravity > 0. Starts dry on a flat bed.
  ShallowWater1D(int cells, double length, double gravity);

  // Depth and velocity per cell (sizes must equal cells()). Negative depths
  // are rejected; velocities of dry cells are ignored.
  void set_state(std::span<const double> depth, std::span<const double> velocity);
  // Bed elevation z per cell (default 0).
  void set_bed(std::span<const double> bed);
  void set_boundaries(Boundary left, Boundary right);
  void set_scheme(Scheme scheme) { scheme_ = scheme; }
  // Depth at or below which a cell counts as dry; default 1e-10 m.
  void set_dry_depth(double depth);
  // Depth and discharge hu per cell as they are (checkpoints: bit for bit).
  void set_conserved_state(std::span<const double> depth, std::span<const double> discharge);

  // Advances by dt. Returns the CFL number dt * max|wave speed| / dx seen in
  // the step's stages (so callers with a fixed dt can refuse an unstable run).
  double step(double dt);
  // Largest dt with CFL number cfl for the current state.
  double max_stable_dt(double cfl) const;
  // Largest HLL wave-speed magnitude over all faces of the current state.
  double max_wave_speed() const;

  int cells() const { return cells_; }
  double length() const { return length_; }
  double dx() const { return dx_; }
  double gravity() const { return gravity_; }
  double dry_depth() const { return dry_depth_; }
  Scheme scheme() const { return scheme_; }
  double cell_centre(int i) const { return (i + 0.5) * dx_; }

  const std::vector<double>& depth() const { return h_; }
  const std::vector<double>& discharge() const { return hu_; }  // hu
  const std::vector<double>& bed() const { return z_; }
  std::vector<double> velocity() const;  // hu/h, 0 where dry
  double total_volume() const;           // sum of h dx, m^2 (per unit width)
  bool finite() const;

  std::string scheme_name() const;

 private:
  // Face states of every cell, and the fluxes and cell rates built from them.
  struct Workspace {
    std::vector<double> h_left, h_right, u_left, u_right, z_left, z_right;
    std::vector<double> mass_flux, momentum_flux_left, momentum_flux_right;
    std::vector<double> dh, dhu;
  };

  // Rates dU/dt of state (h, hu); returns the largest wave speed used.
  double rates(const std::vector<double>& h, const std::vector<double>& hu, Workspace& w) const;
  void reconstruct(const std::vector<double>& h, const std::vector<double>& hu, Workspace& w) const;
  void clean(std::vector<double>& h, std::vector<double>& hu) const;

  int cells_;
  double length_, dx_, gravity_;
  double dry_depth_ = 1e-10;
  Scheme scheme_ = Scheme::kMusclSspRk2;
  Boundary left_ = Boundary::kWall, right_ = Boundary::kWall;
  std::vector<double> h_, hu_, z_;
  // Scratch, kept between steps to avoid allocation in the loop.
  Workspace work_;
  std::vector<double> stage_h_, stage_hu_;
};

}  // namespace cosim::fluid
