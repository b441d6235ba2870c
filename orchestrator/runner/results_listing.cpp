#include "results_listing.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <system_error>
#include <vector>

namespace fs = std::filesystem;

namespace cosim {

std::string describe_results(const std::string& folder) {
  std::error_code ec;
  std::vector<std::string> files;
  std::vector<std::pair<std::string, uintmax_t>> folders;
  uintmax_t total = 0;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // the run marker, temporaries
    if (it->is_directory(ec)) {
      uintmax_t count = 0;
      for (fs::recursive_directory_iterator sub(it->path(), ec), sub_end; !ec && sub != sub_end;
           sub.increment(ec)) {
        if (sub->is_regular_file(ec)) {
          ++count;
          total += sub->file_size(ec);
        }
      }
      folders.emplace_back(name, count);
    } else if (it->is_regular_file(ec)) {
      files.push_back(name);
      total += it->file_size(ec);
    }
  }
  std::sort(files.begin(), files.end());
  std::sort(folders.begin(), folders.end());
  std::string text = folder + "/ (" + format_bytes(static_cast<double>(total)) + ")";
  std::string sep = ": ";
  for (const auto& name : files) {
    text += sep + name;
    sep = ", ";
  }
  for (const auto& [name, count] : folders) {
    text += sep + name + "/ (" + std::to_string(count) + (count == 1 ? " file)" : " files)");
    sep = ", ";
  }
  return text;
}

}  // namespace cosim
