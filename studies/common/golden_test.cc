#include "studies/common/golden.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace granular {
namespace {

proto::GoldenSet TwoValueGolden() {
  proto::ToleranceSpec spec;
  proto::GoldenValue* angle = spec.add_tolerances();
  angle->set_quantity("angle_of_repose_deg");
  angle->set_absolute_tolerance(0.5);
  angle->set_reason("seed-to-seed spread");
  proto::GoldenValue* height = spec.add_tolerances();
  height->set_quantity("pile_height_m");
  height->set_relative_tolerance(0.02);
  height->set_reason("seed-to-seed spread");
  auto golden = MakeGolden("s", "c", spec, {{"angle_of_repose_deg", 14.0}, {"pile_height_m", 0.01}});
  EXPECT_TRUE(golden.ok());
  return *golden;
}

TEST(GoldenTest, PassesInsideTolerance) {
  const proto::GoldenSet golden = TwoValueGolden();
  EXPECT_TRUE(CheckGolden(golden, {{"angle_of_repose_deg", 14.49}, {"pile_height_m", 0.0101}}).ok());
}

// The comparator must fail once a value moves beyond its tolerance, in either direction, for
// absolute and relative tolerances alike; and on NaN and missing values.
TEST(GoldenTest, FailsWhenAValueDriftsBeyondTolerance) {
  const proto::GoldenSet golden = TwoValueGolden();
  EXPECT_FALSE(CheckGolden(golden, {{"angle_of_repose_deg", 14.51}, {"pile_height_m", 0.01}}).ok());
  EXPECT_FALSE(CheckGolden(golden, {{"angle_of_repose_deg", 13.49}, {"pile_height_m", 0.01}}).ok());
  EXPECT_FALSE(CheckGolden(golden, {{"angle_of_repose_deg", 14.0}, {"pile_height_m", 0.01021}}).ok());
  EXPECT_FALSE(CheckGolden(golden, {{"angle_of_repose_deg", std::nan("")},
                                    {"pile_height_m", 0.01}}).ok());
  const absl::Status missing = CheckGolden(golden, {{"angle_of_repose_deg", 14.0}});
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("pile_height_m"), std::string::npos);
}

TEST(GoldenTest, MismatchReportNamesQuantityAndNumbers) {
  const proto::GoldenSet golden = TwoValueGolden();
  const absl::Status status =
      CheckGolden(golden, {{"angle_of_repose_deg", 20.0}, {"pile_height_m", 0.01}});
  EXPECT_NE(status.message().find("angle_of_repose_deg: expected 14 +/- 0.5, got 20"),
            std::string::npos)
      << status.message();
}

TEST(GoldenTest, SpecWithoutReasonOrUnknownQuantityIsRefused) {
  proto::ToleranceSpec spec;
  spec.add_tolerances()->set_quantity("angle_of_repose_deg");
  EXPECT_FALSE(MakeGolden("s", "c", spec, {{"angle_of_repose_deg", 1.0}}).ok());
  spec.mutable_tolerances(0)->set_reason("r");
  EXPECT_FALSE(MakeGolden("s", "c", spec, {{"other", 1.0}}).ok());
}

}  // namespace
}  // namespace granular
