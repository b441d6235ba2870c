// write_file_atomic: content lands whole, no temporary file is left behind,
// and a failing write reports the path and leaves nothing.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_file.h"

namespace fs = std::filesystem;
using cosim::io::write_file_atomic;

namespace {

fs::path fresh_folder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("cosim_io_atomic_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t files_in(const fs::path& folder) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(folder)) ++n;
  return n;
}

}  // namespace

TEST(AtomicFile, WritesContentAndLeavesNoTemporary) {
  const fs::path folder = fresh_folder("writes");
  const fs::path path = folder / "out.txt";
  std::string content = "first line\n";
  content.push_back('\0');  // binary-safe
  content += "after a NUL byte";
  std::string error;
  ASSERT_TRUE(write_file_atomic(path.string(), content, &error)) << error;
  EXPECT_EQ(read_all(path), content);
  EXPECT_EQ(files_in(folder), 1u);
  fs::remove_all(folder);
}

TEST(AtomicFile, ReplacesAnExistingLongerFileWhole) {
  const fs::path folder = fresh_folder("replaces");
  const fs::path path = folder / "out.txt";
  ASSERT_TRUE(write_file_atomic(path.string(), std::string(10000, 'x')));
  ASSERT_TRUE(write_file_atomic(path.string(), "short"));
  EXPECT_EQ(read_all(path), "short");
  EXPECT_EQ(files_in(folder), 1u);
  fs::remove_all(folder);
}

TEST(AtomicFile, EmptyContentMakesAnEmptyFile) {
  const fs::path folder = fresh_folder("empty");
  const fs::path path = folder / "empty.txt";
  ASSERT_TRUE(write_file_atomic(path.string(), ""));
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(fs::file_size(path), 0u);
  fs::remove_all(folder);
}

TEST(AtomicFile, FailureIsReportedWithThePathAndLeavesNothing) {
  const fs::path folder = fresh_folder("fails");
  const fs::path path = folder / "no_such_folder" / "out.txt";
  std::string error;
  EXPECT_FALSE(write_file_atomic(path.string(), "data", &error));
  EXPECT_NE(error.find("no_such_folder"), std::string::npos) << error;
  EXPECT_EQ(files_in(folder), 0u);
  EXPECT_FALSE(write_file_atomic("", "data", &error));
  fs::remove_all(folder);
}

TEST(AtomicFile, RenameOntoAFolderFailsAndCleansUp) {
  const fs::path folder = fresh_folder("rename");
  const fs::path target = folder / "a_folder";
  fs::create_directories(target / "child");  // a non-empty folder cannot be replaced by a file
  std::string error;
  EXPECT_FALSE(write_file_atomic(target.string(), "data", &error));
  EXPECT_NE(error.find("rename"), std::string::npos) << error;
  EXPECT_EQ(files_in(folder), 1u);  // only a_folder: the temporary is gone
  fs::remove_all(folder);
}

TEST(AtomicFile, TemporaryNamesAreUniqueAndBesideTheTarget) {
  const std::string a = cosim::io::temporary_path_for("/some/dir/file.vti");
  const std::string b = cosim::io::temporary_path_for("/some/dir/file.vti");
  EXPECT_NE(a, b);
  EXPECT_EQ(fs::path(a).parent_path(), fs::path("/some/dir"));
}
