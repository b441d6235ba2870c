// The scene loader on any text: parsing, --set overrides, validation and the
// stability guard, as `cosim check` runs them. The input is the scene text,
// then optionally a NUL byte and one override per line. Refusal is a
// BadInput; any other exception aborts (libFuzzer reports it).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scene_loader.h"
#include "scene_validation.h"
#include "stability_guard.h"

#ifndef COSIM_SOURCE_DIR
#error "COSIM_SOURCE_DIR names the repository, where relative sample files resolve"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const size_t split = input.find('\0');
  const std::string text = input.substr(0, split);
  std::vector<std::string> overrides;
  if (split != std::string::npos) {
    size_t at = split + 1;
    while (at <= input.size() && overrides.size() < 8) {
      size_t end = input.find('\n', at);
      if (end == std::string::npos) end = input.size();
      overrides.push_back(input.substr(at, end - at));
      at = end + 1;
    }
  }
  try {
    // Named inside scenes/, so that relative grain files resolve as in the
    // shipped scenes.
    const cosim::LoadedScene loaded =
        cosim::parse_scene_text(text, COSIM_SOURCE_DIR "/scenes/fuzz.pbtxt", overrides);
    cosim::validate_scene(loaded);
    (void)cosim::run_stability_guard(loaded);
  } catch (const cosim::BadInput&) {
  }
  return 0;
}
