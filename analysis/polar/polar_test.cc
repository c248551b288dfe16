#include "analysis/polar/polar.h"

#include <cmath>

#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kRoundOff = 1e-12;

// Normals at bin centres: 12 bins of 30°, contacts at 15°, 45° and 75° (and their opposites
// by symmetry) with known forces; each lands in a known bin.
TEST(PolarTest, ContactsLandInTheirBinsWithMeans) {
  std::vector<PolarContact> contacts;
  auto at = [](double deg) {
    return Eigen::Vector3d(std::cos(deg * kDegreesToRadians), std::sin(deg * kDegreesToRadians), 0);
  };
  contacts.push_back({at(15.0), 4.0, 3.0});   // |f| = 5, η = 0.75
  contacts.push_back({at(15.0), 2.0, 0.0});   // |f| = 2, η = 0
  contacts.push_back({at(75.0), 1.0, 0.5});   // |f| = sqrt(1.25), η = 0.5
  contacts.push_back({at(225.0), 0.0, 1.0});  // |f_n| = 0: counts, but no η
  const std::vector<PolarBin> bins =
      ComputePolarDiagram(contacts, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 12).value();
  ASSERT_EQ(bins.size(), 12u);
  // Bin 0 ([0°, 30°)) has the two 15° contacts; bin 6 ([180°, 210°)) their opposites.
  for (const int b : {0, 6}) {
    EXPECT_EQ(bins[b].contact_count, 2);
    EXPECT_NEAR(*bins[b].mean_force_magnitude, 3.5, kRoundOff);
    EXPECT_NEAR(*bins[b].mean_friction_mobilisation, 0.375, kRoundOff);
  }
  EXPECT_NEAR(*bins[2].mean_friction_mobilisation, 0.5, kRoundOff);
  EXPECT_EQ(bins[7].contact_count, 1);  // 225°
  EXPECT_FALSE(bins[7].mean_friction_mobilisation.has_value());
  EXPECT_FALSE(bins[4].mean_force_magnitude.has_value());  // empty bin: undefined, not NaN
  double integral = 0.0;
  for (const PolarBin& bin : bins) integral += bin.probability_density * (bin.angle_end - bin.angle_begin);
  EXPECT_NEAR(integral, 1.0, kRoundOff);
}

// Uniformly spaced normals (one per bin centre) give a flat histogram 1/2π.
TEST(PolarTest, UniformNormalsGiveFlatHistogram) {
  std::vector<PolarContact> contacts;
  for (int k = 0; k < 18; ++k) {
    const double angle = (k + 0.5) * kPi / 18;  // over half the circle; symmetry fills the rest
    contacts.push_back({Eigen::Vector3d(std::cos(angle), 0, std::sin(angle)), 1.0, 0.1});
  }
  const std::vector<PolarBin> bins =
      ComputePolarDiagram(contacts, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), 36).value();
  for (const PolarBin& bin : bins) {
    EXPECT_EQ(bin.contact_count, 1);
    EXPECT_NEAR(bin.probability_density, 1.0 / (2.0 * kPi), kRoundOff);
  }
  EXPECT_FALSE(
      ComputePolarDiagram({{Eigen::Vector3d::UnitY(), 1.0, 0.0}}, Eigen::Vector3d::UnitX(),
                          Eigen::Vector3d::UnitZ(), 8)
          .ok());  // out-of-plane normal only
}

}  // namespace
}  // namespace granular::analysis
