// The run folder: where one run writes everything. A folder that holds
// something other than an earlier run is never touched.
#pragma once

#include <string>

namespace cosim {

// The folder a scene's run writes to: `out` if given, else runs/<scene name>.
std::string default_run_folder(const std::string& scene_name);

// Creates the folder, clearing it first if it holds an earlier run (it has the
// marker file). Throws BadInput if it exists and is not a run folder.
void prepare_run_folder(const std::string& folder);

inline constexpr const char* kRunMarker = ".cosim-run";

}  // namespace cosim
