#include "output_schedule.h"

#include <algorithm>
#include <cstdio>

#include "units.h"

namespace cosim {

std::string time_label(const scene::Time& time) {
  char buffer[64];
  if (time.has_seconds()) {
    std::snprintf(buffer, sizeof buffer, "t%gs", time.seconds());
  } else {
    std::snprintf(buffer, sizeof buffer, "T%g", time.t());
  }
  return buffer;
}

OutputSchedule make_output_schedule(const scene::Scene& scene, double dt) {
  OutputSchedule s;
  const auto& outputs = scene.outputs();
  s.total_steps = std::max<int64_t>(1, to_steps(to_seconds(scene.run().end(), scene), dt));
  const bool has_probe_interval =
      outputs.probe_interval().has_t() || outputs.probe_interval().has_seconds();
  s.probe_every = has_probe_interval ? to_steps(to_seconds(outputs.probe_interval(), scene), dt)
                                     : s.total_steps / kDefaultProbeRows;
  s.probe_every = std::max<int64_t>(1, s.probe_every);
  if (outputs.field_interval().has_t() || outputs.field_interval().has_seconds()) {
    s.field_every = std::max<int64_t>(1, to_steps(to_seconds(outputs.field_interval(), scene), dt));
  }
  // Outputs past the end are not written (the guard warns about them).
  auto add_times = [&](const auto& times, std::map<int64_t, std::string>& out) {
    for (const auto& time : times) {
      const int64_t step = to_steps(to_seconds(time, scene), dt);
      if (step <= s.total_steps) out[step] = time_label(time);
    }
  };
  add_times(outputs.profiles(), s.profiles);
  add_times(outputs.snapshots(), s.snapshots);
  return s;
}

namespace {

// The first multiple of `every` at or after `step` (every > 0, step >= 0).
int64_t next_multiple(int64_t step, int64_t every) {
  return (step + every - 1) / every * every;
}

}  // namespace

int64_t OutputSchedule::next_output_step(int64_t step) const {
  int64_t next = std::min(total_steps, next_multiple(step, probe_every));
  if (field_every > 0) next = std::min(next, next_multiple(step, field_every));
  for (const auto* labels : {&profiles, &snapshots}) {
    if (auto it = labels->lower_bound(step); it != labels->end()) next = std::min(next, it->first);
  }
  return next;
}

}  // namespace cosim
