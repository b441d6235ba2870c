#include "stability_guard.h"

#include <algorithm>
#include <cmath>

#include "bad_input.h"
#include "box2d_time_step.h"
#include "dem_time_step.h"
#include "grain_file.h"
#include "input_limits.h"
#include "scene_validation.h"
#include "sub_step_count.h"

namespace cosim {

namespace {

std::string fmt(const char* format, double value) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// What the grain step rules need about the grains as the scene adapter
// places them. A grain file gives them exactly (the same sums in the same
// order); a generated sample exists only once the grain service has made and
// compacted it, so it is judged by its specification: the smallest diameter
// the distribution allows (a step no longer than the run's), the mid
// diameter and the given column height.
struct GrainFacts {
  double smallest_radius = 0;  // m
  double mean_radius = 0;      // m
  double column_height = 0;    // m, top of the highest grain
  std::size_t count = 0;       // a sample of derived count: 2, "several"
};

GrainFacts grain_facts(const LoadedScene& loaded) {
  const auto& grains = loaded.scene.grains();
  GrainFacts f;
  if (grains.has_sample()) {
    const auto& s = grains.sample();
    f.smallest_radius = 0.5 * s.d_min();
    f.mean_radius = 0.25 * (s.d_min() + s.d_max());
    f.column_height = s.column_height();
    f.count = s.count() > 0 ? static_cast<std::size_t>(s.count()) : 2;
    return f;
  }
  const auto records = read_grain_file(resolve_scene_path(loaded, grains.grain_file()));
  double r = records.front().r;
  double radius_sum = 0;
  for (const auto& g : records) {
    r = std::min(r, g.r);
    radius_sum += g.r;
    f.column_height = std::max(f.column_height, g.y + g.r);
  }
  f.smallest_radius = r;
  f.mean_radius = radius_sum / static_cast<double>(records.size());
  f.count = records.size();
  return f;
}

bool has_several_grains(const LoadedScene& loaded) {
  const auto& grains = loaded.scene.grains();
  if (grains.has_sample()) return grains.sample().count() != 1;
  return read_grain_file(resolve_scene_path(loaded, grains.grain_file())).size() > 1;
}

// More engine steps than limits::kSteps is bad input, not instability: it is
// refused even with --allow-unstable, before any count is held in an integer.
void refuse_step_count(const LoadedScene& loaded, double dem_steps, double dem_dt) {
  if (dem_steps <= limits::kSteps) return;
  throw BadInput(loaded.locate("run.end") + ": run.end: the run would take " +
                 fmt("%.3g", dem_steps) + " DEM steps of " + fmt("%.3g s", dem_dt) +
                 ", more than the " + fmt("%.3g", limits::kSteps) + " this product accepts");
}

}  // namespace

double dem_critical_time_step(double k_n, double reduced_mass, double alpha) {
  return grain::dem::spring_dashpot_critical_step(k_n, reduced_mass, alpha);
}

DerivedParameters derive_parameters(const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  DerivedParameters d;
  d.end_seconds = to_seconds(scene.run().end(), scene);
  const bool lbm = scene.has_fluid() && scene.fluid().model() != scene::SHALLOW_WATER;
  if (lbm) {
    d.lattice = derive_lattice_units(scene);
    d.fluid_steps = to_steps(d.end_seconds, d.lattice->dt);
    const double real_bytes = scene.fluid().precision() == scene::FLOAT ? 4.0 : 8.0;
    // One copy of 9 distributions (streamed in place), plus mass, fill,
    // density and velocity in double, plus one byte of cell type.
    const double bytes_per_cell = 9 * real_bytes + 5 * 8.0 + 1;
    d.memory_bytes = bytes_per_cell * d.lattice->nx * d.lattice->ny;
  }
  if (scene.has_grains()) {
    d.has_grains = true;
    const auto& grains = scene.grains();
    const GrainFacts facts = grain_facts(loaded);
    d.smallest_radius = facts.smallest_radius;
    d.grain_sizes_exact = !grains.has_sample();
    // The engines' own rules (grain_service/engine/*_time_step.h), on the
    // same inputs as the run.
    d.box2d = grains.engine() == "box2d";
    if (d.box2d) {
      d.grain_rule_step =
          grain::box2d::run_step(facts.mean_radius, scene_gravity(scene), facts.column_height);
    } else {
      const auto& c = grains.contact();
      const double grain_mass =
          grains.material().density() * M_PI * d.smallest_radius * d.smallest_radius;
      d.dem_critical_dt =
          grain::dem::critical_time_step({.k_n = c.k_n(),
                                          .k_t = c.k_t(),
                                          .alpha = c.alpha(),
                                          .mu_r = c.mu_r(),
                                          .epsd_rolling = c.rolling_model() == scene::Contact::EPSD,
                                          .lightest_mass = grain_mass,
                                          .discs = facts.count});
      d.dem_dt_fraction = grains.dem().has_max_dt_fraction()
                              ? grains.dem().max_dt_fraction()
                              : kGuardThresholds.dem_dt_fraction_default;
      d.grain_rule_step = grain::dem::run_step(d.dem_critical_dt, d.dem_dt_fraction);
    }
    const int fixed_substeps = scene.has_coupling() ? scene.coupling().substeps() : 0;
    if (lbm) {
      const double fluid_dt = d.lattice->dt;
      // The sub-step count, in floating point before an int holds it.
      const double substeps = fixed_substeps > 0      ? fixed_substeps
                              : d.grain_rule_step > 0 ? std::ceil(fluid_dt / d.grain_rule_step)
                                                      : 1.0;
      refuse_step_count(loaded, static_cast<double>(d.fluid_steps) * substeps, fluid_dt / substeps);
      d.dem_substeps = grain::substep_count(fluid_dt, d.grain_rule_step, fixed_substeps);
      d.dem_dt = fluid_dt / d.dem_substeps;
      const double dx = d.lattice->dx;
      d.hydraulic_radius_factor = scene.coupling().has_hydraulic_radius_factor()
                                      ? scene.coupling().hydraulic_radius_factor()
                                      : fluid::default_hydraulic_radius_factor(
                                            d.smallest_radius, dx, has_several_grains(loaded));
      d.fluid_gap_cells = fluid::fluid_gap_cells(d.smallest_radius, d.hydraulic_radius_factor, dx);
    } else {
      // The grain service's frames: dem_substeps sub-steps each.
      d.dem_substeps = fixed_substeps > 0 ? fixed_substeps : grain::kDryFrameSubsteps;
      const double frame = d.grain_rule_step * d.dem_substeps;
      d.dem_dt = frame / d.dem_substeps;
      // In floating point before any integer holds it: a long run or a tiny
      // step would wrap the count to a negative number.
      const double frames = std::max(1.0, std::round(d.end_seconds / frame));
      refuse_step_count(loaded, frames * d.dem_substeps, d.dem_dt);
      d.dem_steps = static_cast<int64_t>(frames) * d.dem_substeps;
    }
  }
  return d;
}

GuardReport run_stability_guard(const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  const auto& t = kGuardThresholds;
  GuardReport report;
  const DerivedParameters d = derive_parameters(loaded);
  auto warn = [&](const std::string& field, const std::string& text) {
    report.warnings.push_back(loaded.locate(field) + ": " + field + ": warning: " + text);
  };
  auto refuse = [&](const std::string& field, const std::string& text) {
    report.errors.push_back(loaded.locate(field) + ": " + field + ": " + text);
  };

  // Outputs past the end are skipped, so that a shortened run (--set
  // run.end.T=...) needs no other edit; say so.
  auto warn_after_end = [&](const char* list, const auto& times) {
    for (int i = 0; i < times.size(); ++i) {
      if (to_seconds(times.Get(i), scene) > d.end_seconds * (1 + 1e-12)) {
        warn(std::string("outputs.") + list + "[" + std::to_string(i) + "]",
             "lies after the end of the run and will not be written");
      }
    }
  };
  warn_after_end("profiles", scene.outputs().profiles());
  warn_after_end("snapshots", scene.outputs().snapshots());

  if (d.lattice) {
    const auto& u = *d.lattice;
    const auto& collision = scene.fluid().collision();
    const bool subgrid = collision.smagorinsky();
    const bool bgk = collision.op() == scene::BGK;
    const double margin = u.tau - 0.5;
    const double margin_error = subgrid ? t.subgrid_tau_margin_error
                                : bgk   ? t.bgk_tau_margin_error
                                        : t.trt_tau_margin_error;
    const double margin_warning = subgrid ? t.subgrid_tau_margin_warning
                                  : bgk   ? t.bgk_tau_margin_warning
                                          : t.trt_tau_margin_warning;
    const std::string op = std::string(bgk ? "BGK" : "TRT") + (subgrid ? "+Smagorinsky" : "");
    const std::string tau_text =
        fmt("tau = %.6g", u.tau) + " (tau - 1/2 = " + fmt("%.3g", margin) + ") for " + op;
    // Acoustic scaling: tau - 1/2 = 3 nu Ma c_s / (U dx) grows in proportion
    // to the Mach number and to the cells per reference length.
    const double mach_limit = subgrid && bgk ? t.bgk_subgrid_mach_error : t.mach_error;
    auto margin_alternatives = [&](double wanted) {
      const double scale = margin > 0 ? wanted / margin : HUGE_VAL;
      const double cells = scene.fluid().resolution().cells_per_reference();
      std::string text =
          " Fix: switch on fluid.collision.smagorinsky with op TRT (stable to Mach " +
          fmt("%.2g", t.mach_error) + " in the maps)";
      if (std::isfinite(scale) && u.mach * scale <= mach_limit)
        text += fmt(", or raise fluid.resolution.mach to %.3g", u.mach * scale);
      if (std::isfinite(scale))
        text += fmt(", or refine to fluid.resolution.cells_per_reference >= %.0f",
                    std::ceil(cells * scale));
      text += fmt(", or raise fluid.kinematic_viscosity to %.3g m^2/s",
                  scene.fluid().kinematic_viscosity() * scale);
      if (!bgk && !subgrid)
        text += fmt(" (BGK needs only tau - 1/2 > %.3g)", t.bgk_tau_margin_error);
      return text + " (docs/stability.md).";
    };
    if (margin <= margin_error) {
      refuse("fluid.kinematic_viscosity",
             tau_text + " is below the stable margin " + fmt("%.3g", margin_error) +
                 " of the stability maps." +
                 (subgrid ? std::string(" Fix: the molecular tau must exceed 1/2: raise "
                                        "fluid.kinematic_viscosity or fluid.resolution.mach.")
                          : margin_alternatives(2.0 * margin_error)));
    } else if (margin < margin_warning) {
      warn("fluid.kinematic_viscosity",
           tau_text + " is close to 1/2 (margin " + fmt("%.3g", margin_warning) +
               "); expect noise." +
               (subgrid ? std::string(" Raise the Mach number or the viscosity if it shows.")
                        : margin_alternatives(margin_warning)));
    }
    if (u.mach > mach_limit) {
      refuse("fluid.resolution.mach",
             fmt("peak Mach %.3g", u.mach) + " exceeds " + fmt("%.2g", mach_limit) + " for " + op +
                 ", beyond which the stability maps blow up. Fix: lower fluid.resolution.mach to " +
                 fmt("%.2g", std::min(mach_limit, t.mach_warning)) +
                 (subgrid && bgk ? fmt(", or use op TRT (stable to Mach %.2g)", t.mach_error)
                                 : std::string()) +
                 ".");
    } else if (u.mach > t.mach_warning) {
      warn("fluid.resolution.mach", fmt("peak Mach %.3g", u.mach) + " exceeds " +
                                        fmt("%.2g", t.mach_warning) +
                                        "; compressibility errors grow as Ma^2.");
    }
    // The Smagorinsky constant the maps were made with holds to their finest
    // lattice only: finer, the run blows up late (the dam break at 120 cells
    // per h0 at T = 2.1, Mach 0.65), where a larger constant holds.
    const double cells_per_h0 = scene.fluid().h0() / u.dx;
    const double smagorinsky_constant = collision.has_smagorinsky_constant()
                                            ? collision.smagorinsky_constant()
                                            : t.default_smagorinsky_constant;
    if (subgrid && cells_per_h0 > t.smagorinsky_mapped_cells_per_h0 * (1 + 1e-12) &&
        smagorinsky_constant < t.fine_lattice_smagorinsky_constant) {
      refuse("fluid.collision.smagorinsky_constant",
             fmt("the Smagorinsky constant %.3g", smagorinsky_constant) +
                 fmt(" at %.4g cells per h0", cells_per_h0) + " is beyond the stability maps (" +
                 fmt("stable to %.0f cells per h0", t.smagorinsky_mapped_cells_per_h0) +
                 "); finer lattices went unstable late in the run. Fix: set "
                 "fluid.collision.smagorinsky_constant to " +
                 fmt("%.2g", t.fine_lattice_smagorinsky_constant) +
                 fmt(", or use fluid.resolution.cells_per_reference <= %.0f",
                     std::floor(scene.fluid().resolution().cells_per_reference() *
                                t.smagorinsky_mapped_cells_per_h0 / cells_per_h0 * (1 + 1e-12))) +
                 " (docs/stability.md).");
    }
    // The time step trusts the expected peak speed. Water above h0 falls
    // faster than 2 sqrt(g h0), and an inlet may be faster than the peak
    // speed: the run then exceeds its Mach number, which only the runtime
    // detector (Mach 0.5) catches.
    if (!scene.fluid().resolution().has_peak_velocity()) {
      double top = 0;
      for (const auto& box : scene.fluid().water()) top = std::max(top, box.y1());
      const double h0 = scene.fluid().h0();
      if (top > (1.0 + t.water_above_h0_warning) * h0) {
        warn("fluid.h0",
             fmt("the water reaches %.4g m", top) + fmt(", above h0 = %.4g m", h0) +
                 ": its front can run faster than the expected peak speed 2 sqrt(g h0), " +
                 fmt("up to Mach %.2g", u.mach * std::sqrt(top / h0)) +
                 ". Fix: set fluid.h0 to the water depth or fluid.resolution.peak_velocity.");
      }
    }
    if (scene.domain().left().kind() == scene::VELOCITY_INLET &&
        std::fabs(scene.domain().left().velocity()) > u.peak_velocity) {
      warn("domain.left.velocity",
           fmt("the inlet velocity %.4g m/s", std::fabs(scene.domain().left().velocity())) +
               fmt(" exceeds the expected peak speed %.4g m/s", u.peak_velocity) +
               fmt(" (Mach %.2g at the inlet)",
                   u.mach * std::fabs(scene.domain().left().velocity()) / u.peak_velocity) +
               ". Fix: set fluid.resolution.peak_velocity.");
    }
    if (u.hydrostatic_variation > t.hydrostatic_error) {
      refuse("fluid.resolution.mach",
             fmt("hydrostatic density variation %.3g%%", 100 * u.hydrostatic_variation) +
                 " over h0 exceeds " + fmt("%.2g%%", 100 * t.hydrostatic_error) +
                 ". Fix: lower fluid.resolution.mach (the variation scales as Ma^2).");
    } else if (u.hydrostatic_variation > t.hydrostatic_warning) {
      warn("fluid.resolution.mach",
           fmt("hydrostatic density variation %.3g%%", 100 * u.hydrostatic_variation) +
               " over h0 exceeds " + fmt("%.2g%%", 100 * t.hydrostatic_warning));
    }
    if (u.nx < t.min_cells_per_side || u.ny < t.min_cells_per_side) {
      refuse("fluid.resolution.cells_per_reference",
             "the lattice " + std::to_string(u.nx) + " x " + std::to_string(u.ny) +
                 " cells is too coarse. Fix: raise fluid.resolution.cells_per_reference.");
    }
    if (d.memory_bytes > t.memory_error_bytes) {
      refuse("fluid.resolution.cells_per_reference",
             fmt("the lattice needs about %.3g GiB", d.memory_bytes / (1024.0 * 1024 * 1024)) +
                 ". Fix: lower fluid.resolution.cells_per_reference.");
    }
  }
  if (d.has_grains) {
    if (d.box2d) {
      // Box2D has no critical step; a step above its own rule (too few fixed
      // sub-steps) lets grains move further per sub-step than the adapter plans.
      if (d.dem_dt > d.grain_rule_step * (1 + 1e-12)) {
        warn("coupling.substeps",
             fmt("the Box2D step %.3g s", d.dem_dt) +
                 fmt(" is above the adapter's %.3g s", d.grain_rule_step) +
                 " (a tenth of the mean radius at the column's free-fall speed). Fix: raise "
                 "coupling.substeps or set it to 0 (automatic).");
      }
    } else if (d.dem_dt_fraction > t.dem_dt_fraction_error) {
      refuse("grains.dem.max_dt_fraction",
             fmt("a DEM step of %.3g of the critical step", d.dem_dt_fraction) +
                 fmt(" is allowed, above %.2g", t.dem_dt_fraction_error) +
                 ", beyond which the DEM stability map blows up (resting contacts gain energy). "
                 "Fix: set grains.dem.max_dt_fraction to " +
                 fmt("%.2g", t.dem_dt_fraction_default) + " (the default) or at most " +
                 fmt("%.2g.", t.dem_dt_fraction_error));
    } else if (d.dem_dt > t.dem_dt_fraction_warning * d.dem_critical_dt * (1 + 1e-12)) {
      warn("grains.dem.max_dt_fraction",
           fmt("the DEM step is %.3g of the critical step", d.dem_dt / d.dem_critical_dt) +
               fmt("; above %.2g the restitution error of the map exceeds 10%%",
                   t.dem_dt_fraction_warning));
    }
    if (!d.box2d && !grain::dem::step_allowed(d.dem_dt, d.dem_critical_dt, d.dem_dt_fraction)) {
      refuse("coupling.substeps", fmt("the DEM step %.3g s", d.dem_dt) +
                                      fmt(" is %.3g", d.dem_dt / d.dem_critical_dt) +
                                      " of the critical step " + fmt("%.3g s", d.dem_critical_dt) +
                                      fmt(", above the allowed fraction %.3g", d.dem_dt_fraction) +
                                      ". Fix: raise coupling.substeps or set it to 0 (automatic).");
    }
    // One grain has no neighbour to close a pore with.
    if (d.lattice && d.fluid_gap_cells + 1e-9 < t.min_fluid_gap_cells &&
        scene.coupling().has_hydraulic_radius_factor() && has_several_grains(loaded)) {
      refuse("coupling.hydraulic_radius_factor",
             fmt("kappa = %.3g leaves ", d.hydraulic_radius_factor) +
                 fmt("%.2g fluid cells", d.fluid_gap_cells) +
                 " between the smallest touching grains; at least " +
                 fmt("%.0f", t.min_fluid_gap_cells) +
                 " are needed so that the pore water percolates. Fix: lower kappa or refine.");
    }
    if (d.lattice && scene.coupling().force() == scene::HOLD && scene.has_fluid()) {
      const double ratio = scene.grains().material().density() / scene.fluid().density();
      const double radius_cells = d.hydraulic_radius_factor * d.smallest_radius / d.lattice->dx;
      const bool light = ratio < t.hold_density_ratio_error * (1 - 1e-12);
      const bool small = ratio < t.hold_small_disc_density_ratio_error &&
                         radius_cells < t.hold_hydraulic_radius_cells_error;
      if (light || small) {
        refuse(
            "coupling.force",
            fmt("HOLD with a density ratio rho_s/rho_f = %.3g", ratio) +
                fmt(" and %.2g cells of hydraulic radius", radius_cells) +
                fmt(": the coupled stability map blows up below a ratio of %.2g",
                    t.hold_small_disc_density_ratio_error) +
                fmt(" under %.2g cells of hydraulic radius", t.hold_hydraulic_radius_cells_error) +
                fmt(", and one-off runs below %.2g at up to 6 cells", t.hold_density_ratio_error) +
                ". Fix: coupling.force AVERAGE_TWO_STEPS (stable at every mapped point)"
                " (docs/stability.md).");
      }
    }
    if (d.lattice && d.hydraulic_radius_factor < 0.5) {
      refuse("fluid.resolution.cells_per_reference",
             fmt("the grains are resolved too coarsely: kappa would be %.3g",
                 d.hydraulic_radius_factor) +
                 " to keep 2 fluid cells between touching grains. Fix: refine the lattice.");
    }
  }
  return report;
}

}  // namespace cosim
