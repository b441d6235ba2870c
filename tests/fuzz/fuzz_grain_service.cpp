// GrainServiceCore's handlers on raw request bytes (service_fuzz.h), for a
// dry box of three discs behind a gate, with the custom DEM.
#include <memory>

#include "grain_service_core.h"
#include "service_fuzz.h"

namespace {

const cosim::LoadedScene& fuzz_scene() {
  static const cosim::LoadedScene loaded =
      cosim::load_scene(COSIM_SOURCE_DIR "/tests/fuzz/fuzz_dry.pbtxt", {});
  return loaded;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using cosim::wire::Request;
  Request loaded_step = cosim::fuzz::step(1);
  auto* loads = loaded_step.mutable_step()->mutable_loads();
  for (int k = 0; k < 3; ++k) {
    loads->add_id(k);
    loads->add_fx(0.001 * k);
    loads->add_fy(-0.002);
    loads->add_torque(0);
  }
  loaded_step.mutable_step()->set_release_gate(true);
  loaded_step.mutable_step()->mutable_outputs()->set_fields(true);
  loaded_step.mutable_step()->mutable_outputs()->set_probes(true);
  Request checkpoint;
  checkpoint.mutable_checkpoint()->set_step(1);
  Request restore;
  restore.mutable_restore()->set_step(1);
  Request finish;
  finish.mutable_finish()->set_step(1);
  cosim::fuzz::write_seeds_if_asked(
      {{cosim::fuzz::step(0), loaded_step, checkpoint, finish},
       {restore, cosim::fuzz::step(0), cosim::fuzz::step(1), cosim::fuzz::step(2)},
       {cosim::fuzz::hello_for(fuzz_scene(), "dem")}});
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto& loaded = fuzz_scene();
  static const cosim::wire::Request hello = cosim::fuzz::hello_for(loaded, "dem");
  return cosim::fuzz::run_requests(
      [&](const std::string& folder) {
        return std::make_unique<cosim::GrainServiceCore>(loaded, folder);
      },
      "grain", hello, data, size);
}
