// FluidServiceCore's handlers on raw request bytes (service_fuzz.h), for a
// coarse coupled scene: one disc settling in a small tank.
#include <memory>

#include "fluid_service_core.h"
#include "service_fuzz.h"

namespace {

const cosim::LoadedScene& fuzz_scene() {
  static const cosim::LoadedScene loaded =
      cosim::load_scene(COSIM_SOURCE_DIR "/scenes/settling/settling_grain.pbtxt",
                        {"fluid.resolution.cells_per_reference=4", "run.end.seconds=0.01"});
  return loaded;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using cosim::wire::Request;
  const auto& loaded = fuzz_scene();
  // Step 0 with the grain, steps with outputs, a checkpoint and a restore.
  Request bodies = cosim::fuzz::step(0);
  auto* map = bodies.mutable_step()->mutable_bodies();
  map->add_id(1);
  map->add_x(loaded.scene.domain().length() / 2);
  map->add_y(loaded.scene.domain().height() / 2);
  map->add_angle(0);
  map->add_vx(0);
  map->add_vy(-0.01);
  map->add_omega(0);
  map->add_radius(0.001);
  Request moved = bodies;
  moved.mutable_step()->set_step(1);
  auto* outputs = moved.mutable_step()->mutable_outputs();
  outputs->set_probes(true);
  outputs->set_monitor_field_stride(2);
  outputs->set_profile_label("a");
  Request checkpoint;
  checkpoint.mutable_checkpoint()->set_step(1);
  Request restore;
  restore.mutable_restore()->set_step(1);
  Request finish;
  finish.mutable_finish()->set_step(1);
  Request heartbeat;
  heartbeat.mutable_heartbeat()->set_sequence(3);
  cosim::fuzz::write_seeds_if_asked({{bodies, moved, checkpoint, finish},
                                     {restore, cosim::fuzz::step(0), cosim::fuzz::step(1)},
                                     {heartbeat, cosim::fuzz::hello_for(loaded, "lbm")}});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& loaded = fuzz_scene();
  static const cosim::wire::Request hello = cosim::fuzz::hello_for(loaded, "lbm");
  return cosim::fuzz::run_requests(
      [&](const std::string& folder) {
        return std::make_unique<cosim::FluidServiceCore>(loaded, folder);
      },
      hello, data, size);
}
