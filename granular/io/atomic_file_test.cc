#include "granular/io/atomic_file.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "gtest/gtest.h"

namespace granular {
namespace {

std::string Read(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

TEST(AtomicFileTest, WritesTheTextAndLeavesNoTemporary) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/table.csv";
  ASSERT_TRUE(WriteFileAtomically(path, "x\n1\n").ok());
  EXPECT_EQ(Read(path), "x\n1\n");
  ASSERT_TRUE(WriteFileAtomically(path, std::string("a\0b", 3)).ok());  // replaces, binary-safe
  EXPECT_EQ(Read(path), std::string("a\0b", 3));
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
}

TEST(AtomicFileTest, PiecesAreWrittenInOrder) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/pieces.bin";
  ASSERT_TRUE(WriteFileAtomically(path, {"head", std::string("\0", 1), "", "tail"}).ok());
  EXPECT_EQ(Read(path), std::string("head\0tail", 9));
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
}

TEST(AtomicFileTest, MissingDirectoryIsNotFoundAndWritesNothing) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/no/such/dir/t.csv";
  const absl::Status status = WriteFileAtomically(path, "x\n");
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(status.message().find("no/such/dir"), std::string::npos) << status;
}

TEST(AtomicFileTest, FailedRenameKeepsTheOldFile) {
  // The target is a non-empty directory: rename() refuses, the .tmp is removed.
  const std::string dir = std::string(std::getenv("TEST_TMPDIR")) + "/occupied";
  ASSERT_EQ(std::system(("mkdir -p " + dir + "/inside").c_str()), 0);
  EXPECT_EQ(WriteFileAtomically(dir, "x\n").code(), absl::StatusCode::kInternal);
  EXPECT_FALSE(std::ifstream(dir + ".tmp").good());
}

}  // namespace
}  // namespace granular
