#include "lbm_checkpoint.h"

#include "io/state_bytes.h"

namespace cosim::fluid {

std::string save_lbm_model_state(const LbmEngine& engine, const LbmModelProgress& progress,
                                 const FluidGrainCoupling& grains) {
  io::StateWriter out;
  out.put(engine.save_state());
  out.put(progress.wall_seconds);
  out.put(progress.initial_lattice_mass);
  grains.save(out);
  return out.take();
}

void restore_lbm_model_state(const std::string& bytes, LbmEngine& engine,
                             LbmModelProgress& progress, FluidGrainCoupling& grains) {
  io::StateReader in(bytes, "LBM model restore_state");
  std::string engine_bytes;
  in.get(engine_bytes);
  in.get(progress.wall_seconds);
  in.get(progress.initial_lattice_mass);
  grains.restore(in);
  if (!in.done()) in.fail("trailing bytes in the");
  engine.restore_state(engine_bytes);
}

}  // namespace cosim::fluid
