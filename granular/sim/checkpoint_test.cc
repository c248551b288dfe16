// A checkpoint file gives back the config text and payload it was written with; a file that is
// missing, not a checkpoint, or cut inside its header is refused by name.
#include "granular/sim/checkpoint.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

TEST(CheckpointFileTest, RoundTrip) {
  const std::string path = TempPath("round.ckpt");
  std::vector<char> payload(100003);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<char>(i * 7919);
  ASSERT_TRUE(WriteCheckpointFile(path, "seed: 3\n", payload).ok());
  const absl::StatusOr<CheckpointFile> read = ReadCheckpointFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->config_text, "seed: 3\n");
  EXPECT_EQ(read->payload, payload);

  ASSERT_TRUE(WriteCheckpointFile(path, "", {}).ok());
  const absl::StatusOr<CheckpointFile> empty = ReadCheckpointFile(path);
  ASSERT_TRUE(empty.ok()) << empty.status();
  EXPECT_TRUE(empty->config_text.empty());
  EXPECT_TRUE(empty->payload.empty());
}

TEST(CheckpointFileTest, BadFilesAreRefusedByName) {
  EXPECT_EQ(ReadCheckpointFile(TempPath("absent.ckpt")).status().code(),
            absl::StatusCode::kNotFound);

  const std::string other = TempPath("other.ckpt");
  std::ofstream(other) << "GRNCKPT3 an older format or another file altogether";
  const absl::Status not_ours = ReadCheckpointFile(other).status();
  EXPECT_EQ(not_ours.code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(not_ours.message().find("is not a granular checkpoint"), std::string::npos)
      << not_ours.message();

  const std::string cut = TempPath("cut.ckpt");
  ASSERT_TRUE(WriteCheckpointFile(cut, std::string(1000, 'c'), std::vector<char>(10, 'p')).ok());
  for (const uintmax_t size : {12u, 8u + 8u + 999u}) {  // inside the length; inside the text
    std::filesystem::resize_file(cut, size);
    const absl::Status truncated = ReadCheckpointFile(cut).status();
    EXPECT_EQ(truncated.code(), absl::StatusCode::kDataLoss) << size;
    EXPECT_NE(truncated.message().find("is truncated"), std::string::npos) << truncated.message();
  }
}

}  // namespace
}  // namespace granular
