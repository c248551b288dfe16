// A run written by WriteRunFile and read back by ReadRunRecord gives the analysis the record
// the run made: frames, time series (in the runner's column order), stage records and the
// build numbers, byte for byte.
#include "studies/common/run_file.h"

#include <cstdlib>
#include <string>

#include "granular/io/hdf5_reader.h"
#include "granular/io/hdf5_writer.h"
#include "granular/io/run_metadata.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"
#include "tests/restart_testing.h"

namespace granular {
namespace {

TEST(RunFileTest, ReadBackRecordIsTheRunsRecord) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  auto run = RunStudy(*study, options);
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_EQ(run->time_series.names, RunTimeSeriesNames());

  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/tiny.h5";
  ASSERT_TRUE(WriteRunFile(path, *study, "# config text", *run, {{"answer", 42.0}}).ok());
  auto reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  auto read = ReadRunRecord(*reader, *study);
  ASSERT_TRUE(read.ok()) << read.status();

  ExpectSameRun(*read, *run, "read back vs run");
  EXPECT_EQ(read->time_series.names, run->time_series.names);
  EXPECT_EQ(read->info.time_step, run->info.time_step);
  EXPECT_EQ(read->info.normal_stiffness, run->info.normal_stiffness);
  EXPECT_EQ(read->info.mean_diameter, run->info.mean_diameter);
  EXPECT_EQ(read->stage_end_reasons, run->stage_end_reasons);
  EXPECT_EQ(reader->metadata().config_text, "# config text");
}

TEST(RunFileTest, MissingMetadataIsNamed) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/bare.h5";
  RunMetadata metadata;
  metadata.study_name = "bare";
  auto writer = RunWriter::Create(path, metadata);
  ASSERT_TRUE(writer.ok()) << writer.status();
  ASSERT_TRUE(writer->Finish().ok());
  auto reader = RunReader::Open(path);
  ASSERT_TRUE(reader.ok()) << reader.status();
  const auto read = ReadRunRecord(*reader, *study);
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find("mean_diameter_m"), std::string::npos)
      << read.status().message();
}

}  // namespace
}  // namespace granular
