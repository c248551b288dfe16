// sampling_block.h -- one of n equal parts of a run's sampling window, as a record an analysis
// reads in place of the whole run.
//
// A drum field's layer depths (h_f, z_2) and its I_th scatter from seed to seed by more than
// their fits' errors say. Whether that scatter is the flow's own fluctuation (which a longer
// window averages away) or the packing a seed draws (which only more seeds average) is told by
// analysing consecutive parts of one run's window: parts that scatter as much as seeds do mean
// the window is too short; parts that agree while seeds differ mean the seeds are needed.
#ifndef STUDIES_COMMON_SAMPLING_BLOCK_H_
#define STUDIES_COMMON_SAMPLING_BLOCK_H_

#include <string>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

struct SamplingBlockSpec {
  int block = 1;        // 1 .. block_count
  int block_count = 1;  // 1 is the whole window
};

// Parses "k/n" (1 <= k <= n); the error names `flag` and the value.
absl::StatusOr<SamplingBlockSpec> ParseSamplingBlock(const std::string& text,
                                                     const std::string& flag);

// The record with the frames of block k of n (the sampling frames, from SamplingStartTime on,
// cut into n runs of consecutive frames as equal as whole frames allow) and the time-series
// samples from the block's first to its last frame; everything else is `record`'s. The frames
// are read through `record`'s store as they are visited. An error when a block would hold
// fewer than one frame.
absl::StatusOr<RunRecord> SamplingBlock(RunRecord record, const proto::Study& study,
                                        const SamplingBlockSpec& spec);

}  // namespace granular

#endif  // STUDIES_COMMON_SAMPLING_BLOCK_H_
