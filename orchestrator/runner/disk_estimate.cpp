#include "disk_estimate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "bad_input.h"
#include "byte_units.h"
#include "checkpoint.h"
#include "grain_file.h"
#include "output_schedule.h"
#include "scene_validation.h"
#include "units.h"

namespace cosim {

namespace {

// Sizes measured on the default scene (spl09, 2637 x 494 cells, two thirds
// liquid; docs/outputs.md "Disk use"), to T = 4: a compressed frame's zlib
// streams hold 0.5, 12 and 17 bytes per liquid cell at T = 0, 0.25 and 0.5
// and about 24 from T = 1 on, when the motion has spread (the velocity and
// pressure doubles of moving water hardly compress); 21.4 over the run's 18
// frames, and base64 (io/vtk.h) writes 4 characters for every 3 bytes: 28.5.
// Next to nothing per gas cell. A checkpoint holds the whole lattice
// uncompressed: one set of 9 distributions (streamed in place), fill twice
// and mass in double, and flag bytes (133.7 MB for spl09 in double: 102.6
// bytes per cell).
constexpr double kFrameBytesPerLiquidCell = 28.5;
constexpr double kFrameBytesPerGasCell = 0.1;
constexpr double kCheckpointDistributionsPerCell = 9;
constexpr double kCheckpointBytesPerCell = 3 * 8 + 7;
// A grain in a compressed .vtp frame (29 kB for spl09's 407 at T = 0.25 with raw appended
// data, 4/3 of it in base64),
// and its row of grains.csv (some 11 numbers of up to 20 characters).
constexpr double kVtpBytesPerGrain = 100.0;
constexpr double kCsvBytesPerGrain = 200.0;
// A PNG snapshot, per pixel (flat colours compress well: 12 to 15 kB for
// spl09's 2637 x 494).
constexpr double kSnapshotBytesPerPixel = 0.02;

// Frames at steps 0, every, 2 every, ... and one at the last step when it
// falls between, as the output schedule writes them.
int64_t frames_on_steps(int64_t total_steps, int64_t every) {
  if (every <= 0 || total_steps <= 0) return 0;
  return total_steps / every + 1 + (total_steps % every != 0 ? 1 : 0);
}

int64_t frames_over(double end, double interval) {
  if (!(interval > 0) || !(end > 0)) return 0;
  const double n = end / interval;
  const auto whole = static_cast<int64_t>(std::floor(n + 1e-9));
  // Frames at 0, interval, ... and one at the end when it falls between.
  return whole + 1 + (std::fabs(n - std::round(n)) > 1e-9 ? 1 : 0);
}

bool has_time(const scene::Time& time) {
  return time.has_t() || time.has_seconds();
}

int64_t grain_count(const LoadedScene& loaded) {
  const auto& grains = loaded.scene.grains();
  if (grains.has_sample()) {
    const auto& s = grains.sample();
    if (s.count() > 0) return s.count();
    const double d = 0.5 * (s.d_min() + s.d_max());
    const double disc = std::numbers::pi * d * d / 4;
    return disc > 0 ? static_cast<int64_t>(0.85 * s.column_width() * s.column_height() / disc) : 0;
  }
  if (grains.has_grain_file()) {
    return static_cast<int64_t>(
        read_grain_file(resolve_scene_path(loaded, grains.grain_file())).size());
  }
  return 0;
}

// Share of the domain the scene's water boxes fill at the start.
double liquid_share(const scene::Scene& scene) {
  const double area = scene.domain().length() * scene.domain().height();
  if (!(area > 0)) return 1;
  double water = 0;
  for (const auto& box : scene.fluid().water()) {
    const double w = std::clamp(box.x1(), 0.0, scene.domain().length()) -
                     std::clamp(box.x0(), 0.0, scene.domain().length());
    const double h = std::clamp(box.y1(), 0.0, scene.domain().height()) -
                     std::clamp(box.y0(), 0.0, scene.domain().height());
    if (w > 0 && h > 0) water += w * h;
  }
  return std::clamp(water / area, 0.0, 1.0);
}

}  // namespace

DiskEstimate estimate_disk(const LoadedScene& loaded) {
  const scene::Scene& scene = loaded.scene;
  const auto& outputs = scene.outputs();
  DiskEstimate e;
  const double end = to_seconds(scene.run().end(), scene);
  if (has_time(outputs.field_interval())) {
    e.field_frames = frames_over(end, to_seconds(outputs.field_interval(), scene));
  }
  if (has_time(scene.run().checkpoint_interval())) {
    const double every = to_seconds(scene.run().checkpoint_interval(), scene);
    // Checkpoints after steps strictly inside the run.
    if (every > 0) e.checkpoints = std::max<int64_t>(0, frames_over(end, every) - 2);
  }
  for (const auto& time : outputs.snapshots()) e.snapshots += to_seconds(time, scene) <= end;
  const bool lbm = scene.has_fluid() && scene.fluid().model() != scene::SHALLOW_WATER;
  const int64_t grains = scene.has_grains() ? grain_count(loaded) : 0;
  if (lbm && has_time(outputs.field_interval())) {
    // The lattice's step is the run's: count the frames on its step grid,
    // where rounding the interval to whole steps can add one at the end.
    const OutputSchedule schedule = make_output_schedule(scene, derive_lattice_units(scene).dt);
    e.field_frames = frames_on_steps(schedule.total_steps, schedule.field_every);
  }

  double cells = 0, liquid = 0;
  if (lbm) {
    const LatticeUnits u = derive_lattice_units(scene);
    cells = static_cast<double>(u.nx) * static_cast<double>(u.ny);
    liquid = liquid_share(scene) * cells;
    const double real = scene.fluid().precision() == scene::FLOAT ? 4.0 : 8.0;
    e.fields_bytes = static_cast<double>(e.field_frames) *
                     (liquid * kFrameBytesPerLiquidCell + (cells - liquid) * kFrameBytesPerGasCell);
    e.checkpoint_bytes = cells * (real * kCheckpointDistributionsPerCell + kCheckpointBytesPerCell);
    const int scale = std::clamp(1600 / std::max(u.nx, 1), 1, 8);
    e.snapshots_bytes =
        static_cast<double>(e.snapshots) * cells * scale * scale * kSnapshotBytesPerPixel;
  } else if (scene.has_fluid()) {
    const double n = scene.fluid().shallow_water_cells();
    e.fields_bytes = static_cast<double>(e.field_frames) * n * 5 * 8;
    e.checkpoint_bytes = n * 3 * 8;
    e.snapshots_bytes = static_cast<double>(e.snapshots) * 1600 * 800 * kSnapshotBytesPerPixel;
  } else if (scene.has_grains()) {
    e.snapshots_bytes = static_cast<double>(e.snapshots) * 1600 * 800 * kSnapshotBytesPerPixel;
  }
  if (scene.has_grains()) {
    const double n = static_cast<double>(grains);
    e.grains_bytes =
        static_cast<double>(e.field_frames) * n * (kVtpBytesPerGrain + kCsvBytesPerGrain);
    e.checkpoint_bytes += n * 200;
  }
  e.checkpoints_kept = std::min<int64_t>(e.checkpoints, kKeptCheckpoints);
  e.checkpoints_bytes = static_cast<double>(e.checkpoints_kept) * e.checkpoint_bytes;
  // probes.csv at about 500 rows of some 20 columns, profiles, summary.
  e.tables_bytes =
      500.0 * 20 * 20 + static_cast<double>(outputs.profiles_size()) * 40 * 4000 + 64 * 1024;
  return e;
}

double free_bytes_at(const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path at = fs::absolute(folder.empty() ? fs::path(".") : fs::path(folder), ec);
  if (ec) return -1;
  while (!at.empty() && !fs::exists(at, ec)) {
    if (at == at.parent_path()) break;
    at = at.parent_path();
  }
  const fs::space_info space = fs::space(at, ec);
  if (ec) return -1;
  return static_cast<double>(space.available);
}

std::string describe_disk(const DiskEstimate& e, const std::string& folder, double free_bytes) {
  char line[256];
  std::string out;
  std::snprintf(line, sizeof line, "disk estimate for %s/: %s", folder.c_str(),
                format_bytes(e.total()).c_str());
  out += line;
  if (e.peak() > e.total()) out += " (" + format_bytes(e.peak()) + " at most while it runs)";
  if (free_bytes >= 0) out += "; " + format_bytes(free_bytes) + " free";
  out += "\n";
  // A dry scene writes no fluid frames: its frames are the grains' below.
  if (e.fields_bytes > 0) {
    std::snprintf(line, sizeof line,
                  "  fields:      %s (%lld fluid frames, zlib-compressed .vti)\n",
                  format_bytes(e.fields_bytes).c_str(), static_cast<long long>(e.field_frames));
    out += line;
  }
  if (e.grains_bytes > 0) {
    std::snprintf(line, sizeof line, "  grains:      %s (%lld frames of .vtp and grains.csv)\n",
                  format_bytes(e.grains_bytes).c_str(), static_cast<long long>(e.field_frames));
    out += line;
  }
  std::snprintf(
      line, sizeof line, "  checkpoints: %s (%lld written, the newest %lld kept, %s each)\n",
      format_bytes(e.checkpoints_bytes).c_str(), static_cast<long long>(e.checkpoints),
      static_cast<long long>(e.checkpoints_kept), format_bytes(e.checkpoint_bytes).c_str());
  out += line;
  std::snprintf(line, sizeof line, "  snapshots:   %s (%lld PNG)\n",
                format_bytes(e.snapshots_bytes).c_str(), static_cast<long long>(e.snapshots));
  out += line;
  std::snprintf(line, sizeof line, "  tables:      %s (probes, profiles, summary)\n",
                format_bytes(e.tables_bytes).c_str());
  out += line;
  return out;
}

void check_free_space(const DiskEstimate& e, const std::string& folder, double free_bytes) {
  if (free_bytes < 0 || e.peak() <= free_bytes) return;
  std::string fix = "choose an output folder on a larger disk (--out DIR)";
  if (e.fields_bytes > 0.25 * e.total()) {
    fix += ", write fewer frames (--set outputs.field_interval.T=...)";
  }
  if (e.checkpoints_bytes > 0.25 * e.total()) {
    fix += ", save fewer checkpoints (--set run.checkpoint_interval.T=...)";
  }
  fix += " or free space there";
  throw BadInput(folder + ": the run needs about " + format_bytes(e.peak()) + " of disk and " +
                 format_bytes(free_bytes) + " is free: " + fix);
}

}  // namespace cosim
