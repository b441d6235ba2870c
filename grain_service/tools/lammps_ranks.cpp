// grain_lammps_ranks SCENE SECONDS OUT.csv: runs a grain scene with the
// LAMMPS engine (grains.engine overridden to "lammps") for SECONDS after the
// gate's release on as many MPI ranks as mpirun gives it, and writes the
// final body states (id, x, y, vx, vy, omega) to OUT.csv; rank 0 alone
// writes. Used to compare 1 and 2 ranks (tests/cli/lammps_ranks.sh).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "grain_scene.h"
#include "lammps_ranks.h"
#include "scene_loader.h"

int main(int argc, char** argv) {
  using namespace cosim;
  if (grain::lammps::start_ranks() != 0) return grain::lammps::follow_rank0();
  if (argc != 4) {
    std::fprintf(stderr, "usage: grain_lammps_ranks SCENE SECONDS OUT.csv\n");
    return 2;
  }
  try {
    const LoadedScene loaded = load_scene(argv[1], {"grains.engine=lammps"});
    grain::GrainSetup setup = grain::build_grain_setup(loaded.scene, loaded.directory);
    grain::release_gate(setup);
    const double seconds = std::atof(argv[2]);
    const double interval = 0.01;
    const int substeps = setup.substeps_for(interval);
    for (double t = 0; t < seconds - 1e-12; t += interval)
      setup.engine->advance(interval, substeps);
    const grain::BodyStates s = setup.engine->states();
    FILE* out = std::fopen(argv[3], "w");
    if (out == nullptr) {
      std::fprintf(stderr, "error: cannot write %s\n", argv[3]);
      return 2;
    }
    std::fprintf(out, "id,x,y,vx,vy,omega\n");
    for (std::size_t i = 0; i < s.size(); ++i) {
      std::fprintf(out, "%d,%.17g,%.17g,%.17g,%.17g,%.17g\n", s.id[i], s.x[i], s.y[i], s.vx[i],
                   s.vy[i], s.omega[i]);
    }
    std::fclose(out);
    std::printf("%zu grains, %d ranks, %d sub-steps per 0.01 s\n", s.size(),
                grain::lammps::world_size(), substeps);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 3;
  }
  return 0;
}
