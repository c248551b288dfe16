#include "studies/sim2real/measurements.h"

#include "gtest/gtest.h"

namespace granular::sim2real {
namespace {

TEST(MeasurementCsv, ParsesHandWrittenFile) {
  const std::string text =
      "# thesis App. C.1\n"
      "observable,condition,coordinate,value,uncertainty,split\n"
      "angle_of_repose_deg, thesis_column, , 13.87, 0.576, calibration\n"
      "profile_height_m,tall,0.0045,0.0123,0.0006,validation\n";
  auto rows = ParseMeasurementCsv(text, "x.csv");
  ASSERT_TRUE(rows.ok()) << rows.status();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_FALSE((*rows)[0].has_coordinate);
  EXPECT_DOUBLE_EQ((*rows)[0].value, 13.87);
  EXPECT_EQ((*rows)[0].condition, "thesis_column");
  EXPECT_TRUE((*rows)[1].has_coordinate);
  EXPECT_DOUBLE_EQ((*rows)[1].coordinate, 0.0045);
  EXPECT_EQ((*rows)[1].split, Split::kValidation);
  // Round trip through the writer.
  auto again = ParseMeasurementCsv(FormatMeasurementCsv(*rows), "y.csv");
  ASSERT_TRUE(again.ok());
  EXPECT_DOUBLE_EQ((*again)[1].uncertainty, 0.0006);
}

TEST(MeasurementCsv, ErrorsNameLineAndField) {
  const std::string header = "observable,condition,coordinate,value,uncertainty,split\n";
  auto bad_sigma = ParseMeasurementCsv(header + "a,c,,1,0,calibration\n", "m.csv");
  ASSERT_FALSE(bad_sigma.ok());
  EXPECT_NE(bad_sigma.status().message().find("m.csv:2"), std::string::npos);
  EXPECT_NE(bad_sigma.status().message().find("uncertainty"), std::string::npos);
  EXPECT_FALSE(ParseMeasurementCsv(header + "a,c,,1,1,train\n", "m.csv").ok());
  EXPECT_FALSE(ParseMeasurementCsv("value,observable\n", "m.csv").ok());
  EXPECT_FALSE(ParseMeasurementCsv(header, "m.csv").ok());
}

}  // namespace
}  // namespace granular::sim2real
