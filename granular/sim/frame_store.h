// frame_store.h -- a run's frames in the order they were recorded, held where the run can
// afford them.
//
// A paper-scale drum (529,272 spheres) records ~25 GB of frames: more than a workstation's
// memory, and more than a checkpoint can rewrite every interval. So a FrameStore keeps the
// frames in one of three places:
//   - memory (the default; small runs and tests);
//   - a spool file, appended as the run goes: memory holds one frame, and a checkpoint records
//     only where the spool ends (a restart cuts the spool back there, so frames written after
//     the checkpoint by a killed run are dropped and written again, bit-identical);
//   - a loader that reads frame i on demand (a finished HDF5 run file, for re-analysis).
// Analyses visit frames one at a time (ForEachFrom) and choose them by stamp (step, time),
// which is always in memory. Frames read back are the bytes written: the store never changes
// a result.
#ifndef GRANULAR_SIM_FRAME_STORE_H_
#define GRANULAR_SIM_FRAME_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"
#include "granular/sim/checkpoint.h"

namespace granular {

class FrameStore {
 public:
  using Loader = std::function<absl::StatusOr<Snapshot>(int64_t index)>;
  using Visitor = std::function<absl::Status(const Snapshot& frame)>;

  // Empty, in memory.
  FrameStore();
  // Empty, spooled to `path` (created, or truncated if it exists). With `anonymous` the file
  // is unlinked at once: it lives while the store does and nothing is left behind by a crash.
  static absl::StatusOr<FrameStore> CreateSpool(const std::string& path, bool anonymous);
  // The frames a checkpoint recorded (PutCheckpoint) of the spool at `path`; the spool is cut
  // back to them. DataLoss when the spool is missing or shorter than the checkpoint says.
  static absl::StatusOr<FrameStore> ResumeSpool(ByteReader& checkpoint, const std::string& path);
  // Frames read on demand: `stamps[i]` says what loader(i) yields.
  static FrameStore FromLoader(std::vector<FrameStamp> stamps, Loader loader);

  FrameStore(FrameStore&&) noexcept;
  FrameStore& operator=(FrameStore&&) noexcept;
  FrameStore(const FrameStore&) = delete;
  FrameStore& operator=(const FrameStore&) = delete;
  ~FrameStore();

  // Not for a loader's store.
  absl::Status Append(Snapshot frame);

  int64_t size() const { return static_cast<int64_t>(stamps_.size()); }
  bool empty() const { return stamps_.empty(); }
  const std::vector<FrameStamp>& stamps() const { return stamps_; }
  // Where the frames are, for messages: "memory", the spool's path, or "loader".
  std::string where() const;

  // Frame i (0 <= i < size()), a copy.
  absl::StatusOr<Snapshot> Read(int64_t index) const;
  // The last frame; FailedPrecondition when there is none.
  absl::StatusOr<Snapshot> ReadLast() const;
  // Calls `visit` on frames first .. size()-1 in order, each loaded once (in memory, not
  // copied); stops at and returns the first error.
  absl::Status ForEachFrom(int64_t first, const Visitor& visit) const;
  // The index of the first frame whose time is at least `time_s`, or size() if none is.
  int64_t FirstAtOrAfter(double time_s) const;

  // The spool's end, made durable (flushed and synced) so a checkpoint never points past
  // what is on disk. FailedPrecondition for a store that is not a spool.
  absl::Status PutCheckpoint(ByteWriter& out) const;

 private:
  struct Spool;

  std::vector<FrameStamp> stamps_;
  std::vector<Snapshot> in_memory_;      // memory mode
  std::unique_ptr<Spool> spool_;         // spool mode
  Loader loader_;                        // loader mode
};

}  // namespace granular

#endif  // GRANULAR_SIM_FRAME_STORE_H_
