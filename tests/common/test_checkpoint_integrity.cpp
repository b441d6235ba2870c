// Checkpoint files prove their integrity: every single-bit flip and every
// truncation of a service state is refused with BadInput (exit code 2) before
// any of it is used. A CRC-32 detects every single-bit error and every burst
// of up to 32 bits, so none of these cases may pass.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bad_input.h"
#include "checkpoint_file.h"

namespace fs = std::filesystem;

namespace {

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

cosim::wire::ServiceState sample_state() {
  auto state = cosim::service_state_header("fluid", "0123456789abcdef", "lbm", 42, 42);
  std::string engine(200, '\0');
  for (size_t i = 0; i < engine.size(); ++i) engine[i] = static_cast<char>(i * 37 + 11);
  state.set_engine_state(engine);
  state.set_initial_mass(3.25);
  auto* entry = state.add_series();
  entry->set_time(0.5);
  entry->set_file("fields/fluid_00000042.vti");
  return state;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("cosim_checkpoint_integrity_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

}  // namespace

TEST(CheckpointIntegrity, AnIntactStateReadsBackUnchanged) {
  const fs::path path = fresh_folder("intact") / "fluid.state";
  const auto state = sample_state();
  cosim::write_service_state(path.string(), state);
  const auto back =
      cosim::read_service_state(path.string(), "fluid", "0123456789abcdef", "lbm", 42);
  EXPECT_EQ(back.engine_state(), state.engine_state());
  EXPECT_EQ(back.initial_mass(), 3.25);
  EXPECT_NE(back.checksum(), 0u);
}

TEST(CheckpointIntegrity, EverySingleBitFlipIsRefused) {
  const fs::path folder = fresh_folder("flips");
  const fs::path good = folder / "good.state";
  cosim::write_service_state(good.string(), sample_state());
  const std::string bytes = read_bytes(good);
  const fs::path damaged = folder / "fluid.state";
  int accepted = 0, trials = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string flipped = bytes;
      flipped[i] = static_cast<char>(flipped[i] ^ (1 << bit));
      write_bytes(damaged, flipped);
      ++trials;
      try {
        cosim::read_service_state(damaged.string(), "fluid", "0123456789abcdef", "lbm", 42);
        ++accepted;
      } catch (const cosim::BadInput&) {
      }
    }
  }
  EXPECT_EQ(accepted, 0) << "of " << trials << " single-bit flips";
  EXPECT_EQ(trials, static_cast<int>(8 * bytes.size()));
}

TEST(CheckpointIntegrity, ATruncatedStateIsRefusedAndNamed) {
  const fs::path folder = fresh_folder("truncated");
  const fs::path path = folder / "fluid.state";
  cosim::write_service_state(path.string(), sample_state());
  const std::string bytes = read_bytes(path);
  for (size_t keep = 0; keep < bytes.size(); keep += 7) {
    write_bytes(path, bytes.substr(0, keep));
    try {
      cosim::read_service_state(path.string(), "fluid", "0123456789abcdef", "lbm", 42);
      ADD_FAILURE() << "a state cut to " << keep << " of " << bytes.size() << " bytes was accepted";
    } catch (const cosim::BadInput& e) {
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
}
