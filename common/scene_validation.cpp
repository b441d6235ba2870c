#include "scene_validation.h"

#include <cmath>
#include <filesystem>
#include <regex>
#include <set>

#include "grain_file.h"
#include "units.h"

namespace cosim {

namespace {

class Problems {
 public:
  explicit Problems(const LoadedScene& loaded) : loaded_(loaded) {}

  void add(const std::string& field, const std::string& reason) {
    list_.push_back(loaded_.locate(field) + ": " + field + ": " + reason);
  }
  void require_positive(const std::string& field, double value, const std::string& unit) {
    if (!(value > 0) || !std::isfinite(value)) {
      add(field, "must be positive (" + unit + "), got " + format(value));
    }
  }
  void require_non_negative(const std::string& field, double value) {
    if (!(value >= 0) || !std::isfinite(value)) {
      add(field, "must be zero or positive, got " + format(value));
    }
  }
  static std::string format(double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return buffer;
  }
  const std::vector<std::string>& list() const { return list_; }

 private:
  const LoadedScene& loaded_;
  std::vector<std::string> list_;
};

void check_time(Problems& problems, const scene::Scene& scene, const std::string& field,
                const scene::Time& time, bool required) {
  if (!time.has_t() && !time.has_seconds()) {
    if (required) problems.add(field, "a time is required: give T (= t*sqrt(g/h0)) or seconds");
    return;
  }
  if (time.has_t() && !(scene.has_fluid() && scene.fluid().h0() > 0)) {
    problems.add(field, "T = t*sqrt(g/h0) needs fluid.h0; give seconds instead");
  }
  const double value = time.has_t() ? time.t() : time.seconds();
  if (!(value >= 0) || !std::isfinite(value)) {
    problems.add(field, "must be zero or positive, got " + Problems::format(value));
  }
}

bool inside(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

void check_walls(Problems& problems, const scene::Domain& domain) {
  using scene::WallKind;
  const struct {
    const char* name;
    const scene::Wall& wall;
  } walls[] = {{"left", domain.left()},
               {"right", domain.right()},
               {"bottom", domain.bottom()},
               {"top", domain.top()}};
  for (const auto& w : walls) {
    const std::string field = std::string("domain.") + w.name + ".kind";
    if (w.wall.kind() == scene::VELOCITY_INLET && std::string(w.name) != "left") {
      problems.add(field, "a velocity inlet is supported on the left wall only");
    }
    if (w.wall.kind() == scene::PRESSURE_OUTLET && std::string(w.name) != "right") {
      problems.add(field, "a pressure outlet is supported on the right wall only");
    }
  }
  const bool left_periodic = domain.left().kind() == scene::PERIODIC;
  const bool right_periodic = domain.right().kind() == scene::PERIODIC;
  if (left_periodic != right_periodic) {
    problems.add("domain.left.kind", "PERIODIC must be set on both left and right");
  }
  const bool bottom_periodic = domain.bottom().kind() == scene::PERIODIC;
  const bool top_periodic = domain.top().kind() == scene::PERIODIC;
  if (bottom_periodic != top_periodic) {
    problems.add("domain.bottom.kind", "PERIODIC must be set on both bottom and top");
  }
  if (domain.left().kind() == scene::VELOCITY_INLET && !(std::abs(domain.left().velocity()) > 0)) {
    problems.add("domain.left.velocity", "a velocity inlet needs a non-zero velocity (m/s)");
  }
}

// The wave must stay a small, single-valued displacement of each box's top:
// a trough reaching the box's floor would cut the water in two, a crest above
// the domain would be clipped.
void check_surface_wave(Problems& problems, const scene::Scene& scene) {
  const auto& fluid = scene.fluid();
  const auto& wave = fluid.surface_wave();
  if (fluid.model() == scene::SHALLOW_WATER) {
    problems.add("fluid.surface_wave",
                 "is an LBM initial condition; the shallow-water model "
                 "starts from the water boxes only");
  }
  problems.require_positive("fluid.surface_wave.wavelength", wave.wavelength(), "m");
  if (!(wave.amplitude() >= 0)) {
    problems.add("fluid.surface_wave.amplitude",
                 "amplitude " + Problems::format(wave.amplitude()) + " m must be >= 0");
    return;
  }
  for (int i = 0; i < fluid.water_size(); ++i) {
    const auto& box = fluid.water(i);
    const double depth = box.y1() - box.y0();
    if (wave.amplitude() >= depth) {
      problems.add("fluid.surface_wave.amplitude",
                   "amplitude " + Problems::format(wave.amplitude()) +
                       " m is not below the depth " + Problems::format(depth) +
                       " m of fluid.water[" + std::to_string(i) +
                       "]: the trough would reach its floor");
    }
    if (box.y1() + wave.amplitude() > scene.domain().height() * (1 + 1e-12)) {
      problems.add("fluid.surface_wave.amplitude",
                   "crest " + Problems::format(box.y1() + wave.amplitude()) + " m of fluid.water[" +
                       std::to_string(i) + "] is above the domain height " +
                       Problems::format(scene.domain().height()) + " m");
    }
  }
}

void check_fluid(Problems& problems, const scene::Scene& scene) {
  const auto& fluid = scene.fluid();
  const auto& domain = scene.domain();
  problems.require_positive("fluid.density", fluid.density(), "kg/m^3");
  problems.require_positive("fluid.kinematic_viscosity", fluid.kinematic_viscosity(), "m^2/s");
  problems.require_positive("fluid.h0", fluid.h0(), "m");
  if (fluid.h0() > domain.height()) {
    problems.add("fluid.h0", "reference depth " + Problems::format(fluid.h0()) +
                                 " m is deeper than the domain height " +
                                 Problems::format(domain.height()) + " m");
  }
  if (fluid.water_size() == 0) problems.add("fluid.water", "at least one water box is needed");
  for (int i = 0; i < fluid.water_size(); ++i) {
    const auto& box = fluid.water(i);
    const std::string field = "fluid.water[" + std::to_string(i) + "]";
    if (!(box.x1() > box.x0()) || !(box.y1() > box.y0())) {
      problems.add(field, "needs x0 < x1 and y0 < y1");
    }
    if (box.x0() < 0 || box.x1() > domain.length() * (1 + 1e-12) || box.y0() < 0) {
      problems.add(field,
                   "lies outside the domain [0, " + Problems::format(domain.length()) + "] m");
    }
    if (box.y1() > domain.height() * (1 + 1e-12)) {
      problems.add(field + ".y1", "water " + Problems::format(box.y1()) +
                                      " m deep is deeper than the domain height " +
                                      Problems::format(domain.height()) + " m");
    }
  }
  if (fluid.has_surface_wave()) check_surface_wave(problems, scene);
  const auto& res = fluid.resolution();
  if (fluid.model() == scene::SHALLOW_WATER) {
    if (fluid.shallow_water_cells() < 2) {
      problems.add("fluid.shallow_water_cells", "the shallow-water model needs at least 2 cells");
    }
    if (scene.has_grains()) {
      problems.add("fluid.model", "the shallow-water model cannot carry grains; use LBM");
    }
    return;
  }
  problems.require_positive("fluid.resolution.cells_per_reference", res.cells_per_reference(),
                            "cells");
  if (res.has_reference_length()) {
    problems.require_positive("fluid.resolution.reference_length", res.reference_length(), "m");
  }
  if (res.has_mach() && !(res.mach() > 0 && res.mach() < 1)) {
    problems.add("fluid.resolution.mach",
                 "must lie in (0, 1), got " + Problems::format(res.mach()));
  }
  if (res.has_peak_velocity()) {
    problems.require_positive("fluid.resolution.peak_velocity", res.peak_velocity(), "m/s");
  }
  const auto& collision = fluid.collision();
  if (collision.has_trt_magic() && !(collision.trt_magic() > 0)) {
    problems.add("fluid.collision.trt_magic", "must be positive (1/4 or 3/16 are usual)");
  }
  if (collision.has_trt_max_tau_minus() && !(collision.trt_max_tau_minus() > 0.5)) {
    problems.add("fluid.collision.trt_max_tau_minus",
                 "must exceed 1/2 (1.5 damps the odd moments), got " +
                     Problems::format(collision.trt_max_tau_minus()));
  }
  if (collision.has_smagorinsky_constant() && !(collision.smagorinsky_constant() > 0)) {
    problems.add("fluid.collision.smagorinsky_constant", "must be positive (about 0.1)");
  }
}

void check_grains(Problems& problems, const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  const auto& grains = scene.grains();
  const auto& domain = scene.domain();
  if (grains.engine() != "dem" && grains.engine() != "box2d") {
    problems.add("grains.engine", "unknown engine '" + grains.engine() + "' (choose dem or box2d)");
  }
  problems.require_positive("grains.material.density", grains.material().density(), "kg/m^3");
  const auto& contact = grains.contact();
  problems.require_positive("grains.contact.k_n", contact.k_n(), "N/m per m");
  if (!(contact.alpha() >= 0 && contact.alpha() < 1)) {
    problems.add("grains.contact.alpha",
                 "damping ratio must lie in [0, 1), got " + Problems::format(contact.alpha()));
  }
  problems.require_non_negative("grains.contact.beta", contact.beta());
  problems.require_non_negative("grains.contact.mu", contact.mu());
  problems.require_non_negative("grains.contact.k_t", contact.k_t());
  problems.require_non_negative("grains.contact.mu_wall", contact.mu_wall());
  // Rolling resistance and the rough bed (issue 10).
  problems.require_non_negative("grains.contact.mu_r", contact.mu_r());
  if (contact.rolling_model() == scene::Contact::EPSD && contact.mu_r() > 0.47) {
    // Its rolling spring 2.25*k_n*mu_r^2*R^2 would then set the critical step,
    // which the stability guard computes from k_n and k_t alone.
    problems.add("grains.contact.mu_r", "the EPSD rolling model takes mu_r <= 0.47, got " +
                                            Problems::format(contact.mu_r()));
  }
  if (contact.has_rolling_damping() && !(contact.rolling_damping() >= 0)) {
    problems.add("grains.contact.rolling_damping", "must be non-negative");
  }
  if (grains.has_rough_bed()) {
    const auto& bed = grains.rough_bed();
    const double x1 = bed.has_x1() ? bed.x1() : domain.length();
    if (bed.x0() < 0 || x1 > domain.length() || !(x1 > bed.x0())) {
      problems.add("grains.rough_bed.x0", "the bed [" + Problems::format(bed.x0()) + ", " +
                                              Problems::format(x1) +
                                              "] m must be a non-empty part of the floor");
    }
  }
  if (grains.dem().has_max_dt_fraction() &&
      !(grains.dem().max_dt_fraction() > 0 && grains.dem().max_dt_fraction() <= 1)) {
    problems.add("grains.dem.max_dt_fraction", "must lie in (0, 1]");
  }
  if (grains.has_sample()) {
    const auto& s = grains.sample();
    problems.require_positive("grains.sample.d_min", s.d_min(), "m");
    problems.require_positive("grains.sample.d_max", s.d_max(), "m");
    if (s.d_min() > s.d_max()) {
      problems.add("grains.sample.d_min", "d_min " + Problems::format(s.d_min()) +
                                              " m is larger than d_max " +
                                              Problems::format(s.d_max()) + " m");
    }
    problems.require_positive("grains.sample.beta_a", s.beta_a(), "shape parameter");
    problems.require_positive("grains.sample.beta_b", s.beta_b(), "shape parameter");
    problems.require_positive("grains.sample.column_width", s.column_width(), "m");
    if (s.count() <= 0)
      problems.require_positive("grains.sample.column_height", s.column_height(), "m");
    if (s.count() < 0) problems.add("grains.sample.count", "must be zero (derived) or positive");
    if (s.x0() < 0 || s.x0() + s.column_width() > domain.length()) {
      problems.add("grains.sample.column_width", "the column [" + Problems::format(s.x0()) + ", " +
                                                     Problems::format(s.x0() + s.column_width()) +
                                                     "] m lies outside the domain");
    }
    if (s.column_height() > domain.height()) {
      problems.add("grains.sample.column_height", "the column is taller than the domain");
    }
  } else if (grains.has_grain_file()) {
    const std::string path = resolve_scene_path(loaded, grains.grain_file());
    try {
      const auto records = read_grain_file(path);
      for (const auto& g : records) {
        // A compacted sample presses on the walls: an overlap of up to 1% of
        // the radius is a contact, not a misplaced grain.
        const double inside = 0.99 * g.r;
        if (g.x - inside < 0 || g.x + inside > domain.length() || g.y - inside < 0 ||
            g.y + inside > domain.height()) {
          problems.add("grains.grain_file",
                       "grain " + std::to_string(g.id) + " at (" + Problems::format(g.x) + ", " +
                           Problems::format(g.y) + ") m lies outside the domain");
          break;
        }
      }
    } catch (const BadInput& e) {
      problems.add("grains.grain_file", e.what());
    }
  } else {
    problems.add("grains", "give either a sample to generate or a grain_file");
  }
  if (grains.has_gate_x() && !inside(grains.gate_x(), 0, domain.length())) {
    problems.add("grains.gate_x", "the gate lies outside the domain");
  }
}

void check_coupling(Problems& problems, const scene::Scene& scene) {
  const auto& coupling = scene.coupling();
  if (coupling.substeps() < 0)
    problems.add("coupling.substeps", "must be 0 (automatic) or positive");
  if (coupling.has_hydraulic_radius_factor() &&
      !(coupling.hydraulic_radius_factor() > 0 && coupling.hydraulic_radius_factor() <= 1)) {
    problems.add(
        "coupling.hydraulic_radius_factor",
        "kappa must lie in (0, 1], got " + Problems::format(coupling.hydraulic_radius_factor()));
  }
}

void check_outputs(Problems& problems, const scene::Scene& scene) {
  const auto& outputs = scene.outputs();
  check_time(problems, scene, "outputs.probe_interval", outputs.probe_interval(), false);
  check_time(problems, scene, "outputs.field_interval", outputs.field_interval(), false);
  for (int i = 0; i < outputs.profiles_size(); ++i) {
    const std::string field = "outputs.profiles[" + std::to_string(i) + "]";
    check_time(problems, scene, field, outputs.profiles(i), true);
  }
  for (int i = 0; i < outputs.snapshots_size(); ++i) {
    const std::string field = "outputs.snapshots[" + std::to_string(i) + "]";
    check_time(problems, scene, field, outputs.snapshots(i), true);
  }
  const std::regex name_pattern("[A-Za-z][A-Za-z0-9_]*");
  std::set<std::string> names;
  for (int i = 0; i < outputs.probes_size(); ++i) {
    const auto& probe = outputs.probes(i);
    const std::string field = "outputs.probes[" + std::to_string(i) + "]";
    if (!std::regex_match(probe.name(), name_pattern)) {
      problems.add(field + ".name",
                   "'" + probe.name() + "' is not a valid column name (letters, digits and _)");
    } else if (!names.insert(probe.name()).second) {
      problems.add(field + ".name", "probe name '" + probe.name() + "' is used twice");
    }
    if (probe.kind() == scene::PROBE_UNSPECIFIED) {
      problems.add(field + ".kind", "give a probe kind");
    }
    if (probe.kind() == scene::WATER_DEPTH && !inside(probe.x(), 0, scene.domain().length())) {
      problems.add(field + ".x", "probe at x = " + Problems::format(probe.x()) +
                                     " m lies outside the domain [0, " +
                                     Problems::format(scene.domain().length()) + "] m");
    }
    if (probe.reference_length() < 0) problems.add(field + ".reference_length", "must be >= 0");
  }
  if (scene.monitoring().frame_rate_hz() < 0) {
    problems.add("monitoring.frame_rate_hz", "must be zero or positive");
  }
}

}  // namespace

std::string resolve_scene_path(const LoadedScene& loaded, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p.string();
  return (std::filesystem::path(loaded.directory) / p).lexically_normal().string();
}

void validate_scene(const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  Problems problems(loaded);
  if (scene.name().empty()) problems.add("name", "every scene needs a name");
  problems.require_positive("domain.length", scene.domain().length(), "m");
  problems.require_positive("domain.height", scene.domain().height(), "m");
  if (scene.domain().has_gravity()) {
    problems.require_non_negative("domain.gravity", scene.domain().gravity());
  }
  check_walls(problems, scene.domain());
  if (!scene.has_fluid() && !scene.has_grains()) {
    problems.add("fluid", "a scene needs a fluid, grains, or both");
  }
  if (scene.has_fluid()) check_fluid(problems, scene);
  if (scene.has_grains()) check_grains(problems, loaded);
  check_coupling(problems, scene);
  check_time(problems, scene, "run.end", scene.run().end(), true);
  if (problems.list().empty() && !(to_seconds(scene.run().end(), scene) > 0)) {
    problems.add("run.end", "the run must last longer than zero");
  }
  if (scene.run().has_checkpoint_interval()) {
    check_time(problems, scene, "run.checkpoint_interval", scene.run().checkpoint_interval(), true);
    if (problems.list().empty() && !(to_seconds(scene.run().checkpoint_interval(), scene) > 0)) {
      problems.add("run.checkpoint_interval", "must be longer than zero (absent: no checkpoints)");
    }
  }
  check_outputs(problems, scene);
  if (!problems.list().empty()) {
    std::string message = problems.list().front();
    for (size_t i = 1; i < problems.list().size(); ++i) message += "\n" + problems.list()[i];
    throw BadInput(message);
  }
}

}  // namespace cosim
