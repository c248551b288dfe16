#include "granular/io/hdf5_writer.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/internal/hdf5_layout.h"
#include "granular/io/internal/hdf5_util.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"
#include "granular/io/xdmf_sidecar.h"

namespace granular {
namespace {

namespace layout = io_internal;
using io_internal::CreateUntimedGroup;
using io_internal::WriteArrayAttribute;
using io_internal::WriteDataset;
using io_internal::WriteScalarAttribute;
using io_internal::WriteStringAttribute;
using io_internal::WriteStringDataset;

// Time series grow by one value per sample; a chunk of 512 doubles (4 KiB) keeps small runs
// small and long runs at a few hundred chunks.
constexpr hsize_t kTimeSeriesChunk = 512;

constexpr char kTmpSuffix[] = ".tmp";

// Whether `name` can be one HDF5 link name (not a path).
bool IsValidLinkName(const std::string& name) {
  return !name.empty() && name != "." && name.find('/') == std::string::npos;
}

std::vector<double> FlattenVectors(const std::vector<Eigen::Vector3d>& vectors) {
  std::vector<double> flat;
  flat.reserve(3 * vectors.size());
  for (const Eigen::Vector3d& v : vectors) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  return flat;
}

// (w, x, y, z) rows; Eigen stores (x, y, z, w) internally, so this is not a memcpy.
std::vector<double> FlattenQuaternions(const std::vector<Eigen::Quaterniond>& quaternions) {
  std::vector<double> flat;
  flat.reserve(4 * quaternions.size());
  for (const Eigen::Quaterniond& q : quaternions) {
    flat.insert(flat.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  return flat;
}

absl::Status CheckLength(const char* field, size_t length, const char* reference_field,
                         size_t reference_length, int frame) {
  if (length == reference_length) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("frame ", frame, ": ", field, " has ", length,
                                                 " entries, ", reference_field, " has ",
                                                 reference_length));
}

absl::Status ValidateSnapshot(const Snapshot& s, int expected_dimension, int frame) {
  if (s.dimension != expected_dimension) {
    return absl::InvalidArgumentError(
        absl::StrCat("frame ", frame, ": snapshot.dimension is ", s.dimension,
                     ", the run's metadata.dimension is ", expected_dimension));
  }
  const ParticleFrame& p = s.particles;
  const size_t n = p.ids.size();
  RETURN_IF_ERROR(
      CheckLength("particles.positions", p.positions.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(
      CheckLength("particles.orientations", p.orientations.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(
      CheckLength("particles.velocities", p.velocities.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(CheckLength("particles.angular_velocities", p.angular_velocities.size(),
                              "particles.ids", n, frame));
  RETURN_IF_ERROR(CheckLength("particles.radii", p.radii.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(CheckLength("particles.masses", p.masses.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(
      CheckLength("particles.shape_ids", p.shape_ids.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(
      CheckLength("particles.material_ids", p.material_ids.size(), "particles.ids", n, frame));
  RETURN_IF_ERROR(CheckLength("particles.is_fixed", p.is_fixed.size(), "particles.ids", n, frame));

  const ContactFrame& c = s.contacts;
  const size_t m = c.first_ids.size();
  const char* ref = "contacts.first_ids";
  RETURN_IF_ERROR(CheckLength("contacts.second_ids", c.second_ids.size(), ref, m, frame));
  RETURN_IF_ERROR(CheckLength("contacts.wall_indices", c.wall_indices.size(), ref, m, frame));
  RETURN_IF_ERROR(CheckLength("contacts.points", c.points.size(), ref, m, frame));
  RETURN_IF_ERROR(CheckLength("contacts.normals", c.normals.size(), ref, m, frame));
  RETURN_IF_ERROR(CheckLength("contacts.normal_forces", c.normal_forces.size(), ref, m, frame));
  RETURN_IF_ERROR(
      CheckLength("contacts.tangential_forces", c.tangential_forces.size(), ref, m, frame));
  RETURN_IF_ERROR(CheckLength("contacts.branch_vectors", c.branch_vectors.size(), ref, m, frame));
  return absl::OkStatus();
}

void WriteMetadata(const H5::H5File& file, const RunMetadata& metadata) {
  WriteScalarAttribute<int32_t>(file, layout::kLayoutVersionAttribute, layout::kLayoutVersion);
  H5::Group group = CreateUntimedGroup(file, layout::kMetadataGroup);
  WriteStringAttribute(group, layout::kStudyNameAttribute, metadata.study_name);
  WriteStringAttribute(group, layout::kProjectVersionAttribute, metadata.project_version);
  WriteScalarAttribute<uint64_t>(group, layout::kSeedAttribute, metadata.seed);
  WriteScalarAttribute<int32_t>(group, layout::kDimensionAttribute, metadata.dimension);
  WriteStringDataset(group, layout::kConfigTextDataset, metadata.config_text);
  H5::Group extra = CreateUntimedGroup(group, layout::kExtraGroup);
  for (const auto& [key, value] : metadata.extra) WriteStringDataset(extra, key, value);
}

void WriteFrame(const H5::H5File& file, int index, const Snapshot& s) {
  H5::Group frames = file.openGroup(layout::kFramesGroup);
  H5::Group frame = CreateUntimedGroup(frames, layout::FrameName(index));
  WriteScalarAttribute<int64_t>(frame, layout::kStepAttribute, s.step);
  WriteScalarAttribute<double>(frame, layout::kTimeAttribute, s.time);
  WriteScalarAttribute<int32_t>(frame, layout::kDimensionAttribute, s.dimension);
  WriteArrayAttribute<double>(frame, layout::kDomainMinAttribute,
                              {s.domain_min.x(), s.domain_min.y(), s.domain_min.z()});
  WriteArrayAttribute<double>(frame, layout::kDomainMaxAttribute,
                              {s.domain_max.x(), s.domain_max.y(), s.domain_max.z()});
  WriteArrayAttribute<uint8_t>(
      frame, layout::kPeriodicAttribute,
      {static_cast<uint8_t>(s.periodic[0]), static_cast<uint8_t>(s.periodic[1]),
       static_cast<uint8_t>(s.periodic[2])});

  const ParticleFrame& p = s.particles;
  H5::Group particles = CreateUntimedGroup(frame, layout::kParticlesGroup);
  WriteDataset(particles, "ids", p.ids);
  WriteDataset(particles, "positions", FlattenVectors(p.positions), 3);
  WriteDataset(particles, "orientations", FlattenQuaternions(p.orientations), 4);
  WriteDataset(particles, "velocities", FlattenVectors(p.velocities), 3);
  WriteDataset(particles, "angular_velocities", FlattenVectors(p.angular_velocities), 3);
  WriteDataset(particles, "radii", p.radii);
  WriteDataset(particles, "masses", p.masses);
  WriteDataset(particles, "shape_ids", p.shape_ids);
  WriteDataset(particles, "material_ids", p.material_ids);
  WriteDataset(particles, "is_fixed", p.is_fixed);

  const ContactFrame& c = s.contacts;
  H5::Group contacts = CreateUntimedGroup(frame, layout::kContactsGroup);
  WriteDataset(contacts, "first_ids", c.first_ids);
  WriteDataset(contacts, "second_ids", c.second_ids);
  WriteDataset(contacts, "wall_indices", c.wall_indices);
  WriteDataset(contacts, "points", FlattenVectors(c.points), 3);
  WriteDataset(contacts, "normals", FlattenVectors(c.normals), 3);
  WriteDataset(contacts, "normal_forces", FlattenVectors(c.normal_forces), 3);
  WriteDataset(contacts, "tangential_forces", FlattenVectors(c.tangential_forces), 3);
  WriteDataset(contacts, "branch_vectors", FlattenVectors(c.branch_vectors), 3);
}

// An empty, extendible 1-D double dataset.
H5::DataSet CreateTimeSeriesDataset(const H5::Group& parent, const std::string& name) {
  H5::DSetCreatPropList dcpl = io_internal::UntimedDatasetCreation();
  const hsize_t chunk = kTimeSeriesChunk;
  dcpl.setChunk(1, &chunk);
  // The unwritten tail of the last chunk is filled with a defined value, so no stray memory
  // reaches the file.
  const double fill = 0.0;
  dcpl.setFillValue(H5::PredType::NATIVE_DOUBLE, &fill);
  dcpl.setFillTime(H5D_FILL_TIME_ALLOC);
  const hsize_t initial = 0;
  const hsize_t unlimited = H5S_UNLIMITED;
  return parent.createDataSet(name, H5::PredType::IEEE_F64LE,
                              H5::DataSpace(1, &initial, &unlimited), dcpl);
}

// Grows `dataset` from `length` to `length` + 1 values and writes `value` last.
void AppendValue(H5::DataSet& dataset, hsize_t length, double value) {
  const hsize_t new_length = length + 1;
  dataset.extend(&new_length);
  H5::DataSpace file_space = dataset.getSpace();
  const hsize_t count = 1;
  file_space.selectHyperslab(H5S_SELECT_SET, &count, &length);
  const H5::DataSpace memory_space(1, &count);
  dataset.write(&value, H5::PredType::NATIVE_DOUBLE, memory_space, file_space);
}

}  // namespace

struct RunWriter::Impl {
  enum class State { kOpen, kFinished, kFailed };

  std::string final_path;
  std::string tmp_path;
  std::string xdmf_path;
  RunMetadata metadata;
  H5::H5File file;
  State state = State::kOpen;
  std::string failure;  // why state is kFailed

  std::vector<XdmfFrame> frames;

  // Time series: names fixed by the first sample, sorted; datasets including "time".
  std::vector<std::string> series_names;
  std::map<std::string, H5::DataSet> series;
  hsize_t series_length = 0;
  double last_sample_time = 0.0;

  std::set<std::string> result_names;

  ~Impl() {
    if (state == State::kFinished) return;
    CloseFile();
    std::remove(tmp_path.c_str());
    std::remove((xdmf_path + kTmpSuffix).c_str());
  }

  // Closes every handle, then the file. Returns false if HDF5 reported an error.
  bool CloseFile() {
    try {
      series.clear();
      file.close();
      return true;
    } catch (const H5::Exception&) {
      return false;
    }
  }

  absl::Status CheckOpen() const {
    switch (state) {
      case State::kOpen:
        return absl::OkStatus();
      case State::kFinished:
        return absl::FailedPreconditionError(
            absl::StrCat("RunWriter for ", final_path, ": already finished"));
      case State::kFailed:
        return absl::FailedPreconditionError(
            absl::StrCat("RunWriter for ", final_path, " failed earlier: ", failure));
    }
    return absl::OkStatus();
  }

  // Records an HDF5 failure: the file may be half-written, so the writer stops accepting calls.
  absl::Status Fail(absl::Status status) {
    state = State::kFailed;
    failure = std::string(status.message());
    return status;
  }
};

RunWriter::RunWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunWriter::RunWriter(RunWriter&&) noexcept = default;
RunWriter& RunWriter::operator=(RunWriter&&) noexcept = default;
RunWriter::~RunWriter() = default;

absl::StatusOr<RunWriter> RunWriter::Create(const std::string& final_path,
                                            const RunMetadata& metadata) {
  if (final_path.empty()) return absl::InvalidArgumentError("RunWriter: final_path is empty");
  if (metadata.dimension != 2 && metadata.dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("RunWriter for ", final_path,
                                                   ": metadata.dimension must be 2 or 3, got ",
                                                   metadata.dimension));
  }
  for (const auto& [key, value] : metadata.extra) {
    if (!IsValidLinkName(key)) {
      return absl::InvalidArgumentError(
          absl::StrCat("RunWriter for ", final_path, ": metadata.extra key '", key,
                       "' must be non-empty, not '.', and hold no '/'"));
    }
  }
  const std::filesystem::path directory = std::filesystem::path(final_path).parent_path();
  std::error_code error;
  if (!directory.empty() && !std::filesystem::is_directory(directory, error)) {
    return absl::NotFoundError(absl::StrCat("RunWriter for ", final_path, ": directory ",
                                            directory.string(), " does not exist"));
  }
  io_internal::SilenceHdf5ErrorPrinting();

  auto impl = std::make_unique<Impl>();
  impl->final_path = final_path;
  impl->tmp_path = final_path + kTmpSuffix;
  impl->xdmf_path = XdmfPathForRunFile(final_path);
  impl->metadata = metadata;
  try {
    H5::FileAccPropList fapl = io_internal::DeterministicFileAccess();
    // Closing the file closes any handle still open, so Finish() never leaves it half-open.
    fapl.setFcloseDegree(H5F_CLOSE_STRONG);
    impl->file =
        H5::H5File(impl->tmp_path, H5F_ACC_TRUNC, io_internal::DeterministicFileCreation(), fapl);
  } catch (const H5::Exception& e) {
    impl->state = Impl::State::kFailed;
    return io_internal::Hdf5Error(e, absl::StrCat("cannot create HDF5 file ", impl->tmp_path));
  }
  try {
    WriteMetadata(impl->file, metadata);
    CreateUntimedGroup(impl->file, layout::kFramesGroup);
    CreateUntimedGroup(impl->file, layout::kTimeSeriesGroup);
    CreateUntimedGroup(impl->file, layout::kResultsGroup);
  } catch (const H5::Exception& e) {
    // ~Impl removes the .tmp file.
    return io_internal::Hdf5Error(e, absl::StrCat(impl->tmp_path, ": writing /metadata"));
  }
  return RunWriter(std::move(impl));
}

absl::Status RunWriter::AppendFrame(const Snapshot& snapshot) {
  if (impl_ == nullptr) return absl::FailedPreconditionError("RunWriter was moved from");
  RETURN_IF_ERROR(impl_->CheckOpen());
  const int index = static_cast<int>(impl_->frames.size());
  RETURN_IF_ERROR(ValidateSnapshot(snapshot, impl_->metadata.dimension, index));
  try {
    WriteFrame(impl_->file, index, snapshot);
  } catch (const H5::Exception& e) {
    return impl_->Fail(io_internal::Hdf5Error(
        e, absl::StrCat(impl_->tmp_path, ": writing ", layout::FramePath(index))));
  }
  impl_->frames.push_back({index, snapshot.time, static_cast<int64_t>(snapshot.particles.size())});
  return absl::OkStatus();
}

absl::Status RunWriter::AppendTimeSeriesSample(
    double time, const std::vector<std::pair<std::string, double>>& values) {
  if (impl_ == nullptr) return absl::FailedPreconditionError("RunWriter was moved from");
  RETURN_IF_ERROR(impl_->CheckOpen());
  const std::string where = absl::StrCat("RunWriter for ", impl_->final_path,
                                         ": time-series sample ", impl_->series_length);
  if (!std::isfinite(time)) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": time must be finite, got ", time));
  }
  if (impl_->series_length > 0 && time < impl_->last_sample_time) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": time ", time,
                                                   " s is before the previous sample's ",
                                                   impl_->last_sample_time, " s"));
  }
  std::map<std::string, double> by_name;
  for (const auto& [name, value] : values) {
    if (!IsValidLinkName(name) || name == layout::kTimeSeriesTimeDataset) {
      return absl::InvalidArgumentError(absl::StrCat(
          where, ": name '", name, "' must be non-empty, not '.' or 'time', and hold no '/'"));
    }
    if (!by_name.emplace(name, value).second) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": name '", name, "' given twice"));
    }
  }
  std::vector<std::string> names;
  for (const auto& [name, value] : by_name) names.push_back(name);
  if (impl_->series_length > 0 && names != impl_->series_names) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": names {", absl::StrJoin(names, ", "),
                                                   "} differ from the first sample's {",
                                                   absl::StrJoin(impl_->series_names, ", "), "}"));
  }
  try {
    if (impl_->series_length == 0 && impl_->series.empty()) {
      H5::Group group = impl_->file.openGroup(layout::kTimeSeriesGroup);
      impl_->series.emplace(layout::kTimeSeriesTimeDataset,
                            CreateTimeSeriesDataset(group, layout::kTimeSeriesTimeDataset));
      for (const std::string& name : names) {
        impl_->series.emplace(name, CreateTimeSeriesDataset(group, name));
      }
      impl_->series_names = names;
    }
    // Written in a fixed order ("time", then names sorted) whatever order `values` has.
    AppendValue(impl_->series.at(layout::kTimeSeriesTimeDataset), impl_->series_length, time);
    for (const auto& [name, value] : by_name) {
      AppendValue(impl_->series.at(name), impl_->series_length, value);
    }
  } catch (const H5::Exception& e) {
    return impl_->Fail(io_internal::Hdf5Error(e, absl::StrCat(where, ": writing")));
  }
  ++impl_->series_length;
  impl_->last_sample_time = time;
  return absl::OkStatus();
}

absl::Status RunWriter::WriteScalarResults(const std::map<std::string, double>& results) {
  if (impl_ == nullptr) return absl::FailedPreconditionError("RunWriter was moved from");
  RETURN_IF_ERROR(impl_->CheckOpen());
  for (const auto& [name, value] : results) {
    if (!IsValidLinkName(name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("RunWriter for ", impl_->final_path, ": result name '", name,
                       "' must be non-empty, not '.', and hold no '/'"));
    }
    if (impl_->result_names.count(name) > 0) {
      return absl::AlreadyExistsError(absl::StrCat("RunWriter for ", impl_->final_path,
                                                   ": result '", name, "' was already written"));
    }
  }
  try {
    H5::Group group = impl_->file.openGroup(layout::kResultsGroup);
    for (const auto& [name, value] : results) {
      io_internal::WriteScalarDataset<double>(group, name, value);
      impl_->result_names.insert(name);
    }
  } catch (const H5::Exception& e) {
    return impl_->Fail(io_internal::Hdf5Error(
        e, absl::StrCat(impl_->tmp_path, ": writing ", layout::kResultsGroup)));
  }
  return absl::OkStatus();
}

absl::Status RunWriter::Finish() {
  if (impl_ == nullptr) return absl::FailedPreconditionError("RunWriter was moved from");
  RETURN_IF_ERROR(impl_->CheckOpen());
  if (!impl_->CloseFile()) {
    return impl_->Fail(absl::InternalError(absl::StrCat("cannot close ", impl_->tmp_path)));
  }
  const std::string h5_name = std::filesystem::path(impl_->final_path).filename().string();
  absl::Status status =
      WriteFileAtomically(impl_->xdmf_path, XdmfForParticleFrames(h5_name, impl_->frames));
  if (!status.ok()) return impl_->Fail(status);
  if (std::rename(impl_->tmp_path.c_str(), impl_->final_path.c_str()) != 0) {
    std::remove(impl_->xdmf_path.c_str());
    return impl_->Fail(absl::InternalError(
        absl::StrCat("cannot rename ", impl_->tmp_path, " to ", impl_->final_path)));
  }
  impl_->state = Impl::State::kFinished;
  return absl::OkStatus();
}

int RunWriter::frame_count() const {
  return impl_ == nullptr ? 0 : static_cast<int>(impl_->frames.size());
}

const std::string& RunWriter::final_path() const {
  static const std::string* const kEmpty = new std::string();
  return impl_ == nullptr ? *kEmpty : impl_->final_path;
}

}  // namespace granular
