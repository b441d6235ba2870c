// The grain-file reader and the overlap check on any file contents: every
// input is read whole or refused with BadInput; any other exception aborts
// (libFuzzer reports it), as does any memory error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "grain_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto path = cosim::fuzz::scratch_folder() / "grains.csv";
  cosim::fuzz::write_file(path, std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const auto grains = cosim::read_grain_file(path.string());
    (void)cosim::deepest_overlap(grains);
  } catch (const cosim::BadInput&) {
  }
  return 0;
}
