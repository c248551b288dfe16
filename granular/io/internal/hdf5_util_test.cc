#include "granular/io/internal/hdf5_util.h"

#include <cstdint>
#include <string>
#include <vector>

#include "H5Cpp.h"
#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace granular::io_internal {
namespace {

using ::testing::HasSubstr;

class Hdf5UtilTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SilenceHdf5ErrorPrinting();
    path_ = ::testing::TempDir() + "/hdf5_util_test.h5";
    file_ =
        H5::H5File(path_, H5F_ACC_TRUNC, DeterministicFileCreation(), DeterministicFileAccess());
  }

  std::string path_;
  H5::H5File file_;
};

TEST_F(Hdf5UtilTest, StringsRoundTripIncludingEmptyAndUtf8) {
  H5::Group group = CreateUntimedGroup(file_, "/g");
  WriteStringAttribute(group, "empty", "");
  WriteStringAttribute(group, "text", "Zürich, μ = 0.5");
  WriteStringDataset(group, "long", std::string(100000, 'x'));
  WriteStringDataset(group, "empty_dataset", "");

  EXPECT_EQ(ReadStringAttribute(file_, "/g", "empty").value(), "");
  EXPECT_EQ(ReadStringAttribute(file_, "/g", "text").value(), "Zürich, μ = 0.5");
  EXPECT_EQ(ReadStringDataset(file_, "/g/long").value(), std::string(100000, 'x'));
  EXPECT_EQ(ReadStringDataset(file_, "/g/empty_dataset").value(), "");
}

TEST_F(Hdf5UtilTest, NumericDatasetsAndAttributesRoundTrip) {
  H5::Group group = CreateUntimedGroup(file_, "/g");
  WriteDataset<double>(group, "matrix", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, 3);
  WriteDataset<int64_t>(group, "empty", {});
  WriteScalarAttribute<uint64_t>(group, "big", 18446744073709551615ull);
  WriteArrayAttribute<uint8_t>(group, "flags", {1, 0, 1});

  EXPECT_EQ(ReadDataset<double>(file_, "/g/matrix", 3, 2).value(),
            (std::vector<double>{1.0, 2.0, 3.0, 4.0, 5.0, 6.0}));
  EXPECT_TRUE(ReadDataset<int64_t>(file_, "/g/empty", 0, 0).value().empty());
  EXPECT_EQ(ReadScalarAttribute<uint64_t>(file_, "/g", "big").value(), 18446744073709551615ull);
  EXPECT_EQ(ReadArrayAttribute<uint8_t>(file_, "/g", "flags", 3).value(),
            (std::vector<uint8_t>{1, 0, 1}));
}

TEST_F(Hdf5UtilTest, ErrorsNameFileAndObject) {
  H5::Group group = CreateUntimedGroup(file_, "/g");
  WriteDataset<double>(group, "matrix", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, 3);

  // A missing parent group is "not found", not an HDF5 error.
  EXPECT_FALSE(PathExists(file_, "/nope/matrix"));
  const absl::Status missing = ReadDataset<double>(file_, "/nope/matrix").status();
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(missing.message(), HasSubstr(path_));
  EXPECT_THAT(missing.message(), HasSubstr("/nope/matrix"));

  const absl::Status columns = ReadDataset<double>(file_, "/g/matrix", 4).status();
  EXPECT_EQ(columns.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(columns.message(), HasSubstr("3 columns, expected 4"));

  const absl::Status rows = ReadDataset<double>(file_, "/g/matrix", 3, 5).status();
  EXPECT_EQ(rows.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(rows.message(), HasSubstr("2 rows, expected 5"));

  const absl::Status type = ReadDataset<int64_t>(file_, "/g/matrix", 3).status();
  EXPECT_EQ(type.code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(type.message(), HasSubstr("type class float, expected integer"));

  const absl::Status attribute = ReadScalarAttribute<double>(file_, "/g", "absent").status();
  EXPECT_EQ(attribute.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(attribute.message(), HasSubstr("attribute 'absent' of /g"));
}

}  // namespace
}  // namespace granular::io_internal
