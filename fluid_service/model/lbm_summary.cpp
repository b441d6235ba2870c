#include "lbm_summary.h"

#include "fact_format.h"

namespace cosim::fluid {

std::vector<std::pair<std::string, std::string>> lbm_summary_facts(
    const LbmEngine& engine, const LatticeUnits& units, double initial_lattice_mass,
    double wall_seconds, const FluidGrainCoupling& grains) {
  const LbmConfig& c = engine.config();
  const double mass = engine.total_mass();
  const double drift =
      (mass - initial_lattice_mass - engine.boundary_inflow()) / initial_lattice_mass;
  const double mlups = wall_seconds > 0
                           ? static_cast<double>(engine.total_cell_updates()) / wall_seconds / 1e6
                           : 0.0;
  std::vector<std::pair<std::string, std::string>> facts = {
      {"model", "lbm"},
      {"nx", std::to_string(c.nx)},
      {"ny", std::to_string(c.ny)},
      {"dx", format_fact(units.dx)},
      {"dt", format_fact(units.dt)},
      {"tau", format_fact(c.tau)},
      {"operator", c.collision == CollisionKind::kBgk ? "bgk" : "trt"},
      {"trt_magic", format_fact(c.trt_magic)},
      {"trt_max_tau_minus", c.trt_max_tau_minus > 0 ? format_fact(c.trt_max_tau_minus) : "none"},
      {"smagorinsky", c.smagorinsky ? "true" : "false"},
      {"smagorinsky_constant", format_fact(c.smagorinsky_constant)},
      {"precision", engine.precision() == StoragePrecision::kFloat ? "float" : "double"},
      {"g_lattice", format_fact(c.gravity)},
      {"mach", format_fact(units.mach)},
      {"steps", std::to_string(engine.step_count())},
      {"fluid_wall_seconds", format_fact(wall_seconds)},
      {"mlups", format_fact(mlups)},
      {"mass_drift", format_fact(drift)},
      {"mass_ledger", format_fact(engine.mass_ledger())},
  };
  if (grains.placed()) {
    const GrainCoupling& coupling = grains.settings();
    facts.emplace_back("grains", std::to_string(grains.count()));
    facts.emplace_back("hydraulic_radius_factor", format_fact(coupling.hydraulic_radius_factor));
    facts.emplace_back("buoyancy_correction", coupling.buoyancy_correction ? "true" : "false");
    facts.emplace_back("grain_boundary",
                       c.grain_boundary == GrainBoundaryScheme::kInterpolatedBounceBack
                           ? "interpolated_bounce_back"
                           : "simple_bounce_back");
    facts.emplace_back("grain_force", coupling.average_two_steps ? "average_two_steps" : "hold");
    facts.emplace_back("grain_wall_mass_lattice", format_fact(engine.grain_wall_mass()));
  }
  return facts;
}

}  // namespace cosim::fluid
