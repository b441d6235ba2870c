// summary.json: what ran (scene, digest, overrides, lattice), how it ended,
// the schedule, the time split per participant, mass conservation and each
// participant's closing facts.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cosim.pb.h"
#include "io/json.h"
#include "scene_loader.h"

namespace cosim {

struct ParticipantRecord {
  double compute_seconds = 0;  // as the participant reports
  double total_seconds = 0;    // computing + messaging + waiting
  wire::Diagnostics diagnostics;
  std::vector<std::pair<std::string, std::string>> facts;  // from its Finish reply
};

struct RunRecord {
  std::string status;         // "completed", "failed" or "interrupted"
  std::string failure;        // the reason, when failed
  double reference_time = 1;  // s
  double dt = 0;              // s, the coupling step
  int64_t steps_planned = 0;
  int64_t steps = 0;  // done
  double wall_seconds = 0;
  std::optional<ParticipantRecord> fluid;  // absent in dry scenes
  std::optional<ParticipantRecord> grain;  // absent in grain-free scenes
  std::vector<std::string> command_line;   // the orchestrator's, argv[0] first
  std::string started_utc;                 // ISO 8601
};

// Now, UTC, as 2026-12-20T05:30:00Z.
std::string utc_now_iso8601();

// A closing fact's text as JSON: a number if it reads as one in full (an
// integer if it has no '.', 'e' or "inf"/"nan"), true/false as booleans,
// anything else as a string.
void set_fact(io::JsonObject& object, const std::string& key, const std::string& value);

// Writes <output_folder>/summary.json; a write error goes to stderr (the run's
// outcome does not change).
void write_run_summary(const std::string& output_folder, const LoadedScene& loaded,
                       const RunRecord& record);

}  // namespace cosim
