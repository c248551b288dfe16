// hdf5_reader.h -- RunReader: reads a run file written by RunWriter (layout in README.md).
//
// Errors name the file and the group, dataset or attribute: NotFound for a missing file or
// object, InvalidArgument for a file that is not HDF5, OutOfRange for a frame index past the
// end, DataLoss for an object of the wrong type or shape, Internal for HDF5 failures.
//
// Not thread-safe: the serial HDF5 library must be used from one thread at a time.
//
//   ASSIGN_OR_RETURN(RunReader reader, RunReader::Open("out/run.h5"));
//   for (int i = 0; i < reader.frame_count(); ++i) {
//     ASSIGN_OR_RETURN(Snapshot snapshot, reader.ReadFrame(i));
//     ...
//   }
#ifndef GRANULAR_IO_HDF5_READER_H_
#define GRANULAR_IO_HDF5_READER_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"

namespace granular {

class RunReader {
 public:
  // Opens `path` read-only and reads /metadata and the frame index.
  static absl::StatusOr<RunReader> Open(const std::string& path);

  RunReader(RunReader&&) noexcept;
  RunReader& operator=(RunReader&&) noexcept;
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;
  ~RunReader();

  const std::string& path() const;
  const RunMetadata& metadata() const;

  // Number of frames; they are numbered 0 .. frame_count() - 1 in the order written.
  int frame_count() const;

  // Frame `index`, exactly as written (bit-identical doubles).
  absl::StatusOr<Snapshot> ReadFrame(int index) const;
  // Frame `index`'s step and time only (two attributes, none of its arrays).
  absl::StatusOr<FrameStamp> ReadFrameStamp(int index) const;

  // The samples of /time_series/<name>, one per AppendTimeSeriesSample(); "time" gives the
  // sample times [s].
  absl::StatusOr<std::vector<double>> ReadTimeSeries(const std::string& name) const;

  // Names of the time series, sorted, without "time". Empty if no sample was written.
  std::vector<std::string> TimeSeriesNames() const;

  // Every /results/<name> value.
  absl::StatusOr<std::map<std::string, double>> ReadResults() const;

 private:
  struct Impl;
  explicit RunReader(std::unique_ptr<Impl> impl);
  absl::Status CheckFrameIndex(int index) const;

  std::unique_ptr<Impl> impl_;
};

}  // namespace granular

#endif  // GRANULAR_IO_HDF5_READER_H_
