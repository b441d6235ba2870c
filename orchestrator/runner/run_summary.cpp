#include "run_summary.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "handshake.h"
#include "io/json.h"
#include "units.h"
#include "version.h"

namespace cosim {

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm parts{};
  gmtime_r(&now, &parts);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &parts);
  return text;
}

void set_fact(io::JsonObject& object, const std::string& key, const std::string& value) {
  if (value == "true" || value == "false") {
    object.set(key, value == "true");
    return;
  }
  if (!value.empty() && value.find_first_of(" \t\n") == std::string::npos) {
    const char* begin = value.c_str();
    char* end = nullptr;
    const bool integer = value.find_first_of(".eEnNiI") == std::string::npos;
    if (integer) {
      errno = 0;
      const long long n = std::strtoll(begin, &end, 10);
      if (end != begin && *end == '\0' && errno == 0) {
        object.set(key, static_cast<int64_t>(n));
        return;
      }
    }
    errno = 0;
    const double x = std::strtod(begin, &end);
    // Names such as "nan" or "infinity" are not numbers here; a finite
    // value that overflowed is not either.
    if (end != begin && *end == '\0' && errno == 0 && std::isfinite(x)) {
      object.set(key, x);
      return;
    }
  }
  object.set(key, value);
}

namespace {
std::string host_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}
}  // namespace

void write_run_summary(const std::string& output_folder, const LoadedScene& loaded,
                       const RunRecord& record) {
  const scene::Scene& scene = loaded.scene;
  const int64_t steps = record.steps;
  const double wall = record.wall_seconds;
  io::JsonObject summary;
  summary.set("scene", scene.name()).set("scene_file", loaded.path);
  summary.set("scene_digest", scene_digest(scene));
  summary.set_strings("overrides", loaded.overrides);
  auto& provenance = summary.object("provenance");
  provenance.set("version", product_version()).set("git_commit", build_commit());
  provenance.set("date", record.started_utc.empty() ? utc_now_iso8601() : record.started_utc);
  provenance.set("host", host_name());
  provenance.set_strings("command_line", record.command_line);
  summary.set("status", record.status);
  if (!record.failure.empty()) summary.set("failure", record.failure);
  if (scene.has_fluid() && scene.fluid().model() != scene::SHALLOW_WATER) {
    const LatticeUnits u = derive_lattice_units(scene);
    auto& lattice = summary.object("lattice");
    lattice.set("nx", u.nx).set("ny", u.ny).set("dx_m", u.dx).set("dt_s", u.dt);
    lattice.set("tau", u.tau).set("nu_lattice", u.nu_lattice).set("g_lattice", u.g_lattice);
    lattice.set("peak_velocity_m_per_s", u.peak_velocity).set("mach_expected", u.mach);
    lattice.set("hydrostatic_density_variation", u.hydrostatic_variation);
  }
  summary.set("reference_time_s", record.reference_time);
  summary.set("dt_s", record.dt).set("steps_planned", record.steps_planned).set("steps", steps);
  summary.set("t_end_s", static_cast<double>(steps) * record.dt);
  summary.set("T_end", static_cast<double>(steps) * record.dt / record.reference_time);
  summary.set("wall_time_s", wall);
  summary.set("steps_per_second", wall > 0 ? static_cast<double>(steps) / wall : 0.0);
  auto add_clock = [&](const char* name, const ParticipantRecord& participant) {
    auto& o = summary.object("time_split").object(name);
    o.set("compute_s", participant.compute_seconds);
    o.set("messaging_and_waiting_s", participant.total_seconds - participant.compute_seconds);
    o.set("steps_per_second", participant.total_seconds > 0
                                  ? static_cast<double>(steps) / participant.total_seconds
                                  : 0.0);
  };
  if (record.fluid) {
    add_clock("fluid", *record.fluid);
    const wire::Diagnostics& diagnostics = record.fluid->diagnostics;
    const double initial = diagnostics.initial_mass();
    auto& conservation = summary.object("conservation");
    conservation.set("initial_mass_kg_per_m", initial);
    conservation.set("final_mass_kg_per_m", diagnostics.total_mass());
    conservation.set("relative_mass_drift",
                     initial != 0 ? (diagnostics.total_mass() - initial) / initial : 0.0);
    auto& facts = summary.object("fluid");
    for (const auto& [key, value] : record.fluid->facts) set_fact(facts, key, value);
  }
  if (record.grain) {
    add_clock("grain", *record.grain);
    auto& facts = summary.object("grains");
    for (const auto& [key, value] : record.grain->facts) set_fact(facts, key, value);
  }
  std::string error;
  if (!summary.write((std::filesystem::path(output_folder) / "summary.json").string(), &error)) {
    std::fprintf(stderr, "error: %s\n", error.c_str());
  }
}

}  // namespace cosim
