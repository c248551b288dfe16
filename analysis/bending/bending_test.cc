#include "analysis/bending/bending.h"

#include <cmath>

#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// A force-deflection curve like Fig. 4.2(b): linear with K = 6.3 N/mm up to yield at 1 mm,
// then softening; with 0.5 % force noise, the small-strain fit returns K within 3 SE.
TEST(BendingTest, SmallStrainStiffnessIgnoresTheYieldRegime) {
  constexpr double kStiffness = 6.3e3;  // [N/m] (6.3 N/mm, thesis at 93.3 kPa)
  constexpr double kYield = 1e-3;       // [m]
  Rng rng(4);
  std::vector<double> deflection, force;
  for (int k = 0; k <= 60; ++k) {
    const double d = 0.05e-3 * k;
    const double elastic = kStiffness * std::min(d, kYield);
    const double plastic = d > kYield ? 0.2 * kStiffness * (d - kYield) : 0.0;
    deflection.push_back(d);
    force.push_back((elastic + plastic) * (1.0 + rng.Normal(0.0, 0.005)) + 0.01);
  }
  const BendingStiffness k = SmallStrainBendingStiffness(deflection, force, 0.8e-3).value();
  EXPECT_EQ(k.points_used, 17);
  EXPECT_NEAR(k.stiffness.value, kStiffness, 3.0 * k.stiffness.standard_error);
  EXPECT_FALSE(SmallStrainBendingStiffness(deflection, force, 0.05e-3).ok());  // 2 points
}

// eq. 4.1 by hand: K = 1000 N/m, L = 0.2 m, b = 0.1 m, h = 0.01 m ->
// E_f = 1000 · 0.008 / (4 · 0.1 · 1e-6) = 2e7 Pa.
TEST(BendingTest, FlexuralModulusFollowsEquationFourOne) {
  const ValueWithError e = FlexuralModulus({1000.0, 10.0}, {0.2, 0.1, 0.01}).value();
  EXPECT_NEAR(e.value, 2e7, 1e-6 * 2e7);
  EXPECT_NEAR(e.standard_error, 2e5, 1e-6 * 2e5);
  EXPECT_FALSE(FlexuralModulus({1000.0, 0.0}, {0.2, 0.0, 0.01}).ok());
}

TEST(BendingTest, SheetDimensionsFromBoundingSpheres) {
  Snapshot snapshot;
  for (int i = 0; i < 10; ++i) {
    snapshot.particles.ids.push_back(i);
    snapshot.particles.positions.emplace_back(0.01 * i, 0.005 * (i % 2), 0.0);
    snapshot.particles.radii.push_back(0.001);
  }
  const SheetDimensions sheet =
      SheetDimensionsFromParticles(snapshot, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   Eigen::Vector3d::UnitZ())
          .value();
  EXPECT_NEAR(sheet.length, 0.092, 1e-12);
  EXPECT_NEAR(sheet.width, 0.007, 1e-12);
  EXPECT_NEAR(sheet.height, 0.002, 1e-12);
}

}  // namespace
}  // namespace granular::analysis
