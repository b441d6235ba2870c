// The product's version (one source: project(... VERSION ...) in the top
// CMakeLists.txt) and the git commit it was built from ("unknown" outside a
// git checkout, with "-dirty" when tracked files had changes).
#pragma once

#include <string>

namespace cosim {

const char* product_version();
const char* build_commit();

// "cosim 0.1.0 (commit 1234abcd...)": what every program's --version prints.
inline std::string version_line() {
  return std::string("cosim ") + product_version() + " (commit " + build_commit() + ")";
}

}  // namespace cosim
