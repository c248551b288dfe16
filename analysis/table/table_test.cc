#include "analysis/table/table.h"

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

}  // namespace
}  // namespace granular::analysis
