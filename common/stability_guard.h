// The stability guard: refuses, before anything runs, a scene outside the
// region where the methods are known to work, and says how to fix it.
//
// Every threshold lives in kGuardThresholds below, with the reason for it.
// The stability maps (docs/stability.md) chart where the methods
// really fail and set this table; docs/stability.md mirrors it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "hydraulic_radius.h"
#include "scene_loader.h"
#include "units.h"

namespace cosim {

// The numbers come from the stability maps of docs/stability.md:
// bench_fluid_stability_map (decaying shear wave; dry dam break at 32 and 64
// cells per h0) and bench_grain_stability_map. The refusals cover every
// point the maps show unstable, with one grid step (a factor 3 in tau - 1/2)
// of margin where the maps allow it; warnings mark where they show errors
// above 10%.
struct GuardThresholds {
  // tau - 1/2 margins, per operator, without a subgrid model. The dam break
  // blows up with BGK at tau - 1/2 <= 3e-4 from Mach 0.25 (64 cells per h0),
  // and with TRT (magic 1/4) at tau - 1/2 <= 1e-3 from Mach 0.1 and <= 3e-3
  // at Mach 0.3: near 1/2 its odd rate omega- = 1/(1/2 + 1/4/(tau - 1/2))
  // all but stops relaxing, which the free surface does not survive.
  double bgk_tau_margin_warning = 0.003;
  double bgk_tau_margin_error = 0.001;
  double trt_tau_margin_warning = 0.03;
  double trt_tau_margin_error = 0.01;
  // With Smagorinsky the effective tau grows with the local strain rate, so
  // only the molecular tau must stay above 1/2 (both operators are stable
  // down to tau - 1/2 = 1e-4 below their Mach limits).
  double subgrid_tau_margin_warning = 1e-4;
  double subgrid_tau_margin_error = 0.0;
  // Peak Mach number on the expected peak speed (compressibility error ~
  // Ma^2). TRT + Smagorinsky holds to Mach 0.3 and blows up from 0.4; BGK +
  // Smagorinsky blows up at Mach 0.3 (64 cells per h0) and holds to 0.25;
  // the plain operators hold to 0.3 above their tau margins.
  double mach_warning = 0.1;
  double mach_error = 0.3;
  double bgk_subgrid_mach_error = 0.25;
  // Water deeper than h0 by more than this fraction: a warning (the front
  // can outrun 2 sqrt(g h0) and the Mach number the time step was sized for).
  double water_above_h0_warning = 0.05;
  // Hydrostatic density variation 3*g*h over the reference depth (lattice units).
  double hydrostatic_warning = 0.01;
  double hydrostatic_error = 0.03;
  // DEM, as fractions of the critical step: the default largest step; the
  // map's restitution error stays within 10% up to 0.2 (warning above), and
  // nothing blows up up to 0.3 (refusal above; the first blow-up is at 0.5,
  // restitution 0.1, a resting column gaining energy).
  double dem_dt_fraction_default = 0.1;
  double dem_dt_fraction_warning = 0.2;
  double dem_dt_fraction_error = 0.3;
  // Coupling, force held over the DEM sub-steps (coupling.force HOLD): the
  // coupled map (two settling discs, 3 cells of hydraulic radius) blows up at
  // every density ratio rho_s/rho_f from 0.3 to 1.5 and every sub-step count
  // the DEM guard lets run (5 to 50), at 2.5 from 10 sub-steps (5 ends 31%
  // off), and is stable at 5; AVERAGE_TWO_STEPS is stable at every mapped
  // point. One-off runs: at 2.5 HOLD holds from 4.5 cells of hydraulic
  // radius; at 1.2 it blows up at 4.5 and 6 cells too (stable at 7.5 and 9);
  // at 1.01 the fluid runs 30 times faster than the grains at 7.5 cells.
  // Refused below the first ratio at any resolution, and below the second
  // under the hydraulic radius: that covers every unstable point of the map.
  double hold_density_ratio_error = 2.5;
  double hold_small_disc_density_ratio_error = 5.0;
  double hold_hydraulic_radius_cells_error = 4.5;
  // Fluid nodes (cell widths) between two touching grains after the
  // hydraulic-radius reduction; 2D pores do not percolate below this. The
  // default kappa keeps this gap (hydraulic_radius.h).
  double min_fluid_gap_cells = fluid::kMinFluidGapCells;
  // Smallest lattice that still resolves anything, cells per side.
  int min_cells_per_side = 4;
  // Memory above which a scene is refused (bytes), to fail before allocating.
  double memory_error_bytes = 16.0 * 1024 * 1024 * 1024;
  // The runtime detector: a run stops when a cell's speed exceeds this Mach
  // number (or its density or velocity is not finite, or its density <= 0).
  double runtime_max_mach = 0.5;
  // Steps between two full scans of the lattice (negative densities show in
  // no speed); the peak speed is checked every step.
  int runtime_scan_interval = 50;
};

inline constexpr GuardThresholds kGuardThresholds{};

// Everything `cosim check` prints, derived once from a validated scene.
struct DerivedParameters {
  std::optional<LatticeUnits> lattice;  // LBM scenes only
  double end_seconds = 0;
  int64_t fluid_steps = 0;  // LBM scenes
  double memory_bytes = 0;  // estimated, fluid lattice

  // Grains.
  bool has_grains = false;
  bool box2d = false;                  // grains.engine "box2d": judged by Box2D's own rule
  double smallest_radius = 0;          // m
  bool grain_sizes_exact = false;      // from a grain file; a sample: from its distribution
  double dem_critical_dt = 0;          // s, stiffest contact (DEM; 0 for Box2D)
  double dem_dt_fraction = 0;          // allowed fraction of the critical step (DEM)
  double grain_rule_step = 0;          // s, the engine's own sub-step rule
  double dem_dt = 0;                   // s, the engine sub-step the run takes
  int dem_substeps = 0;                // per fluid step, or per frame in dry scenes
  int64_t dem_steps = 0;               // for dry scenes
  double hydraulic_radius_factor = 1;  // kappa, given or hydraulic_radius.h's default
  double fluid_gap_cells = 0;          // between the two smallest touching grains
};

DerivedParameters derive_parameters(const LoadedScene& loaded);

struct GuardReport {
  std::vector<std::string> warnings;
  std::vector<std::string> errors;
};

GuardReport run_stability_guard(const LoadedScene& loaded);

// The linear spring-dashpot's critical step 2/omega*(sqrt(1+alpha^2)-alpha),
// omega = sqrt(k_n/m) with m the reduced mass (kg/m) and k_n in N/m per m.
double dem_critical_time_step(double k_n, double reduced_mass, double alpha);

}  // namespace cosim
