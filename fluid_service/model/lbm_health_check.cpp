#include "lbm_health_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "bad_input.h"
#include "fact_format.h"
#include "stability_guard.h"

namespace cosim::fluid {

std::string instability_fix(const scene::Scene& scene, const LatticeUnits& units) {
  const auto& collision = scene.fluid().collision();
  if (collision.op() == scene::TRT && collision.smagorinsky()) {
    const double constant = collision.has_smagorinsky_constant()
                                ? collision.smagorinsky_constant()
                                : kGuardThresholds.default_smagorinsky_constant;
    const double raised =
        std::max(kGuardThresholds.fine_lattice_smagorinsky_constant, std::min(2 * constant, 1.0));
    char text[320];
    std::snprintf(text, sizeof text,
                  "Fix: raise fluid.collision.smagorinsky_constant from %.3g to %.3g (it damps "
                  "the oscillation where it grows), or lower fluid.resolution.mach from %.3g to "
                  "%.3g (see docs/stability.md)",
                  constant, constant < raised ? raised : constant, units.mach, units.mach / 2);
    return text;
  }
  return "Fix: lower fluid.resolution.mach, raise the viscosity, or use TRT with "
         "fluid.collision.smagorinsky (see docs/stability.md)";
}

void check_lbm_health(const LbmEngine& engine, const LatticeUnits& units, const std::string& fix) {
  const double max_mach = kGuardThresholds.runtime_max_mach;
  const int64_t step = engine.step_count();
  const bool tripped = !(engine.peak_speed() * std::sqrt(3.0) <= max_mach) || !engine.finite();
  if (!tripped && step % kGuardThresholds.runtime_scan_interval != 0) return;
  const LbmEngine::HealthIssue issue = engine.first_unhealthy_cell(max_mach);
  char where[160];
  std::snprintf(where, sizeof where, "the fluid became unstable at step %lld (t = %.6g s): ",
                static_cast<long long>(step), static_cast<double>(step) * units.dt);
  if (!issue.found) {
    if (engine.finite()) return;  // the peak speed is that of the collision, a moment earlier
    throw RunFailure(std::string(where) + "the mass ledger is not finite (" +
                     format_fact(engine.mass_ledger()) + ")");
  }
  char cell[160];
  std::snprintf(cell, sizeof cell, "cell (x, y) = (%d, %d) at (%.6g m, %.6g m): ", issue.x, issue.y,
                units.metres(issue.x + 0.5), units.metres(issue.y + 0.5));
  std::string what;
  if (issue.quantity == "mach") {
    what = "Mach number " + format_fact(issue.value) + " above " + format_fact(max_mach);
  } else if (std::isfinite(issue.value)) {
    what = issue.quantity + " " + format_fact(issue.value) + " (lattice units) is not positive";
  } else {
    what = issue.quantity + " is not finite (" + format_fact(issue.value) + ")";
  }
  throw RunFailure(std::string(where) + cell + what + ". " + fix);
}

}  // namespace cosim::fluid
