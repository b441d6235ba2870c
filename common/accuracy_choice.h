// `--accuracy 1%|3%|10%`: the cheapest resolution, precision and collision
// operator that the speed/accuracy sweep (docs/speed-accuracy.md) found to
// meet the target on the kind of scene at hand.
//
// The sweep writes docs/figures/accuracy_choices.csv, one row per case and
// target it met:
//   case,target,overrides,method,resolution,error,cpu_s
// with `overrides` the ';'-joined `--set` assignments of the run. A choice
// becomes `--set` overrides, so validation and the stability guard still see
// the scene as it will run; the user's own --set wins over the choice.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene_loader.h"

namespace cosim {

// What a scene is, as far as the sweep's cases go.
enum class SceneKind {
  kStandingWave,   // grain-free LBM, level water in a closed tank (waving or still)
  kDamBreak,       // grain-free LBM, water at more than one level, wet or dry bed
  kSettlingGrain,  // LBM with one grain
  kCollapse,       // LBM with many grains
  kDry,            // grains only: no fluid choice to make
  kShallowWater,   // the 1D model: no lattice to choose
  kNotCovered,     // an LBM scene no swept case resembles (channels, inlets)
};

struct SceneClassification {
  SceneKind kind = SceneKind::kNotCovered;
  std::string sweep_case;  // the row's `case`; empty when there is nothing to choose
  std::string reason;      // why, in words, for `cosim check`
  // Length the sweep's resolution counts cells over for this kind (h0, or
  // the grain diameter), and the scene's own, in metres; 0 when none.
  double sweep_reference_length = 0;
  double scene_reference_length = 0;
  std::string sweep_reference_name;  // "h0", "the grain diameter", ...
};

// From the scene's content (grains, water boxes, walls, fluid model). Reads
// the grain file to count grains. Throws BadInput if it cannot be read.
SceneClassification classify_scene(const LoadedScene& loaded);

struct AccuracyRow {
  std::string sweep_case;
  double target = 0;                   // 0.01, 0.03 or 0.10
  std::vector<std::string> overrides;  // "path=value"
  std::string method;
  std::string resolution;
  double error = 0;  // relative
  double cpu_s = 0;
  std::string source;  // "file:line"
};

struct AccuracyTable {
  std::string path;
  std::vector<AccuracyRow> rows;
};

// The targets the sweep reports.
inline constexpr double kAccuracyTargets[] = {0.01, 0.03, 0.10};

// "1%", "3%" or "10%" -> 0.01, 0.03, 0.10; anything else is BadInput.
double parse_accuracy_target(const std::string& text);

// Throws BadInput naming the file (and line, for a bad row); a missing file
// means the sweep has not been run.
AccuracyTable read_accuracy_table(const std::string& path);
AccuracyTable parse_accuracy_table(const std::string& text, const std::string& path);

// The cheapest row of the case whose error meets the target; none if no row does.
std::optional<AccuracyRow> cheapest_row(const AccuracyTable& table, const std::string& sweep_case,
                                        double target);

struct AccuracyChoice {
  double target = 0;
  std::string table_path;
  SceneClassification scene;
  std::optional<AccuracyRow> row;      // absent for dry and shallow-water scenes
  std::vector<std::string> applied;    // the --set assignments taken from the row
  std::vector<std::string> yours;      // the row's settings that the user's --set replaced
  std::vector<std::string> not_taken;  // the row's other settings (engine, end time, ...)
  // Per kAccuracyTargets entry: the cheapest row meeting it, if any.
  std::vector<std::optional<AccuracyRow>> alternatives;
  std::vector<std::string> warnings;
};

// Classifies the scene (parsed with the user's overrides, not yet validated)
// and picks the row. Reads the table only when there is a choice to make.
// Throws BadInput for a target no swept configuration met (naming the best
// target available), a case the table lacks, or a bad table.
AccuracyChoice choose_accuracy(const LoadedScene& parsed, double target,
                               const std::string& table_path,
                               const std::vector<std::string>& user_overrides);
// The same against a table already read (tests).
AccuracyChoice choose_accuracy(const LoadedScene& parsed, double target, const AccuracyTable& table,
                               const std::vector<std::string>& user_overrides);

// What `cosim check --accuracy` prints: the kind, the row and why, what was
// applied, and the other targets.
std::string describe_accuracy_choice(const AccuracyChoice& choice);

// "3%" for 0.03.
std::string format_percent(double fraction);

}  // namespace cosim
