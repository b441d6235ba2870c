// What a run will write to disk, estimated before it starts (cosim check
// prints it; check and run refuse a run that needs more than the output
// folder's free space). The sizes of the compressed frames and of the
// checkpoints depend on how much of the lattice holds liquid: the estimate
// takes the scene's initial water, with per-cell sizes measured on the
// default scene (docs/outputs.md).
#pragma once

#include <cstdint>
#include <string>

#include "scene_loader.h"

namespace cosim {

struct DiskEstimate {
  int64_t field_frames = 0;
  int64_t checkpoints = 0;
  int64_t snapshots = 0;
  double fields_bytes = 0;       // fluid .vti frames
  double grains_bytes = 0;       // grain .vtp frames and grains.csv
  double checkpoints_bytes = 0;  // checkpoints/
  double snapshots_bytes = 0;    // snapshots/*.png
  double tables_bytes = 0;       // probes.csv, profiles, summary.json, .pvd
  double total() const {
    return fields_bytes + grains_bytes + checkpoints_bytes + snapshots_bytes + tables_bytes;
  }
};

DiskEstimate estimate_disk(const LoadedScene& loaded);

// Bytes free where folder is (or would be created: its nearest existing
// parent); negative when that cannot be told.
double free_bytes_at(const std::string& folder);

// "1.2 GB", "35 MB", "410 kB".
std::string format_bytes(double bytes);

// The lines `cosim check` prints: one per kind of output and the total.
std::string describe_disk(const DiskEstimate& estimate, const std::string& folder,
                          double free_bytes);

// Throws BadInput with the fix when the estimate exceeds the free space.
void check_free_space(const DiskEstimate& estimate, const std::string& folder, double free_bytes);

}  // namespace cosim
