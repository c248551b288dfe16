#include "studies/common/sampling_block.h"

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "granular/common/status_macros.h"

namespace granular {

absl::StatusOr<SamplingBlockSpec> ParseSamplingBlock(const std::string& text,
                                                     const std::string& flag) {
  const std::vector<std::string> parts = absl::StrSplit(text, '/');
  SamplingBlockSpec spec;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &spec.block) ||
      !absl::SimpleAtoi(parts[1], &spec.block_count) || spec.block_count < 1 || spec.block < 1 ||
      spec.block > spec.block_count) {
    return absl::InvalidArgumentError(absl::StrCat(
        flag, " = '", text, "': must be k/n with whole numbers 1 <= k <= n (block k of n)"));
  }
  return spec;
}

absl::StatusOr<RunRecord> SamplingBlock(RunRecord record, const proto::Study& study,
                                        const SamplingBlockSpec& spec) {
  if (spec.block_count == 1) return record;
  ASSIGN_OR_RETURN(const double sample_start, SamplingStartTime(study, record));
  const double half_step = 0.5 * record.info.time_step;
  const int64_t first_sample = record.frames.FirstAtOrAfter(sample_start - half_step);
  const int64_t sample_count = record.frames.size() - first_sample;
  if (sample_count < spec.block_count) {
    return absl::InvalidArgumentError(absl::StrCat(
        "sampling block ", spec.block, "/", spec.block_count, ": the window holds ", sample_count,
        " frames from t = ", sample_start, " s, fewer than ", spec.block_count, " blocks"));
  }
  const int64_t begin = first_sample + sample_count * (spec.block - 1) / spec.block_count;
  const int64_t end = first_sample + sample_count * spec.block / spec.block_count;

  auto whole = std::make_shared<const FrameStore>(std::move(record.frames));
  std::vector<FrameStamp> stamps(whole->stamps().begin() + begin, whole->stamps().begin() + end);
  const double first_time = stamps.front().time, last_time = stamps.back().time;
  record.frames = FrameStore::FromLoader(
      std::move(stamps), [whole, begin](int64_t index) { return whole->Read(begin + index); });

  TimeSeries inside;
  inside.names = record.time_series.names;
  for (size_t k = 0; k < record.time_series.times.size(); ++k) {
    const double t = record.time_series.times[k];
    if (t >= first_time - half_step && t <= last_time + half_step) {
      inside.times.push_back(t);
      inside.samples.push_back(record.time_series.samples[k]);
    }
  }
  record.time_series = std::move(inside);
  return record;
}

}  // namespace granular
