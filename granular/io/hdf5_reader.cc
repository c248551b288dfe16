#include "granular/io/hdf5_reader.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "granular/common/status_macros.h"
#include "granular/io/internal/hdf5_layout.h"
#include "granular/io/internal/hdf5_util.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"

namespace granular {
namespace {

namespace layout = io_internal;
using io_internal::ReadArrayAttribute;
using io_internal::ReadDataset;
using io_internal::ReadScalarAttribute;
using io_internal::ReadStringAttribute;
using io_internal::ReadStringDataset;

std::vector<Eigen::Vector3d> UnflattenVectors(const std::vector<double>& flat) {
  std::vector<Eigen::Vector3d> vectors;
  vectors.reserve(flat.size() / 3);
  for (size_t i = 0; i + 2 < flat.size(); i += 3) {
    vectors.emplace_back(flat[i], flat[i + 1], flat[i + 2]);
  }
  return vectors;
}

// Rows are (w, x, y, z).
std::vector<Eigen::Quaterniond> UnflattenQuaternions(const std::vector<double>& flat) {
  std::vector<Eigen::Quaterniond> quaternions;
  quaternions.reserve(flat.size() / 4);
  for (size_t i = 0; i + 3 < flat.size(); i += 4) {
    quaternions.emplace_back(flat[i], flat[i + 1], flat[i + 2], flat[i + 3]);
  }
  return quaternions;
}

absl::StatusOr<Eigen::Vector3d> ReadVectorAttribute(const H5::H5File& file,
                                                    const std::string& group,
                                                    const std::string& name) {
  ASSIGN_OR_RETURN(const std::vector<double> values,
                   ReadArrayAttribute<double>(file, group, name, 3));
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

absl::StatusOr<RunMetadata> ReadMetadata(const H5::H5File& file) {
  const std::string group = layout::kMetadataGroup;
  RunMetadata metadata;
  ASSIGN_OR_RETURN(metadata.study_name,
                   ReadStringAttribute(file, group, layout::kStudyNameAttribute));
  ASSIGN_OR_RETURN(metadata.project_version,
                   ReadStringAttribute(file, group, layout::kProjectVersionAttribute));
  ASSIGN_OR_RETURN(metadata.seed,
                   ReadScalarAttribute<uint64_t>(file, group, layout::kSeedAttribute));
  ASSIGN_OR_RETURN(metadata.dimension,
                   ReadScalarAttribute<int32_t>(file, group, layout::kDimensionAttribute));
  ASSIGN_OR_RETURN(metadata.config_text,
                   ReadStringDataset(file, group + "/" + layout::kConfigTextDataset));
  const std::string extra = group + "/" + layout::kExtraGroup;
  ASSIGN_OR_RETURN(const std::vector<std::string> keys, io_internal::ListGroup(file, extra));
  for (const std::string& key : keys) {
    ASSIGN_OR_RETURN(metadata.extra[key], ReadStringDataset(file, extra + "/" + key));
  }
  return metadata;
}

}  // namespace

struct RunReader::Impl {
  std::string path;
  H5::H5File file;
  RunMetadata metadata;
  int frame_count = 0;
  std::vector<std::string> time_series_names;
};

RunReader::RunReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunReader::RunReader(RunReader&&) noexcept = default;
RunReader& RunReader::operator=(RunReader&&) noexcept = default;
RunReader::~RunReader() = default;

absl::StatusOr<RunReader> RunReader::Open(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return absl::NotFoundError(absl::StrCat("run file ", path, " does not exist"));
  }
  io_internal::SilenceHdf5ErrorPrinting();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  try {
    if (!H5::H5File::isHdf5(path)) {
      return absl::InvalidArgumentError(absl::StrCat(path, " is not an HDF5 file"));
    }
    impl->file = H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    return io_internal::Hdf5Error(e, absl::StrCat("cannot open HDF5 file ", path));
  }
  const H5::H5File& file = impl->file;
  ASSIGN_OR_RETURN(impl->metadata, ReadMetadata(file));

  // Frames are named by index; check there is no gap, so ReadFrame(i) finds frame i.
  ASSIGN_OR_RETURN(const std::vector<std::string> frames,
                   io_internal::ListGroup(file, layout::kFramesGroup));
  for (size_t i = 0; i < frames.size(); ++i) {
    if (frames[i] != layout::FrameName(static_cast<int>(i))) {
      return absl::DataLossError(
          absl::StrCat(path, ": ", layout::kFramesGroup, " holds '", frames[i], "' where frame '",
                       layout::FrameName(static_cast<int>(i)), "' was expected"));
    }
  }
  impl->frame_count = static_cast<int>(frames.size());

  ASSIGN_OR_RETURN(impl->time_series_names, io_internal::ListGroup(file, layout::kTimeSeriesGroup));
  impl->time_series_names.erase(
      std::remove(impl->time_series_names.begin(), impl->time_series_names.end(),
                  layout::kTimeSeriesTimeDataset),
      impl->time_series_names.end());
  std::sort(impl->time_series_names.begin(), impl->time_series_names.end());
  return RunReader(std::move(impl));
}

const std::string& RunReader::path() const { return impl_->path; }
const RunMetadata& RunReader::metadata() const { return impl_->metadata; }
int RunReader::frame_count() const { return impl_->frame_count; }

absl::Status RunReader::CheckFrameIndex(int index) const {
  if (index >= 0 && index < impl_->frame_count) return absl::OkStatus();
  return absl::OutOfRangeError(absl::StrCat(impl_->path, ": frame ", index,
                                            " does not exist (the file has ", impl_->frame_count,
                                            " frames)"));
}

absl::StatusOr<FrameStamp> RunReader::ReadFrameStamp(int index) const {
  RETURN_IF_ERROR(CheckFrameIndex(index));
  const std::string frame = layout::FramePath(index);
  FrameStamp stamp;
  ASSIGN_OR_RETURN(stamp.step,
                   ReadScalarAttribute<int64_t>(impl_->file, frame, layout::kStepAttribute));
  ASSIGN_OR_RETURN(stamp.time,
                   ReadScalarAttribute<double>(impl_->file, frame, layout::kTimeAttribute));
  return stamp;
}

absl::StatusOr<Snapshot> RunReader::ReadFrame(int index) const {
  ASSIGN_OR_RETURN(const FrameStamp stamp, ReadFrameStamp(index));
  const H5::H5File& file = impl_->file;
  const std::string frame = layout::FramePath(index);
  Snapshot s;
  s.step = stamp.step;
  s.time = stamp.time;
  ASSIGN_OR_RETURN(s.dimension,
                   ReadScalarAttribute<int32_t>(file, frame, layout::kDimensionAttribute));
  ASSIGN_OR_RETURN(s.domain_min, ReadVectorAttribute(file, frame, layout::kDomainMinAttribute));
  ASSIGN_OR_RETURN(s.domain_max, ReadVectorAttribute(file, frame, layout::kDomainMaxAttribute));
  ASSIGN_OR_RETURN(const std::vector<uint8_t> periodic,
                   ReadArrayAttribute<uint8_t>(file, frame, layout::kPeriodicAttribute, 3));
  for (int axis = 0; axis < 3; ++axis) s.periodic[axis] = periodic[axis] != 0;

  // Every array of a group must have as many rows as its id array.
  const std::string particles = frame + "/" + layout::kParticlesGroup + "/";
  ParticleFrame& p = s.particles;
  ASSIGN_OR_RETURN(p.ids, ReadDataset<int64_t>(file, particles + "ids"));
  const int64_t n = static_cast<int64_t>(p.ids.size());
  ASSIGN_OR_RETURN(const std::vector<double> positions,
                   ReadDataset<double>(file, particles + "positions", 3, n));
  p.positions = UnflattenVectors(positions);
  ASSIGN_OR_RETURN(const std::vector<double> orientations,
                   ReadDataset<double>(file, particles + "orientations", 4, n));
  p.orientations = UnflattenQuaternions(orientations);
  ASSIGN_OR_RETURN(const std::vector<double> velocities,
                   ReadDataset<double>(file, particles + "velocities", 3, n));
  p.velocities = UnflattenVectors(velocities);
  ASSIGN_OR_RETURN(const std::vector<double> angular_velocities,
                   ReadDataset<double>(file, particles + "angular_velocities", 3, n));
  p.angular_velocities = UnflattenVectors(angular_velocities);
  ASSIGN_OR_RETURN(p.radii, ReadDataset<double>(file, particles + "radii", 0, n));
  ASSIGN_OR_RETURN(p.masses, ReadDataset<double>(file, particles + "masses", 0, n));
  ASSIGN_OR_RETURN(p.shape_ids, ReadDataset<int32_t>(file, particles + "shape_ids", 0, n));
  ASSIGN_OR_RETURN(p.material_ids, ReadDataset<int32_t>(file, particles + "material_ids", 0, n));
  ASSIGN_OR_RETURN(p.is_fixed, ReadDataset<uint8_t>(file, particles + "is_fixed", 0, n));

  const std::string contacts = frame + "/" + layout::kContactsGroup + "/";
  ContactFrame& c = s.contacts;
  ASSIGN_OR_RETURN(c.first_ids, ReadDataset<int64_t>(file, contacts + "first_ids"));
  const int64_t m = static_cast<int64_t>(c.first_ids.size());
  ASSIGN_OR_RETURN(c.second_ids, ReadDataset<int64_t>(file, contacts + "second_ids", 0, m));
  ASSIGN_OR_RETURN(c.wall_indices, ReadDataset<int32_t>(file, contacts + "wall_indices", 0, m));
  for (const auto& [name, field] :
       {std::pair{"points", &c.points}, std::pair{"normals", &c.normals},
        std::pair{"normal_forces", &c.normal_forces},
        std::pair{"tangential_forces", &c.tangential_forces},
        std::pair{"branch_vectors", &c.branch_vectors}}) {
    ASSIGN_OR_RETURN(const std::vector<double> flat,
                     ReadDataset<double>(file, contacts + name, 3, m));
    *field = UnflattenVectors(flat);
  }
  return s;
}

absl::StatusOr<std::vector<double>> RunReader::ReadTimeSeries(const std::string& name) const {
  const std::string path = absl::StrCat(layout::kTimeSeriesGroup, "/", name);
  if (!io_internal::PathExists(impl_->file, path)) {
    return absl::NotFoundError(absl::StrCat(impl_->path, ": missing dataset ", path,
                                            " (time series in the file: {",
                                            absl::StrJoin(impl_->time_series_names, ", "), "})"));
  }
  return ReadDataset<double>(impl_->file, path);
}

std::vector<std::string> RunReader::TimeSeriesNames() const { return impl_->time_series_names; }

absl::StatusOr<std::map<std::string, double>> RunReader::ReadResults() const {
  ASSIGN_OR_RETURN(const std::vector<std::string> names,
                   io_internal::ListGroup(impl_->file, layout::kResultsGroup));
  std::map<std::string, double> results;
  for (const std::string& name : names) {
    ASSIGN_OR_RETURN(
        const std::vector<double> value,
        ReadDataset<double>(impl_->file, absl::StrCat(layout::kResultsGroup, "/", name), 0, 1));
    results[name] = value[0];
  }
  return results;
}

}  // namespace granular
