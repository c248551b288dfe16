// Input checks of the drum analysis: a missing or out-of-range analysis parameter is an
// InvalidArgument naming it, before any frame is looked at.
#include "studies/ch3_rotating_drum/drum_observables.h"

#include <string>

#include "absl/status/status.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr char kCiConfig[] = "studies/ch3_rotating_drum/configs/drum_periodic_w33.69_ci.pbtxt";

TEST(DrumObservablesTest, BoxLengthOutsideItsRangeIsRejectedByName) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  for (const double bad : {0.0, 0.4, 5.5, -2.0}) {
    (*study->mutable_analysis_parameters())["box_length_xz_diameters"] = bad;
    const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
    ASSERT_FALSE(analysis.ok()) << bad;
    EXPECT_EQ(analysis.status().code(), absl::StatusCode::kInvalidArgument);
    const std::string message(analysis.status().message());
    EXPECT_NE(message.find("box_length_xz_diameters"), std::string::npos) << message;
    EXPECT_NE(message.find("[0.5, 5]"), std::string::npos) << message;
  }
}

TEST(DrumObservablesTest, MissingRequiredParameterIsNamed) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  study->mutable_analysis_parameters()->erase("box_length_y_diameters");
  const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
  ASSERT_FALSE(analysis.ok());
  EXPECT_EQ(analysis.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(analysis.status().message()).find("box_length_y_diameters"),
            std::string::npos);
}

// An allowed value passes the parameter checks; with no frames the analysis then stops on the
// sampling window, not on the box.
TEST(DrumObservablesTest, AllowedBoxLengthPassesTheParameterCheck) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  (*study->mutable_analysis_parameters())["box_length_xz_diameters"] = 1.0;
  const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
  ASSERT_FALSE(analysis.ok());
  EXPECT_EQ(std::string(analysis.status().message()).find("box_length_xz_diameters"),
            std::string::npos)
      << analysis.status();
}

}  // namespace
}  // namespace granular
