// Which outputs fall on which integer step. Times in the scene (T or seconds)
// are rounded to the nearest step once, here; the run loop only compares
// integers, so output times never drift.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "scene.pb.h"

namespace cosim {

struct OutputSchedule {
  int64_t total_steps = 0;
  int64_t probe_every = 1;
  int64_t field_every = 0;                  // 0: no field frames
  std::map<int64_t, std::string> profiles;  // step -> label, e.g. "T0.88"
  std::map<int64_t, std::string> snapshots;

  bool probe_due(int64_t step) const { return step % probe_every == 0 || step == total_steps; }
  bool field_due(int64_t step) const {
    return field_every > 0 && (step % field_every == 0 || step == total_steps);
  }
  // The first step at or after `step` with any output due (total_steps at
  // the latest), for `step` in 0..total_steps.
  int64_t next_output_step(int64_t step) const;
};

// Default probe interval: about this many rows over a run.
inline constexpr int64_t kDefaultProbeRows = 500;

OutputSchedule make_output_schedule(const scene::Scene& scene, double dt);

// "T0.88" for a non-dimensional time, "t0.1s" for seconds.
std::string time_label(const scene::Time& time);

}  // namespace cosim
