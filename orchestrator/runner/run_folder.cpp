#include "run_folder.h"

#include <filesystem>

#include "bad_input.h"
#include "io/atomic_file.h"

namespace cosim {

namespace fs = std::filesystem;

std::string default_run_folder(const std::string& scene_name) {
  return "runs/" + scene_name;
}

void prepare_run_folder(const std::string& folder) {
  std::error_code ec;
  if (fs::exists(folder, ec)) {
    if (!fs::is_directory(folder, ec)) throw BadInput(folder + ": exists and is not a folder");
    const bool empty = fs::is_empty(folder, ec);
    if (!empty && !fs::exists(fs::path(folder) / kRunMarker, ec)) {
      throw BadInput(folder +
                     ": folder exists and does not hold an earlier run; refusing to "
                     "write into it (choose another --out)");
    }
    fs::remove_all(folder, ec);
    if (ec) throw BadInput(folder + ": cannot clear the earlier run: " + ec.message());
  }
  fs::create_directories(folder, ec);
  if (ec) throw BadInput(folder + ": cannot create the run folder: " + ec.message());
  std::string error;
  if (!io::write_file_atomic((fs::path(folder) / kRunMarker).string(), "cosim run folder\n",
                             &error)) {
    throw BadInput(error);
  }
}

}  // namespace cosim
