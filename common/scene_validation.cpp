#include "scene_validation.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <unordered_map>

#include "endpoint_form.h"
#include "grain_file.h"
#include "input_limits.h"
#include "lammps_damping.h"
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

// An interval must be longer than zero: a zero interval would write an
// output (a ParaView frame, a probe row) every step without saying so.
enum class TimeKind { kInstant, kInterval };

void check_time(Problems& problems, const scene::Scene& scene, const std::string& field,
                const scene::Time& time, bool required, TimeKind kind = TimeKind::kInstant) {
  if (!time.has_t() && !time.has_seconds()) {
    if (required) problems.add(field, "a time is required: give T (= t*sqrt(g/h0)) or seconds");
    return;
  }
  if (time.has_t() && !(scene.has_fluid() && scene.fluid().h0() > 0 && scene_gravity(scene) > 0)) {
    problems.add(field, "T = t*sqrt(g/h0) needs fluid.h0 and gravity; give seconds instead");
  }
  const double value = time.has_t() ? time.t() : time.seconds();
  if (kind == TimeKind::kInterval && !(value > 0)) {
    problems.add(field, "an interval must be longer than zero, got " + Problems::format(value) +
                            " (one shorter than the time step gives an output every step)");
  } else if (!(value >= 0) || !std::isfinite(value)) {
    problems.add(field, "must be zero or positive, got " + Problems::format(value));
  }
  if (to_seconds(time, scene) > limits::kRunSeconds) {
    problems.add(field, Problems::format(to_seconds(time, scene)) + " s is longer than the " +
                            Problems::format(limits::kRunSeconds) + " s this product accepts");
  }
}

// Well-formed UTF-8: no stray continuation bytes, no overlong forms, no
// surrogates, nothing above U+10FFFF. Names end up in JSON and file names.
bool valid_utf8(const std::string& text) {
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    int extra = 0;
    uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1;
      code = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2;
      code = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3;
      code = c & 0x07;
    } else {
      return false;
    }
    if (i + static_cast<size_t>(extra) >= n) return false;
    for (int k = 1; k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<size_t>(k)]);
      if ((next & 0xC0) != 0x80) return false;
      code = (code << 6) | (next & 0x3F);
    }
    const uint32_t smallest[] = {0, 0x80, 0x800, 0x10000};
    if (code < smallest[extra] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) {
      return false;
    }
    i += static_cast<size_t>(extra) + 1;
  }
  return true;
}

// What every field of the schema must satisfy, whatever it means: numbers
// finite, enum values among those the schema defines (a number given for an
// enum is otherwise kept as it is), strings well-formed and bounded, lists
// bounded. Field-specific rules come after, on a scene that passed these.
void check_every_field(Problems& problems, const google::protobuf::Message& message,
                       const std::string& prefix) {
  namespace pb = google::protobuf;
  const pb::Reflection* reflection = message.GetReflection();
  std::vector<const pb::FieldDescriptor*> fields;
  reflection->ListFields(message, &fields);
  for (const pb::FieldDescriptor* field : fields) {
    const std::string name = prefix.empty() ? field->name() : prefix + "." + field->name();
    const int count = field->is_repeated() ? reflection->FieldSize(message, field) : 1;
    if (count > limits::kRepeatedEntries) {
      problems.add(name, "has " + std::to_string(count) + " entries, more than the " +
                             std::to_string(limits::kRepeatedEntries) + " this product accepts");
      continue;
    }
    for (int i = 0; i < count; ++i) {
      const std::string path = field->is_repeated() ? name + "[" + std::to_string(i) + "]" : name;
      const bool repeated = field->is_repeated();
      switch (field->cpp_type()) {
        case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        case pb::FieldDescriptor::CPPTYPE_FLOAT: {
          const double v = field->cpp_type() == pb::FieldDescriptor::CPPTYPE_DOUBLE
                               ? (repeated ? reflection->GetRepeatedDouble(message, field, i)
                                           : reflection->GetDouble(message, field))
                               : (repeated ? reflection->GetRepeatedFloat(message, field, i)
                                           : reflection->GetFloat(message, field));
          if (!std::isfinite(v))
            problems.add(path, "must be a finite number, got " + Problems::format(v));
          break;
        }
        case pb::FieldDescriptor::CPPTYPE_ENUM: {
          const int v = repeated ? reflection->GetRepeatedEnumValue(message, field, i)
                                 : reflection->GetEnumValue(message, field);
          if (field->enum_type()->FindValueByNumber(v) == nullptr) {
            problems.add(path, "value " + std::to_string(v) + " is not defined; give one of " +
                                   allowed_enum_names(field->enum_type()));
          }
          break;
        }
        case pb::FieldDescriptor::CPPTYPE_STRING: {
          std::string scratch;
          const std::string& v =
              repeated ? reflection->GetRepeatedStringReference(message, field, i, &scratch)
                       : reflection->GetStringReference(message, field, &scratch);
          if (v.size() > limits::kStringBytes) {
            problems.add(path, "is " + std::to_string(v.size()) + " bytes long, more than " +
                                   std::to_string(limits::kStringBytes));
          } else if (!valid_utf8(v)) {
            problems.add(path, "is not valid UTF-8 text");
          } else if (v.find('\0') != std::string::npos) {
            problems.add(path, "holds a NUL character");
          }
          break;
        }
        case pb::FieldDescriptor::CPPTYPE_MESSAGE:
          check_every_field(problems,
                            repeated ? reflection->GetRepeatedMessage(message, field, i)
                                     : reflection->GetMessage(message, field),
                            path);
          break;
        default:
          break;
      }
    }
  }
}

// Names that become file names (the run folder) or CSV columns: a safe set of
// characters, so that no name is a path, an option or a control sequence.
bool is_file_name(const std::string& name) {
  if (name.empty() || name.size() > limits::kNameBytes) return false;
  if (!std::isalnum(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// At most `bytes` bytes of text for a message, cut at a character boundary.
std::string shorten(const std::string& text, size_t bytes) {
  if (text.size() <= bytes) return text;
  size_t cut = bytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

bool is_column_name(const std::string& name) {
  if (name.empty() || name.size() > limits::kNameBytes) return false;
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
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
    } else if (fluid.shallow_water_cells() > limits::kShallowWaterCells) {
      problems.add("fluid.shallow_water_cells",
                   std::to_string(fluid.shallow_water_cells()) + " cells is more than the " +
                       std::to_string(limits::kShallowWaterCells) + " this product accepts");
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
  // The time step follows from the expected peak speed, by default
  // 2 sqrt(g h0): without gravity it would be infinite.
  if (!res.has_peak_velocity() && !(scene_gravity(scene) > 0)) {
    problems.add("domain.gravity",
                 "water without gravity has no expected peak speed to size the time step on; "
                 "give domain.gravity > 0 or fluid.resolution.peak_velocity");
  }
  // The lattice size, in floating point before any integer holds it.
  const double reference_length = res.has_reference_length() ? res.reference_length() : fluid.h0();
  const double dx = reference_length / res.cells_per_reference();
  if (dx > 0 && std::isfinite(dx)) {
    const double nx = domain.length() / dx, ny = domain.height() / dx;
    if (!(nx <= limits::kCellsPerSide && ny <= limits::kCellsPerSide &&
          nx * ny <= limits::kCells)) {
      problems.add("fluid.resolution.cells_per_reference",
                   "the lattice would be " + Problems::format(nx) + " x " + Problems::format(ny) +
                       " cells, beyond what any machine can hold (at most " +
                       Problems::format(limits::kCellsPerSide) + " a side and " +
                       Problems::format(limits::kCells) + " in all)");
    }
  }
}

void check_grains(Problems& problems, const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  const auto& grains = scene.grains();
  const auto& domain = scene.domain();
  if (grains.engine() != "dem" && grains.engine() != "box2d" && grains.engine() != "lammps") {
    problems.add("grains.engine",
                 "unknown engine '" + grains.engine() + "' (choose dem, box2d or lammps)");
  }
  problems.require_positive("grains.material.density", grains.material().density(), "kg/m^3");
  const auto& contact = grains.contact();
  problems.require_positive("grains.contact.k_n", contact.k_n(), "N/m per m");
  if (!(contact.alpha() >= 0 && contact.alpha() < 1)) {
    problems.add("grains.contact.alpha",
                 "damping ratio must lie in [0, 1), got " + Problems::format(contact.alpha()));
  } else if (grains.engine() == "lammps" && !grain::lammps::alpha_mappable(contact.alpha())) {
    problems.add("grains.contact.alpha",
                 "the lammps engine maps a damping ratio of 0 or in [" +
                     Problems::format(grain::lammps::min_mappable_alpha()) + ", " +
                     Problems::format(grain::lammps::max_mappable_alpha()) +
                     "] (tsuji damping), got " + Problems::format(contact.alpha()));
  }
  problems.require_non_negative("grains.contact.beta", contact.beta());
  if (grains.engine() == "lammps" && contact.beta() > 0 && contact.alpha() == 0) {
    problems.add("grains.contact.beta",
                 "the lammps engine scales the tangential dashpot with the normal one, so beta > 0 "
                 "needs alpha > 0");
  }
  problems.require_non_negative("grains.contact.mu", contact.mu());
  problems.require_non_negative("grains.contact.k_t", contact.k_t());
  problems.require_non_negative("grains.contact.mu_wall", contact.mu_wall());
  // Rolling resistance and the rough bed.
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
    if (s.count() > limits::kGrains) {
      problems.add("grains.sample.count", std::to_string(s.count()) + " grains is more than the " +
                                              std::to_string(limits::kGrains) +
                                              " this product accepts");
    }
    // Derived from the column's size: its area over the smallest grain's.
    if (s.count() <= 0 && s.d_min() > 0 && s.column_width() > 0 && s.column_height() > 0) {
      const double most =
          s.column_width() * s.column_height() / (0.25 * M_PI * s.d_min() * s.d_min());
      if (!(most <= static_cast<double>(limits::kGrains))) {
        problems.add("grains.sample.d_min",
                     "the column would hold up to " + Problems::format(most) +
                         " grains of d_min, more than the " + std::to_string(limits::kGrains) +
                         " this product accepts");
      }
    }
    if (grains.has_gate_x() && s.x0() < grains.gate_x() &&
        grains.gate_x() < s.x0() + s.column_width()) {
      problems.add("grains.gate_x", "the gate at x = " + Problems::format(grains.gate_x()) +
                                        " m cuts through the column [" + Problems::format(s.x0()) +
                                        ", " + Problems::format(s.x0() + s.column_width()) + "] m");
    }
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
      // The same allowance between grains as against the walls, with margin:
      // the shipped samples overlap by at most 1.4% of the smaller radius.
      constexpr double kOverlapTolerance = 0.05;
      const auto overlap = deepest_overlap(records);
      if (overlap && overlap->relative_depth > kOverlapTolerance) {
        problems.add("grains.grain_file",
                     path + ": grains " + std::to_string(overlap->id_a) + " and " +
                         std::to_string(overlap->id_b) + " overlap by " +
                         Problems::format(100 * overlap->relative_depth) +
                         "% of the smaller radius (at most " +
                         Problems::format(100 * kOverlapTolerance) + "% is a contact)");
      }
      if (grains.has_gate_x()) {
        for (const auto& g : records) {
          if (std::abs(g.x - grains.gate_x()) < (1 - kOverlapTolerance) * g.r) {
            problems.add("grains.gate_x", "the gate at x = " + Problems::format(grains.gate_x()) +
                                              " m cuts through grain " + std::to_string(g.id) +
                                              " of " + path);
            break;
          }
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
  check_time(problems, scene, "outputs.probe_interval", outputs.probe_interval(), false,
             TimeKind::kInterval);
  check_time(problems, scene, "outputs.field_interval", outputs.field_interval(), false,
             TimeKind::kInterval);
  for (int i = 0; i < outputs.profiles_size(); ++i) {
    const std::string field = "outputs.profiles[" + std::to_string(i) + "]";
    check_time(problems, scene, field, outputs.profiles(i), true);
  }
  for (int i = 0; i < outputs.snapshots_size(); ++i) {
    const std::string field = "outputs.snapshots[" + std::to_string(i) + "]";
    check_time(problems, scene, field, outputs.snapshots(i), true);
  }
  std::set<std::string> names;
  for (int i = 0; i < outputs.probes_size(); ++i) {
    const auto& probe = outputs.probes(i);
    const std::string field = "outputs.probes[" + std::to_string(i) + "]";
    if (!is_column_name(probe.name())) {
      const std::string shown = shorten(probe.name(), 40);
      problems.add(field + ".name", "'" + shown +
                                        "' is not a valid column name (a letter, then letters, "
                                        "digits and _, at most " +
                                        std::to_string(limits::kNameBytes) + " characters)");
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
  if (!scene.monitoring().endpoint().empty()) {
    const std::string problem = endpoint_form_problem(scene.monitoring().endpoint(), 65535, true);
    if (!problem.empty()) problems.add("monitoring.endpoint", problem);
  }
}

[[noreturn]] void throw_problems(const Problems& problems) {
  std::string message = problems.list().front();
  for (size_t i = 1; i < problems.list().size(); ++i) message += "\n" + problems.list()[i];
  throw BadInput(message);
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
  check_every_field(problems, scene, "");
  if (!problems.list().empty()) throw_problems(problems);
  if (scene.name().empty()) {
    problems.add("name", "every scene needs a name");
  } else if (!is_file_name(scene.name())) {
    problems.add("name", "'" + shorten(scene.name(), 40) +
                             "' cannot name a run folder: use letters, digits, _, - and . "
                             "(starting with a letter or digit), at most " +
                             std::to_string(limits::kNameBytes) + " characters");
  }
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
  if (!problems.list().empty()) throw_problems(problems);
  // The step count, in floating point before any integer holds it.
  if (scene.has_fluid() && scene.fluid().model() != scene::SHALLOW_WATER) {
    const double steps = to_seconds(scene.run().end(), scene) / derive_lattice_units(scene).dt;
    if (!(steps <= limits::kSteps)) {
      problems.add("run.end", "the run would take " + Problems::format(steps) +
                                  " fluid steps, more than the " +
                                  Problems::format(limits::kSteps) + " this product accepts");
      throw_problems(problems);
    }
  }
}

}  // namespace cosim
