// The LBM model's checkpoint: its whole evolving state as bytes, restored bit
// for bit into a model built from the same scene.
#pragma once

#include <string>

#include "free_surface_lbm.h"
#include "grain_coupling.h"

namespace cosim::fluid {

// What the LBM model keeps beside the engine and the grains.
struct LbmModelProgress {
  double wall_seconds = 0;          // compute time so far (for MLUPS over the run)
  double initial_lattice_mass = 0;  // once the grains were placed
};

// The engine's state, then the progress, then the grains.
std::string save_lbm_model_state(const LbmEngine& engine, const LbmModelProgress& progress,
                                 const FluidGrainCoupling& grains);
// std::invalid_argument if the bytes are not such a state.
void restore_lbm_model_state(const std::string& bytes, LbmEngine& engine,
                             LbmModelProgress& progress, FluidGrainCoupling& grains);

}  // namespace cosim::fluid
