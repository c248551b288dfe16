#include "granular/io/hdf5_writer.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "granular/io/internal/test_run.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"
#include "granular/io/xdmf_sidecar.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

namespace fs = std::filesystem;
using io_internal::TestMetadata;
using io_internal::TestSnapshot;
using ::testing::HasSubstr;

// A fresh directory per test under the test's temporary directory.
std::string TestDirectory(const std::string& name) {
  const fs::path directory = fs::path(::testing::TempDir()) / name;
  fs::remove_all(directory);
  fs::create_directories(directory);
  return directory.string();
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Two frames, three time-series samples and two results: every kind of object in the layout.
absl::Status WriteTestRun(const std::string& path) {
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
  if (!writer.ok()) return writer.status();
  for (int frame = 0; frame < 2; ++frame) {
    absl::Status status = writer->AppendFrame(TestSnapshot(frame));
    if (!status.ok()) return status;
  }
  for (int sample = 0; sample < 3; ++sample) {
    absl::Status status = writer->AppendTimeSeriesSample(
        1e-3 * sample, {{"kinetic_energy", 0.5 * sample}, {"contact_count", 2.0 + sample}});
    if (!status.ok()) return status;
  }
  absl::Status status = writer->WriteScalarResults({{"packing_fraction", 0.64}, {"mu", 0.5}});
  if (!status.ok()) return status;
  return writer->Finish();
}

TEST(RunWriterTest, SameDataGivesByteIdenticalFiles) {
  // Same file name in two directories, so the XDMF sidecars (which name the .h5) match too.
  const std::string first = TestDirectory("deterministic_a") + "/run.h5";
  const std::string second = TestDirectory("deterministic_b") + "/run.h5";
  ASSERT_TRUE(WriteTestRun(first).ok());
  // HDF5 object timestamps have one-second resolution: cross a second boundary so stored
  // timestamps, if any were left on, would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  ASSERT_TRUE(WriteTestRun(second).ok());

  const std::string first_bytes = ReadBytes(first);
  ASSERT_FALSE(first_bytes.empty());
  EXPECT_TRUE(first_bytes == ReadBytes(second)) << "the two .h5 files differ";
  EXPECT_EQ(ReadBytes(XdmfPathForRunFile(first)), ReadBytes(XdmfPathForRunFile(second)));
}

TEST(RunWriterTest, FinishRenamesTmpToFinalPath) {
  const std::string path = TestDirectory("finish") + "/run.h5";
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(writer->AppendFrame(TestSnapshot(0)).ok());
  EXPECT_TRUE(fs::exists(path + ".tmp"));
  EXPECT_FALSE(fs::exists(path));

  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_TRUE(fs::exists(XdmfPathForRunFile(path)));
  EXPECT_FALSE(fs::exists(XdmfPathForRunFile(path) + ".tmp"));
  EXPECT_TRUE(H5::H5File::isHdf5(path));

  const absl::Status after = writer->AppendFrame(TestSnapshot(1));
  EXPECT_EQ(after.code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(writer->Finish().code(), absl::StatusCode::kFailedPrecondition);
}

TEST(RunWriterTest, DestroyedWithoutFinishLeavesNoFile) {
  const std::string directory = TestDirectory("abandoned");
  const std::string path = directory + "/run.h5";
  {
    absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
    ASSERT_TRUE(writer.ok()) << writer.status();
    ASSERT_TRUE(writer->AppendFrame(TestSnapshot(0)).ok());
    ASSERT_TRUE(writer->AppendTimeSeriesSample(0.0, {{"e", 1.0}}).ok());
    EXPECT_TRUE(fs::exists(path + ".tmp"));
  }
  EXPECT_TRUE(fs::is_empty(directory)) << "expected neither run.h5, run.h5.tmp nor run.xdmf";
}

TEST(RunWriterTest, MovedWriterOwnsTheFile) {
  const std::string path = TestDirectory("moved") + "/run.h5";
  absl::StatusOr<RunWriter> created = RunWriter::Create(path, TestMetadata());
  ASSERT_TRUE(created.ok()) << created.status();
  RunWriter writer = std::move(created).value();
  ASSERT_TRUE(writer.AppendFrame(TestSnapshot(0)).ok());
  EXPECT_EQ(writer.frame_count(), 1);
  EXPECT_EQ(writer.final_path(), path);
  ASSERT_TRUE(writer.Finish().ok());
  EXPECT_TRUE(fs::exists(path));
}

TEST(RunWriterTest, XdmfSidecarReferencesExistingDatasets) {
  const std::string path = TestDirectory("xdmf") + "/run.h5";
  ASSERT_TRUE(WriteTestRun(path).ok());
  const std::string xml = ReadBytes(fs::path(path).replace_extension(".xdmf").string());
  ASSERT_FALSE(xml.empty());
  EXPECT_THAT(xml, HasSubstr("CollectionType=\"Temporal\""));
  EXPECT_THAT(xml, HasSubstr(">run.h5:/frames/0000001/particles/positions<"));
  EXPECT_THAT(xml, HasSubstr(">run.h5:/frames/0000001/particles/radii<"));
  EXPECT_THAT(xml, HasSubstr(">run.h5:/frames/0000001/particles/velocities<"));

  // Every dataset the sidecar names exists in the file.
  H5::H5File file(path, H5F_ACC_RDONLY);
  const std::string prefix = ">run.h5:";
  int references = 0;
  for (size_t at = xml.find(prefix); at != std::string::npos; at = xml.find(prefix, at + 1)) {
    const size_t begin = at + prefix.size();
    const std::string dataset = xml.substr(begin, xml.find('<', begin) - begin);
    EXPECT_GT(H5Oexists_by_name(file.getId(), dataset.c_str(), H5P_DEFAULT), 0) << dataset;
    ++references;
  }
  // Per frame: positions and 8 point attributes; two frames.
  EXPECT_EQ(references, 2 * 9);
}

TEST(RunWriterTest, RejectsInconsistentSnapshotWithoutWriting) {
  const std::string path = TestDirectory("inconsistent") + "/run.h5";
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
  ASSERT_TRUE(writer.ok()) << writer.status();

  Snapshot short_radii = TestSnapshot(0);
  short_radii.particles.radii.pop_back();
  const absl::Status radii = writer->AppendFrame(short_radii);
  EXPECT_EQ(radii.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(radii.message(), HasSubstr("particles.radii has 2 entries, particles.ids has 3"));

  Snapshot extra_normal = TestSnapshot(0);
  extra_normal.contacts.normals.emplace_back(1.0, 0.0, 0.0);
  EXPECT_THAT(writer->AppendFrame(extra_normal).message(), HasSubstr("contacts.normals"));

  Snapshot flat = TestSnapshot(0);
  flat.dimension = 2;
  EXPECT_THAT(writer->AppendFrame(flat).message(),
              HasSubstr("snapshot.dimension is 2, the run's metadata.dimension is 3"));

  // Nothing was written; the writer still works.
  EXPECT_EQ(writer->frame_count(), 0);
  ASSERT_TRUE(writer->AppendFrame(TestSnapshot(0)).ok());
  EXPECT_EQ(writer->frame_count(), 1);
  EXPECT_TRUE(writer->Finish().ok());
}

TEST(RunWriterTest, TimeSeriesNamesAndTimesAreChecked) {
  const std::string path = TestDirectory("time_series") + "/run.h5";
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(writer->AppendTimeSeriesSample(0.0, {{"a", 1.0}, {"b", 2.0}}).ok());
  // Order of names does not matter.
  EXPECT_TRUE(writer->AppendTimeSeriesSample(0.1, {{"b", 2.0}, {"a", 1.0}}).ok());

  const absl::Status changed = writer->AppendTimeSeriesSample(0.2, {{"a", 1.0}, {"c", 2.0}});
  EXPECT_EQ(changed.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(changed.message(), HasSubstr("names {a, c} differ from the first sample's {a, b}"));
  EXPECT_EQ(writer->AppendTimeSeriesSample(0.2, {{"a", 1.0}, {"a", 2.0}}).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(writer->AppendTimeSeriesSample(0.2, {{"time", 1.0}}).code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(writer->AppendTimeSeriesSample(0.2, {{"x/y", 1.0}}).code(),
            absl::StatusCode::kInvalidArgument);
  const absl::Status backwards = writer->AppendTimeSeriesSample(0.05, {{"a", 1.0}, {"b", 2.0}});
  EXPECT_EQ(backwards.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(backwards.message(), HasSubstr("before the previous sample's"));
  EXPECT_TRUE(writer->Finish().ok());
}

TEST(RunWriterTest, ResultsCannotBeWrittenTwice) {
  const std::string path = TestDirectory("results") + "/run.h5";
  absl::StatusOr<RunWriter> writer = RunWriter::Create(path, TestMetadata());
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(writer->WriteScalarResults({{"a", 1.0}}).ok());
  ASSERT_TRUE(writer->WriteScalarResults({{"b", 2.0}}).ok());
  const absl::Status again = writer->WriteScalarResults({{"c", 3.0}, {"a", 4.0}});
  EXPECT_EQ(again.code(), absl::StatusCode::kAlreadyExists);
  EXPECT_THAT(again.message(), HasSubstr("result 'a' was already written"));
  EXPECT_TRUE(writer->Finish().ok());
}

TEST(RunWriterTest, CreateRejectsBadArguments) {
  RunMetadata flatland = TestMetadata();
  flatland.dimension = 1;
  const std::string directory = TestDirectory("create");
  EXPECT_EQ(RunWriter::Create(directory + "/run.h5", flatland).status().code(),
            absl::StatusCode::kInvalidArgument);

  RunMetadata bad_key = TestMetadata();
  bad_key.extra["a/b"] = "x";
  EXPECT_EQ(RunWriter::Create(directory + "/run.h5", bad_key).status().code(),
            absl::StatusCode::kInvalidArgument);

  const absl::Status missing =
      RunWriter::Create(directory + "/no/such/dir/run.h5", TestMetadata()).status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr("no/such/dir"));
  EXPECT_TRUE(fs::is_empty(directory));
}

}  // namespace
}  // namespace granular
