// The closing "results:" line of a run: what the run folder holds, file by
// file at its top, each subfolder with its file count, and the total size, so
// that a user sees every output written without listing the folder.
#pragma once

#include <string>

#include "byte_units.h"

namespace cosim {

// E.g. "runs/dam_break/ (4.2 MB): summary.json, probes.csv, scene.pbtxt,
// fluid.pvd, fields/ (12 files), profiles/ (3 files)". Files first, then
// folders, each in name order; hidden files (the run marker) left out. An
// unreadable folder gives just its name.
std::string describe_results(const std::string& folder);

}  // namespace cosim
