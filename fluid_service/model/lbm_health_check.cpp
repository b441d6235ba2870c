#include "lbm_health_check.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "bad_input.h"
#include "fact_format.h"
#include "stability_guard.h"

namespace cosim::fluid {

void check_lbm_health(const LbmEngine& engine, const LatticeUnits& units) {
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
  throw RunFailure(std::string(where) + cell + what +
                   ". Fix: lower fluid.resolution.mach, raise the viscosity, or use TRT with "
                   "fluid.collision.smagorinsky (see docs/stability.md)");
}

}  // namespace cosim::fluid
