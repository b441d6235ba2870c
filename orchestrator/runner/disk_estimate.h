// What a run will write to disk, estimated before it starts (cosim check
// prints it; check and run refuse a run that needs more than the output
// folder's free space). The size of a compressed frame depends on how much
// of the lattice holds liquid: the estimate takes the scene's initial water,
// with per-cell sizes measured on the default scene (docs/outputs.md, "Disk
// use").
#pragma once

#include <cstdint>
#include <string>

#include "byte_units.h"
#include "scene_loader.h"

namespace cosim {

struct DiskEstimate {
  int64_t field_frames = 0;
  int64_t checkpoints = 0;       // written
  int64_t checkpoints_kept = 0;  // left at the end (the newest kKeptCheckpoints)
  int64_t snapshots = 0;
  double fields_bytes = 0;       // fluid .vti frames
  double grains_bytes = 0;       // grain .vtp frames and grains.csv
  double checkpoint_bytes = 0;   // one checkpoint
  double checkpoints_bytes = 0;  // checkpoints/ at the end
  double snapshots_bytes = 0;    // snapshots/*.png
  double tables_bytes = 0;       // probes.csv, profiles, summary.json, .pvd
  // What the finished run leaves.
  double total() const {
    return fields_bytes + grains_bytes + checkpoints_bytes + snapshots_bytes + tables_bytes;
  }
  // The most it holds at once: a new checkpoint is complete before the
  // oldest kept one is removed.
  double peak() const { return total() + (checkpoints > checkpoints_kept ? checkpoint_bytes : 0); }
};

DiskEstimate estimate_disk(const LoadedScene& loaded);

// Bytes free where folder is (or would be created: its nearest existing
// parent); negative when that cannot be told.
double free_bytes_at(const std::string& folder);

// The lines `cosim check` prints: one per kind of output and the total.
std::string describe_disk(const DiskEstimate& estimate, const std::string& folder,
                          double free_bytes);

// Throws BadInput with the fix when the estimate's peak exceeds the free space.
void check_free_space(const DiskEstimate& estimate, const std::string& folder, double free_bytes);

}  // namespace cosim
