#include "analysis/table/table.h"

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

TEST(TableTest, UndefinedValuesAreBlankNotNaN) {
  Table table({"z", "mu"});
  table.AddRow({0.5, 0.25});
  table.AddRow({1.0, std::nullopt});
  EXPECT_EQ(table.ToCsv(), "z,mu\n0.5,0.25\n1,\n");
  const std::string aligned = table.ToAligned();
  EXPECT_NE(aligned.find("-"), std::string::npos);
  EXPECT_EQ(aligned.find("nan"), std::string::npos);
}

TEST(TableTest, CsvRoundTripsDoubles) {
  Table table({"x"});
  table.AddRow({0.1});
  EXPECT_EQ(table.ToCsv(), "x\n0.10000000000000001\n");
}

TEST(TableTest, FromCsvReadsWhatToCsvWrites) {
  Table table({"z", "mu"});
  table.AddRow({0.5, 0.25});
  table.AddRow({1.0, std::nullopt});
  table.AddRow({-2.0, 1.0 / 3.0});
  absl::StatusOr<Table> read = Table::FromCsv(table.ToCsv(), "t.csv");
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->ToCsv(), table.ToCsv());
  absl::StatusOr<std::vector<std::optional<double>>> mu = read->Column("mu");
  ASSERT_TRUE(mu.ok());
  ASSERT_EQ(mu->size(), 3u);
  EXPECT_FALSE((*mu)[1].has_value());
  EXPECT_EQ(*(*mu)[2], 1.0 / 3.0);
  EXPECT_EQ(read->Column("phi").status().code(), absl::StatusCode::kNotFound);
}

TEST(TableTest, FromCsvNamesTheBadField) {
  const absl::StatusOr<Table> bad = Table::FromCsv("z,mu\n1,2\n3,abc\n", "p.csv");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("p.csv:3"), std::string::npos) << bad.status();
  EXPECT_NE(bad.status().message().find("'mu'"), std::string::npos) << bad.status();
  EXPECT_FALSE(Table::FromCsv("z,mu\n1\n", "p.csv").ok());      // short row
  EXPECT_FALSE(Table::FromCsv("z,z\n1,2\n", "p.csv").ok());     // repeated column
  EXPECT_FALSE(Table::FromCsv("", "p.csv").ok());
  EXPECT_FALSE(Table::FromCsv("z\nnan\n", "p.csv").ok());
}

TEST(TableTest, WriteCsvLeavesNoTemporaryFile) {
  const std::string path = std::string(std::getenv("TEST_TMPDIR")) + "/t.csv";
  Table table({"x"});
  table.AddRow({1.0});
  ASSERT_TRUE(table.WriteCsv(path).ok());
  std::ifstream file(path);
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "x\n1\n");
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  EXPECT_FALSE(table.WriteCsv("/nonexistent_dir/t.csv").ok());
}

}  // namespace
}  // namespace granular::analysis
