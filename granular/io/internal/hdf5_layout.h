// hdf5_layout.h -- names of the groups, datasets and attributes of a run file.
//
// The writer and the reader both take every name from here, so the two cannot drift apart.
// granular/io/README.md documents the layout (shapes, types, units); keep the two in step.
#ifndef GRANULAR_IO_INTERNAL_HDF5_LAYOUT_H_
#define GRANULAR_IO_INTERNAL_HDF5_LAYOUT_H_

#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace granular::io_internal {

// Version of this layout, stored as the root attribute `granular_layout_version`. Bump it when
// a name, shape or type changes.
inline constexpr int kLayoutVersion = 1;
inline constexpr char kLayoutVersionAttribute[] = "granular_layout_version";

// /metadata
inline constexpr char kMetadataGroup[] = "/metadata";
inline constexpr char kStudyNameAttribute[] = "study_name";
inline constexpr char kProjectVersionAttribute[] = "project_version";
inline constexpr char kSeedAttribute[] = "seed";
inline constexpr char kDimensionAttribute[] = "dimension";
inline constexpr char kConfigTextDataset[] = "config_text";
inline constexpr char kExtraGroup[] = "extra";

// /frames/<7-digit index>/{particles,contacts}
inline constexpr char kFramesGroup[] = "/frames";
inline constexpr char kParticlesGroup[] = "particles";
inline constexpr char kContactsGroup[] = "contacts";
// Frame attributes (kDimensionAttribute too).
inline constexpr char kStepAttribute[] = "step";
inline constexpr char kTimeAttribute[] = "time";
inline constexpr char kDomainMinAttribute[] = "domain_min";
inline constexpr char kDomainMaxAttribute[] = "domain_max";
inline constexpr char kPeriodicAttribute[] = "periodic";

// /time_series/<name>, /time_series/time
inline constexpr char kTimeSeriesGroup[] = "/time_series";
inline constexpr char kTimeSeriesTimeDataset[] = "time";

// /results/<name>
inline constexpr char kResultsGroup[] = "/results";

// Frame `index` lives in the group named by its zero-padded index, so names sort in frame
// order: frame 12 -> "0000012".
inline std::string FrameName(int index) { return absl::StrFormat("%07d", index); }
inline std::string FramePath(int index) {
  return absl::StrCat(kFramesGroup, "/", FrameName(index));
}

}  // namespace granular::io_internal

#endif  // GRANULAR_IO_INTERNAL_HDF5_LAYOUT_H_
