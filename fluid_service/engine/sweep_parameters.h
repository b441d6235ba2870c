// An engine config's checks and the sweep's parameters derived from it: one
// rule for the single-process engine and the decomposed one
// (decomposition/decomposed_lbm.h).
#pragma once

#include "free_surface_lbm.h"
#include "stream_collide.h"

namespace cosim::fluid {

// The config itself; std::invalid_argument for one the engine cannot run.
const LbmConfig& validated(const LbmConfig& config);
SweepParameters sweep_parameters(const LbmConfig& config);

}  // namespace cosim::fluid
