// SamplingBlock cuts the sampling window, and only it, into consecutive parts: every sampled
// frame lands in exactly one block, in order, with the time-series samples of its span.
#include "studies/common/sampling_block.h"

#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

// Stages "fill" from 0 and "sample" from 0.25 s; a frame every 0.1 s from 0 to 1.0 s (so the
// window holds the 8 frames 0.3 .. 1.0 s), a time-series sample every 0.05 s.
struct Fixture {
  proto::Study study;
  RunRecord record;
};

Fixture MakeFixture() {
  Fixture f;
  f.study.add_stages()->set_name("fill");
  f.study.add_stages()->set_name("sample");
  f.record.info.time_step = 1e-3;
  f.record.stage_start_times_s = {0.0, 0.25};
  for (int i = 0; i <= 10; ++i) {
    Snapshot frame;
    frame.step = 100 * i;
    frame.time = 0.1 * i;
    frame.particles.ids = {static_cast<int64_t>(i)};  // which frame was read back
    EXPECT_TRUE(f.record.frames.Append(std::move(frame)).ok());
  }
  f.record.time_series.names = {"kinetic_energy_j"};
  for (int i = 0; i <= 20; ++i) {
    f.record.time_series.times.push_back(0.05 * i);
    f.record.time_series.samples.push_back({static_cast<double>(i)});
  }
  return f;
}

std::vector<int64_t> FrameIds(const RunRecord& record) {
  std::vector<int64_t> ids;
  EXPECT_TRUE(record.frames
                  .ForEachFrom(0,
                               [&](const Snapshot& frame) {
                                 ids.push_back(frame.particles.ids.at(0));
                                 return absl::OkStatus();
                               })
                  .ok());
  return ids;
}

TEST(SamplingBlockTest, BlocksPartitionTheWindowInOrder) {
  // 8 frames in thirds: block k holds frames [3 + floor(8 (k-1) / 3), 3 + floor(8 k / 3)).
  const std::vector<std::vector<int64_t>> expected = {{3, 4}, {5, 6, 7}, {8, 9, 10}};
  std::vector<int64_t> all;
  for (int k = 1; k <= 3; ++k) {
    Fixture f = MakeFixture();
    absl::StatusOr<RunRecord> block = SamplingBlock(std::move(f.record), f.study, {k, 3});
    ASSERT_TRUE(block.ok()) << block.status();
    const std::vector<int64_t> ids = FrameIds(*block);
    EXPECT_EQ(ids, expected[k - 1]);
    all.insert(all.end(), ids.begin(), ids.end());
    EXPECT_EQ(block->frames.size(), static_cast<int64_t>(ids.size()));
    // The time series spans the block's frames and no more.
    ASSERT_FALSE(block->time_series.times.empty());
    EXPECT_NEAR(block->time_series.times.front(), 0.1 * ids.front(), 1e-12);
    EXPECT_NEAR(block->time_series.times.back(), 0.1 * ids.back(), 1e-12);
    EXPECT_EQ(block->time_series.names, std::vector<std::string>{"kinetic_energy_j"});
    EXPECT_EQ(block->stage_start_times_s, (std::vector<double>{0.0, 0.25}));
  }
  EXPECT_EQ(all, (std::vector<int64_t>{3, 4, 5, 6, 7, 8, 9, 10}));
}

TEST(SamplingBlockTest, OneBlockIsTheWholeRecord) {
  Fixture f = MakeFixture();
  absl::StatusOr<RunRecord> block = SamplingBlock(std::move(f.record), f.study, {1, 1});
  ASSERT_TRUE(block.ok()) << block.status();
  EXPECT_EQ(block->frames.size(), 11);
  EXPECT_EQ(block->time_series.times.size(), 21u);
}

TEST(SamplingBlockTest, MoreBlocksThanFramesIsRefused) {
  Fixture f = MakeFixture();
  const absl::StatusOr<RunRecord> block = SamplingBlock(std::move(f.record), f.study, {1, 9});
  ASSERT_FALSE(block.ok());
  EXPECT_NE(block.status().message().find("holds 8 frames"), std::string::npos)
      << block.status();
}

TEST(SamplingBlockTest, ParsesKOfN) {
  const absl::StatusOr<SamplingBlockSpec> spec = ParseSamplingBlock("2/4", "--sampling_block");
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_EQ(spec->block, 2);
  EXPECT_EQ(spec->block_count, 4);
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/0", "1/2/3", ""}) {
    const absl::StatusOr<SamplingBlockSpec> refused = ParseSamplingBlock(bad, "--sampling_block");
    ASSERT_FALSE(refused.ok()) << bad;
    EXPECT_NE(refused.status().message().find("--sampling_block = '"), std::string::npos);
  }
}

}  // namespace
}  // namespace granular
