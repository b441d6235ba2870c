// FluidServiceCore's handlers on raw request bytes (service_fuzz.h), for a
// small coupled scene: three discs in a 24 x 24 cell tank.
#include <memory>

#include "fluid_service_core.h"
#include "service_fuzz.h"

namespace {

const cosim::LoadedScene& fuzz_scene() {
  static const cosim::LoadedScene loaded =
      cosim::load_scene(COSIM_SOURCE_DIR "/tests/fuzz/fuzz_coupled.pbtxt", {});
  return loaded;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using cosim::wire::Request;
  // Step 0 with the grain, steps with outputs, a checkpoint and a restore.
  Request bodies = cosim::fuzz::step(0);
  auto* map = bodies.mutable_step()->mutable_bodies();
  const double x[] = {0.002, 0.0031, 0.0025}, y[] = {0.0005, 0.0005, 0.003};
  for (int k = 0; k < 3; ++k) {
    map->add_id(k);
    map->add_x(x[k]);
    map->add_y(y[k]);
    map->add_angle(0);
    map->add_vx(0);
    map->add_vy(k == 2 ? -0.01 : 0.0);
    map->add_omega(0);
    map->add_radius(0.0005);
  }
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
                                     {heartbeat, cosim::fuzz::hello_for(fuzz_scene(), "lbm")}});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& loaded = fuzz_scene();
  static const cosim::wire::Request hello = cosim::fuzz::hello_for(loaded, "lbm");
  return cosim::fuzz::run_requests(
      [&](const std::string& folder) {
        return std::make_unique<cosim::FluidServiceCore>(loaded, folder);
      },
      "fluid", hello, data, size);
}
