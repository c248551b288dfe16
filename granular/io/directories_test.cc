#include "granular/io/directories.h"

#include <sys/stat.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "gtest/gtest.h"

namespace granular {
namespace {

bool IsDirectory(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

TEST(DirectoriesTest, CreatesNestedFoldersAndAcceptsExistingOnes) {
  const std::string root = std::string(std::getenv("TEST_TMPDIR")) + "/a/b//c/";
  ASSERT_TRUE(MakeDirectories(root).ok());
  EXPECT_TRUE(IsDirectory(root));
  EXPECT_TRUE(MakeDirectories(root).ok());  // again: nothing to do, no error
}

TEST(DirectoriesTest, AFileInTheWayIsUnavailableAndNamed) {
  const std::string file = std::string(std::getenv("TEST_TMPDIR")) + "/plain";
  std::ofstream(file) << "x";
  const absl::Status status = MakeDirectories(file + "/inside");
  EXPECT_EQ(status.code(), absl::StatusCode::kUnavailable);
  EXPECT_NE(status.message().find("/plain/"), std::string::npos) << status;
  EXPECT_FALSE(IsDirectory(file + "/inside"));
}

}  // namespace
}  // namespace granular
