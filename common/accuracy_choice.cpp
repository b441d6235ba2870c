#include "accuracy_choice.h"

#include <google/protobuf/descriptor.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "grain_file.h"
#include "scene_validation.h"

namespace cosim {

namespace {

constexpr const char* kTableColumns[] = {"case",       "target", "overrides", "method",
                                         "resolution", "error",  "cpu_s"};
constexpr const char* kSweepCases[] = {"standing_wave", "wet_dam_break", "settling_grain",
                                       "spl09_collapse"};

std::string format_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

// The standing-wave scene's initial surface (fluid.surface_wave) is being
// added to the schema alongside the sweep; looked up by reflection so that
// this compiles with and without it.
bool has_surface_wave(const scene::Fluid& fluid) {
  const auto* field = fluid.GetDescriptor()->FindFieldByName("surface_wave");
  return field != nullptr && !field->is_repeated() &&
         field->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_MESSAGE &&
         fluid.GetReflection()->HasField(fluid, field);
}

bool closed_tank(const scene::Domain& domain) {
  for (const scene::Wall* wall :
       {&domain.left(), &domain.right(), &domain.bottom(), &domain.top()}) {
    const auto kind = wall->kind();
    if (kind == scene::PERIODIC || kind == scene::VELOCITY_INLET || kind == scene::PRESSURE_OUTLET)
      return false;
  }
  return true;
}

// The surface level at x of the union of the water boxes (bed at y = 0), or
// a negative number where the bed is dry.
double water_level_at(const scene::Fluid& fluid, double x) {
  double level = -1;
  for (const auto& box : fluid.water())
    if (box.x0() <= x && x <= box.x1() && box.y0() <= 0) level = std::max(level, box.y1());
  return level;
}

struct GrainCount {
  int count = 0;             // 0: a generated column, counted only when built
  double mean_diameter = 0;  // m
  std::string source;
};

GrainCount count_grains(const LoadedScene& loaded) {
  const auto& grains = loaded.scene.grains();
  GrainCount result;
  if (grains.has_sample()) {
    const auto& s = grains.sample();
    result.count = s.count();
    result.mean_diameter = 0.5 * (s.d_min() + s.d_max());
    result.source = "a generated sample";
    return result;
  }
  const std::string path = resolve_scene_path(loaded, grains.grain_file());
  const auto records = read_grain_file(path);
  result.count = static_cast<int>(records.size());
  double sum = 0;
  for (const auto& g : records) sum += 2 * g.r;
  result.mean_diameter = sum / static_cast<double>(records.size());
  result.source = grains.grain_file();
  return result;
}

// Fields `--accuracy` sets: the resolution, the storage precision, the
// collision operator, and the grain boundary scheme. The sweep's other axes
// (engine, sub-steps, coupling scheme) and its run settings (end time,
// domain) stay the scene's.
// The force treatment is taken with the boundary scheme: the sweep's settling
// rows ran with AVERAGE_TWO_STEPS, and the guard refuses HOLD at the coarse
// lattices they choose.
bool choice_field(const std::string& path) {
  return path.rfind("fluid.resolution.", 0) == 0 || path == "fluid.precision" ||
         path.rfind("fluid.collision.", 0) == 0 || path == "coupling.boundary" ||
         path == "coupling.force";
}

std::string assignment_path(const std::string& assignment) {
  return assignment.substr(0, assignment.find('='));
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// One CSV record: comma-separated, fields optionally in double quotes with
// "" for a quote (what Python's csv module writes).
std::vector<std::string> split_csv_line(const std::string& line, const std::string& where) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  if (quoted) throw BadInput(where + ": unclosed quote");
  fields.push_back(field);
  return fields;
}

double parse_number(const std::string& text, const std::string& where, const std::string& column) {
  const std::string value = trim(text);
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || !std::isfinite(v)) {
    throw BadInput(where + ": " + column + ": '" + text + "' is not a number");
  }
  return v;
}

std::string describe_row(const AccuracyRow& row) {
  std::string text = "resolution " + row.resolution + ", error " + format_percent(row.error) +
                     ", cpu " + format_number(row.cpu_s) + " s";
  if (!row.method.empty()) text = "method " + row.method + ", " + text;
  return text;
}

}  // namespace

std::string format_percent(double fraction) {
  return format_number(100 * fraction) + "%";
}

SceneClassification classify_scene(const LoadedScene& loaded) {
  const auto& scene = loaded.scene;
  SceneClassification c;
  if (!scene.has_fluid()) {
    c.kind = SceneKind::kDry;
    c.reason = "grains without water: no fluid choice to make";
    return c;
  }
  const auto& fluid = scene.fluid();
  if (fluid.model() == scene::SHALLOW_WATER) {
    c.kind = SceneKind::kShallowWater;
    c.reason =
        "the 1D shallow-water model: no lattice, precision or operator to choose "
        "(fluid.shallow_water_cells sets its resolution)";
    return c;
  }
  const auto& res = fluid.resolution();
  c.scene_reference_length = res.has_reference_length() ? res.reference_length() : fluid.h0();
  if (scene.has_grains()) {
    const GrainCount grains = count_grains(loaded);
    c.sweep_reference_length = grains.mean_diameter;
    if (grains.count == 1) {
      c.kind = SceneKind::kSettlingGrain;
      c.sweep_case = "settling_grain";
      c.sweep_reference_name = "the grain diameter";
      c.reason = "one grain in water (" + grains.source + "): the settling-grain sweep";
    } else {
      c.kind = SceneKind::kCollapse;
      c.sweep_case = "spl09_collapse";
      c.sweep_reference_name = "the mean grain diameter";
      c.reason = (grains.count > 1 ? std::to_string(grains.count) + " grains" : "a grain column") +
                 " in water (" + grains.source + "): the spl09 collapse sweep";
    }
    return c;
  }
  c.sweep_reference_length = fluid.h0();
  c.sweep_reference_name = "h0";
  if (!closed_tank(scene.domain())) {
    c.kind = SceneKind::kNotCovered;
    c.reason =
        "grain-free flow through open or periodic walls: no swept case resembles it "
        "(the sweep covers closed tanks)";
    return c;
  }
  // The water's surface along the bed, sampled at cell-width spacing of a
  // coarse grid: enough to tell one level from two and a wet bed from a dry one.
  constexpr int kSamples = 400;
  const double length = scene.domain().length();
  double lowest = HUGE_VAL, highest = -HUGE_VAL;
  bool dry_part = false;
  for (int i = 0; i < kSamples; ++i) {
    const double level = water_level_at(fluid, (i + 0.5) * length / kSamples);
    if (level <= 0) {
      dry_part = true;
      continue;
    }
    lowest = std::min(lowest, level);
    highest = std::max(highest, level);
  }
  const bool level_water = !dry_part && highest - lowest <= 1e-9 * std::max(1.0, highest);
  if (has_surface_wave(fluid)) {
    c.kind = SceneKind::kStandingWave;
    c.sweep_case = "standing_wave";
    c.reason = "grain-free, a surface wave on the water: the standing-wave sweep";
  } else if (level_water) {
    c.kind = SceneKind::kStandingWave;
    c.sweep_case = "standing_wave";
    c.reason =
        "grain-free, level water across a closed tank: the standing-wave sweep "
        "(small gravity waves on still water)";
  } else {
    c.kind = SceneKind::kDamBreak;
    c.sweep_case = "wet_dam_break";
    c.reason = dry_part ? "grain-free, water beside a dry bed (a dry-bed dam break): the "
                          "wet-bed dam-break sweep, the nearest swept case"
                        : "grain-free, water at two levels (a wet-bed dam break): the "
                          "wet-bed dam-break sweep";
  }
  return c;
}

double parse_accuracy_target(const std::string& text) {
  if (text == "1%") return 0.01;
  if (text == "3%") return 0.03;
  if (text == "10%") return 0.10;
  throw BadInput("--accuracy " + text +
                 ": choose 1%, 3% or 10% (the targets the speed/accuracy sweep reports)");
}

AccuracyTable parse_accuracy_table(const std::string& text, const std::string& path) {
  AccuracyTable table;
  table.path = path;
  std::stringstream in(text);
  std::string line;
  int line_number = 0;
  std::vector<int> column_of;  // index in the record of each kTableColumns entry
  while (std::getline(in, line)) {
    ++line_number;
    const std::string where = path + ":" + std::to_string(line_number);
    if (trim(line).empty() || line[0] == '#') continue;
    const auto fields = split_csv_line(line, where);
    if (column_of.empty()) {
      for (const char* name : kTableColumns) {
        int found = -1;
        for (size_t i = 0; i < fields.size(); ++i)
          if (trim(fields[i]) == name) found = static_cast<int>(i);
        if (found < 0) {
          throw BadInput(where + ": the header lacks the column '" + name +
                         "' (expected case,target,overrides,method,resolution,error,cpu_s)");
        }
        column_of.push_back(found);
      }
      continue;
    }
    auto field = [&](int column) -> std::string {
      const int at = column_of[static_cast<size_t>(column)];
      if (at >= static_cast<int>(fields.size())) {
        throw BadInput(where + ": " + kTableColumns[column] + ": missing (" +
                       std::to_string(fields.size()) + " columns in this row)");
      }
      return fields[static_cast<size_t>(at)];
    };
    AccuracyRow row;
    row.source = where;
    row.sweep_case = trim(field(0));
    if (std::find(std::begin(kSweepCases), std::end(kSweepCases), row.sweep_case) ==
        std::end(kSweepCases)) {
      throw BadInput(where + ": case: unknown case '" + row.sweep_case +
                     "' (known: standing_wave, wet_dam_break, settling_grain, spl09_collapse)");
    }
    row.target = parse_number(field(1), where, "target");
    bool known_target = false;
    for (const double t : kAccuracyTargets) known_target |= std::fabs(row.target - t) < 1e-9;
    if (!known_target) {
      throw BadInput(where + ": target: " + trim(field(1)) + " is not 0.01, 0.03 or 0.10");
    }
    std::stringstream overrides(field(2));
    std::string assignment;
    while (std::getline(overrides, assignment, ';')) {
      assignment = trim(assignment);
      if (assignment.empty()) continue;
      const auto equals = assignment.find('=');
      if (equals == std::string::npos || equals == 0) {
        throw BadInput(where + ": overrides: '" + assignment + "' is not path=value");
      }
      row.overrides.push_back(assignment);
    }
    row.method = trim(field(3));
    row.resolution = trim(field(4));
    row.error = parse_number(field(5), where, "error");
    row.cpu_s = parse_number(field(6), where, "cpu_s");
    if (row.error < 0) throw BadInput(where + ": error: must be zero or positive");
    if (row.error > row.target * (1 + 1e-9)) {
      throw BadInput(where + ": error: " + format_percent(row.error) +
                     " does not meet the row's target " + format_percent(row.target));
    }
    if (!(row.cpu_s >= 0)) throw BadInput(where + ": cpu_s: must be zero or positive");
    table.rows.push_back(row);
  }
  if (column_of.empty()) throw BadInput(path + ": empty: no header line");
  return table;
}

AccuracyTable read_accuracy_table(const std::string& path) {
  if (!std::filesystem::exists(path)) {
    throw BadInput("--accuracy: " + path +
                   " not found: the speed/accuracy sweep has not been run (scripts/cosim sweep, "
                   "docs/speed-accuracy.md), so there is nothing to choose from");
  }
  std::ifstream in(path);
  if (!in) throw BadInput("--accuracy: " + path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse_accuracy_table(text.str(), path);
}

std::optional<AccuracyRow> cheapest_row(const AccuracyTable& table, const std::string& sweep_case,
                                        double target) {
  std::optional<AccuracyRow> best;
  for (const auto& row : table.rows) {
    if (row.sweep_case != sweep_case || row.error > target * (1 + 1e-9)) continue;
    if (!best || row.cpu_s < best->cpu_s) best = row;
  }
  return best;
}

AccuracyChoice choose_accuracy(const LoadedScene& parsed, double target,
                               const std::string& table_path,
                               const std::vector<std::string>& user_overrides) {
  // A scene with nothing to choose, or that no case covers, needs no table.
  if (classify_scene(parsed).sweep_case.empty()) {
    AccuracyTable none;
    none.path = table_path;
    return choose_accuracy(parsed, target, none, user_overrides);
  }
  return choose_accuracy(parsed, target, read_accuracy_table(table_path), user_overrides);
}

AccuracyChoice choose_accuracy(const LoadedScene& parsed, double target, const AccuracyTable& table,
                               const std::vector<std::string>& user_overrides) {
  AccuracyChoice choice;
  choice.target = target;
  choice.table_path = table.path;
  choice.scene = classify_scene(parsed);
  const std::string where = "--accuracy " + format_percent(target) + ": " + parsed.path;
  if (choice.scene.kind == SceneKind::kNotCovered) {
    throw BadInput(where + ": " + choice.scene.reason);
  }
  if (choice.scene.sweep_case.empty()) return choice;
  const std::string& sweep_case = choice.scene.sweep_case;
  for (const double t : kAccuracyTargets)
    choice.alternatives.push_back(cheapest_row(table, sweep_case, t));
  choice.row = cheapest_row(table, sweep_case, target);
  if (!choice.row) {
    std::string best;
    for (size_t i = 0; i < std::size(kAccuracyTargets) && best.empty(); ++i) {
      if (choice.alternatives[i]) {
        best = "the best target available is " + format_percent(kAccuracyTargets[i]) + " (" +
               describe_row(*choice.alternatives[i]) + ")";
      }
    }
    if (best.empty()) best = "the table has no row for it at any target";
    throw BadInput(where + ": no configuration of the sweep (" + table.path + ") met " +
                   format_percent(target) + " on the " + sweep_case + " case; " + best);
  }
  std::vector<std::string> user_paths;
  for (const auto& assignment : user_overrides)
    user_paths.push_back(trim(assignment_path(assignment)));
  for (const auto& assignment : choice.row->overrides) {
    const std::string path = trim(assignment_path(assignment));
    if (!choice_field(path)) {
      choice.not_taken.push_back(assignment);
    } else if (std::find(user_paths.begin(), user_paths.end(), path) != user_paths.end()) {
      choice.yours.push_back(assignment);
    } else {
      choice.applied.push_back(assignment);
    }
  }
  // The sweep counts cells over its own scene's reference length; a scene
  // that counts them over another length would get a different lattice.
  const double ratio = choice.scene.scene_reference_length / choice.scene.sweep_reference_length;
  if (choice.scene.sweep_reference_length > 0 && (ratio < 0.8 || ratio > 1.25)) {
    choice.warnings.push_back(
        "warning: " + where + ": the sweep counts cells per " + choice.scene.sweep_reference_name +
        " (" + format_number(choice.scene.sweep_reference_length) +
        " m here), but this scene's fluid.resolution.reference_length is " +
        format_number(choice.scene.scene_reference_length) + " m (" + format_number(ratio) +
        " times that): the chosen fluid.resolution.cells_per_reference gives another lattice; "
        "set fluid.resolution.reference_length to " +
        format_number(choice.scene.sweep_reference_length));
  }
  return choice;
}

std::string describe_accuracy_choice(const AccuracyChoice& choice) {
  std::ostringstream out;
  out << "accuracy: target " << format_percent(choice.target) << "\n";
  out << "  scene kind: " << choice.scene.reason << "\n";
  if (!choice.row) {
    out << "  no choice to make: the scene runs as written\n";
    return out.str();
  }
  out << "  chosen: " << choice.row->sweep_case << " row " << choice.row->source << ": "
      << describe_row(*choice.row)
      << " (the cheapest configuration of the sweep within the target)\n";
  auto list = [&](const char* title, const std::vector<std::string>& items) {
    out << "  " << title << ":";
    if (items.empty()) out << " none";
    for (const auto& item : items) out << " --set " << item;
    out << "\n";
  };
  list("applied", choice.applied);
  if (!choice.yours.empty()) list("replaced by your --set", choice.yours);
  if (!choice.not_taken.empty())
    list("not taken (sweep settings outside resolution, precision, operator, boundary)",
         choice.not_taken);
  out << "  other targets:\n";
  for (size_t i = 0; i < choice.alternatives.size(); ++i) {
    const double t = kAccuracyTargets[i];
    if (std::fabs(t - choice.target) < 1e-12) continue;
    out << "    " << format_percent(t) << ": ";
    const auto& alt = choice.alternatives[i];
    if (!alt) {
      out << "none of the sweep's configurations met it\n";
      continue;
    }
    out << describe_row(*alt) << " (" << alt->source << ")\n";
  }
  return out.str();
}

}  // namespace cosim
