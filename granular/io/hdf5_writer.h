// hdf5_writer.h -- RunWriter: writes one run (metadata, particle/contact frames, time series,
// scalar results) to an HDF5 file, plus an XDMF sidecar for ParaView. SI units.
//
// The file is written as `<final_path>.tmp` and renamed to `final_path` by Finish(), so a
// file at `final_path` is always complete. A writer destroyed without a successful Finish()
// deletes its .tmp file and leaves no final file. The layout (every group, dataset, shape,
// type and unit) is documented in granular/io/README.md.
//
// Determinism: the same calls with the same data give byte-identical .h5 (and .xdmf) files:
// no object timestamps are stored and the HDF5 format version is pinned.
//
// If HDF5 fails while writing (disk full, ...), that call returns Internal and the writer
// refuses every later call with FailedPrecondition; the .tmp file is removed on destruction.
// A moved-from writer answers FailedPrecondition.
//
// Not thread-safe: the serial HDF5 library must be used from one thread at a time.
//
//   ASSIGN_OR_RETURN(RunWriter writer, RunWriter::Create("out/run.h5", metadata));
//   RETURN_IF_ERROR(writer.AppendFrame(snapshot));
//   RETURN_IF_ERROR(writer.AppendTimeSeriesSample(t, {{"kinetic_energy", ke}}));
//   RETURN_IF_ERROR(writer.WriteScalarResults({{"packing_fraction", phi}}));
//   RETURN_IF_ERROR(writer.Finish());  // out/run.h5 and out/run.xdmf appear
#ifndef GRANULAR_IO_HDF5_WRITER_H_
#define GRANULAR_IO_HDF5_WRITER_H_

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"

namespace granular {

class RunWriter {
 public:
  // Creates `<final_path>.tmp` (truncating any stale one) and writes `metadata` to it.
  // Errors: InvalidArgument for metadata.dimension not 2 or 3 or a bad metadata.extra key;
  // NotFound if the directory of `final_path` does not exist; Internal if HDF5 cannot create
  // the file.
  static absl::StatusOr<RunWriter> Create(const std::string& final_path,
                                          const RunMetadata& metadata);

  RunWriter(RunWriter&&) noexcept;
  RunWriter& operator=(RunWriter&&) noexcept;
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;
  // Without a successful Finish(): closes and deletes the .tmp file.
  ~RunWriter();

  // Writes `snapshot` as frame frame_count() under /frames/<7-digit index>/.
  // InvalidArgument if snapshot.dimension differs from the metadata's, or a particle (contact)
  // array's length differs from particles.ids (contacts.first_ids); nothing is written then.
  absl::Status AppendFrame(const Snapshot& snapshot);

  // Appends one sample at `time` [s] to /time_series/time and to /time_series/<name> for each
  // (name, value). The first sample fixes the set of names; every later sample must give the
  // same names (in any order). InvalidArgument for a changed or duplicated name set, a name
  // that is "time", empty, "." or holds '/', a non-finite time, or a time earlier than the
  // previous sample's.
  absl::Status AppendTimeSeriesSample(double time,
                                      const std::vector<std::pair<std::string, double>>& values);

  // Writes each (name, value) as the scalar dataset /results/<name>. May be called more than
  // once; AlreadyExists if a name was written before (nothing is written then).
  absl::Status WriteScalarResults(const std::map<std::string, double>& results);

  // Closes the HDF5 file, writes the XDMF sidecar (XdmfPathForRunFile(final_path), via its own
  // .tmp and rename) and renames `<final_path>.tmp` to `final_path`, replacing any file there.
  // After Finish() (successful or not) the writer accepts no more calls; a failed Finish()
  // leaves no final file.
  absl::Status Finish();

  // Frames written so far.
  int frame_count() const;
  const std::string& final_path() const;

 private:
  struct Impl;
  explicit RunWriter(std::unique_ptr<Impl> impl);

  std::unique_ptr<Impl> impl_;
};

}  // namespace granular

#endif  // GRANULAR_IO_HDF5_WRITER_H_
