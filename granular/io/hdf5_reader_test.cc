#include "granular/io/hdf5_reader.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "granular/io/hdf5_writer.h"
#include "granular/io/internal/test_run.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

namespace fs = std::filesystem;
using io_internal::BitEqual;
using io_internal::TestMetadata;
using io_internal::TestSnapshot;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string TestPath(const std::string& name) {
  const fs::path directory = fs::path(::testing::TempDir()) / name;
  fs::remove_all(directory);
  fs::create_directories(directory);
  return (directory / "run.h5").string();
}

// Writes `frames` and finishes; fails the test on any error.
void WriteRun(const std::string& path, const RunMetadata& metadata,
              const std::vector<Snapshot>& frames) {
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, metadata);
  ASSERT_TRUE(writer.ok()) << writer.status();
  for (const Snapshot& frame : frames) ASSERT_TRUE(writer->AppendFrame(frame).ok());
  ASSERT_TRUE(writer->Finish().ok());
}

void ExpectSameSnapshot(const Snapshot& read, const Snapshot& written) {
  EXPECT_EQ(read.dimension, written.dimension);
  EXPECT_EQ(read.step, written.step);
  EXPECT_TRUE(BitEqual(read.time, written.time));
  EXPECT_TRUE(BitEqual(read.domain_min, written.domain_min));
  EXPECT_TRUE(BitEqual(read.domain_max, written.domain_max));
  for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(read.periodic[axis], written.periodic[axis]);

  const ParticleFrame& p = read.particles;
  const ParticleFrame& q = written.particles;
  ASSERT_EQ(p.size(), q.size());
  EXPECT_EQ(p.ids, q.ids);
  EXPECT_EQ(p.shape_ids, q.shape_ids);
  EXPECT_EQ(p.material_ids, q.material_ids);
  EXPECT_EQ(p.is_fixed, q.is_fixed);
  ASSERT_EQ(p.positions.size(), q.size());
  ASSERT_EQ(p.orientations.size(), q.size());
  ASSERT_EQ(p.velocities.size(), q.size());
  ASSERT_EQ(p.angular_velocities.size(), q.size());
  ASSERT_EQ(p.radii.size(), q.size());
  ASSERT_EQ(p.masses.size(), q.size());
  for (size_t i = 0; i < q.size(); ++i) {
    EXPECT_TRUE(BitEqual(p.positions[i], q.positions[i])) << "particle " << i;
    EXPECT_TRUE(BitEqual(p.orientations[i], q.orientations[i])) << "particle " << i;
    EXPECT_TRUE(BitEqual(p.velocities[i], q.velocities[i])) << "particle " << i;
    EXPECT_TRUE(BitEqual(p.angular_velocities[i], q.angular_velocities[i])) << "particle " << i;
    EXPECT_TRUE(BitEqual(p.radii[i], q.radii[i])) << "particle " << i;
    EXPECT_TRUE(BitEqual(p.masses[i], q.masses[i])) << "particle " << i;
  }

  const ContactFrame& c = read.contacts;
  const ContactFrame& d = written.contacts;
  ASSERT_EQ(c.size(), d.size());
  EXPECT_EQ(c.second_ids, d.second_ids);
  EXPECT_EQ(c.wall_indices, d.wall_indices);
  ASSERT_EQ(c.points.size(), d.size());
  ASSERT_EQ(c.normals.size(), d.size());
  ASSERT_EQ(c.normal_forces.size(), d.size());
  ASSERT_EQ(c.tangential_forces.size(), d.size());
  ASSERT_EQ(c.branch_vectors.size(), d.size());
  for (size_t k = 0; k < d.size(); ++k) {
    EXPECT_TRUE(BitEqual(c.points[k], d.points[k])) << "contact " << k;
    EXPECT_TRUE(BitEqual(c.normals[k], d.normals[k])) << "contact " << k;
    EXPECT_TRUE(BitEqual(c.normal_forces[k], d.normal_forces[k])) << "contact " << k;
    EXPECT_TRUE(BitEqual(c.tangential_forces[k], d.tangential_forces[k])) << "contact " << k;
    EXPECT_TRUE(BitEqual(c.branch_vectors[k], d.branch_vectors[k])) << "contact " << k;
  }
}

TEST(RunReaderTest, RoundTripIsExact) {
  const std::string path = TestPath("round_trip");
  // Frame 1 has no contacts, frame 2 neither particles nor contacts.
  const std::vector<Snapshot> frames = {TestSnapshot(0, 4, 3), TestSnapshot(1, 2, 0),
                                        TestSnapshot(2, 0, 0)};
  {
    absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
    ASSERT_TRUE(writer.ok()) << writer.status();
    for (const Snapshot& frame : frames) ASSERT_TRUE(writer->AppendFrame(frame).ok());
    ASSERT_TRUE(writer->AppendTimeSeriesSample(0.0, {{"e_kin", 1.5}, {"coordination", 0.0}}).ok());
    ASSERT_TRUE(
        writer->AppendTimeSeriesSample(0.1, {{"coordination", 4.25}, {"e_kin", -0.0}}).ok());
    ASSERT_TRUE(writer->WriteScalarResults({{"phi", 0.6366}, {"mu_eff", 1.0 / 3.0}}).ok());
    ASSERT_TRUE(writer->Finish().ok());
  }

  absl::StatusOr<RunReader> reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(reader->metadata(), TestMetadata());
  ASSERT_EQ(reader->frame_count(), 3);
  for (int i = 0; i < 3; ++i) {
    absl::StatusOr<Snapshot> snapshot = reader->ReadFrame(i);
    ASSERT_TRUE(snapshot.ok()) << snapshot.status();
    SCOPED_TRACE(i);
    ExpectSameSnapshot(*snapshot, frames[i]);
  }

  EXPECT_THAT(reader->TimeSeriesNames(), ElementsAre("coordination", "e_kin"));
  EXPECT_THAT(reader->ReadTimeSeries("time").value(), ElementsAre(0.0, 0.1));
  EXPECT_THAT(reader->ReadTimeSeries("coordination").value(), ElementsAre(0.0, 4.25));
  const std::vector<double> e_kin = reader->ReadTimeSeries("e_kin").value();
  ASSERT_EQ(e_kin.size(), 2u);
  EXPECT_TRUE(BitEqual(e_kin[0], 1.5));
  EXPECT_TRUE(BitEqual(e_kin[1], -0.0));

  const std::map<std::string, double> results = reader->ReadResults().value();
  EXPECT_EQ(results, (std::map<std::string, double>{{"phi", 0.6366}, {"mu_eff", 1.0 / 3.0}}));
}

TEST(RunReaderTest, TwoDimensionalRunWithoutSamplesOrResults) {
  const std::string path = TestPath("two_d");
  Snapshot disks = TestSnapshot(0);
  disks.dimension = 2;
  WriteRun(path, TestMetadata(2), {disks});

  absl::StatusOr<RunReader> reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(reader->metadata().dimension, 2);
  ExpectSameSnapshot(reader->ReadFrame(0).value(), disks);
  EXPECT_TRUE(reader->TimeSeriesNames().empty());
  EXPECT_TRUE(reader->ReadResults().value().empty());
}

TEST(RunReaderTest, LongTimeSeriesSpansChunks) {
  const std::string path = TestPath("long_series");
  constexpr int kSamples = 1500;  // about three 512-value chunks
  {
    absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
    ASSERT_TRUE(writer.ok()) << writer.status();
    for (int i = 0; i < kSamples; ++i) {
      ASSERT_TRUE(writer->AppendTimeSeriesSample(1e-4 * i, {{"i", static_cast<double>(i)}}).ok());
    }
    ASSERT_TRUE(writer->Finish().ok());
  }
  absl::StatusOr<RunReader> reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  const std::vector<double> values = reader->ReadTimeSeries("i").value();
  ASSERT_EQ(values.size(), static_cast<size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) ASSERT_EQ(values[i], i);
  EXPECT_EQ(reader->ReadTimeSeries("time").value().back(), 1e-4 * (kSamples - 1));
}

TEST(RunReaderTest, MissingFileIsNotFound) {
  const std::string path = TestPath("missing");
  const absl::Status status = RunReader::Open(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr(path));
}

TEST(RunReaderTest, NonHdf5FileIsInvalidArgument) {
  const std::string path = TestPath("not_hdf5");
  std::ofstream(path) << "not an HDF5 file\n";
  const absl::Status status = RunReader::Open(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr(path));
}

TEST(RunReaderTest, MissingDatasetNamesFileAndDataset) {
  const std::string path = TestPath("missing_dataset");
  WriteRun(path, TestMetadata(), {TestSnapshot(0)});
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    ASSERT_GE(H5Ldelete(file.getId(), "/frames/0000000/particles/radii", H5P_DEFAULT), 0);
  }
  absl::StatusOr<RunReader> reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  const absl::Status status = reader->ReadFrame(0).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr(path));
  EXPECT_THAT(status.message(), HasSubstr("/frames/0000000/particles/radii"));
}

TEST(RunReaderTest, MissingMetadataFailsOpen) {
  const std::string path = TestPath("missing_metadata");
  WriteRun(path, TestMetadata(), {});
  {
    H5::H5File file(path, H5F_ACC_RDWR);
    ASSERT_GE(H5Ldelete(file.getId(), "/metadata/config_text", H5P_DEFAULT), 0);
  }
  const absl::Status status = RunReader::Open(path).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(status.message(), HasSubstr("/metadata/config_text"));
}

TEST(RunReaderTest, BadFrameIndexAndSeriesName) {
  const std::string path = TestPath("bad_index");
  WriteRun(path, TestMetadata(), {TestSnapshot(0)});
  absl::StatusOr<RunReader> reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  EXPECT_EQ(reader->ReadFrame(1).status().code(), absl::StatusCode::kOutOfRange);
  EXPECT_EQ(reader->ReadFrame(-1).status().code(), absl::StatusCode::kOutOfRange);
  const absl::Status series = reader->ReadTimeSeries("energy").status();
  EXPECT_EQ(series.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(series.message(), HasSubstr("/time_series/energy"));
}

}  // namespace
}  // namespace granular
