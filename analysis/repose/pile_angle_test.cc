#include "analysis/repose/pile_angle.h"

#include <algorithm>
#include <cmath>

#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kRadius = 0.5e-3;  // [m]

// Columns of touching spheres on a square grid of spacing 2r, stacked from the floor (z = 0)
// up to a surface S(s) = min(plateau, height − s tan θ) with a one-particle toe layer beyond
// the flank. Each column is filled up to the highest sphere whose top is below S, so the
// surface is S quantised to steps of 2r.
struct Pile {
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
};

Pile MakePile(double angle, PileGeometry geometry) {
  constexpr double kHeight = 16e-3, kPlateau = 12e-3;  // [m]
  const double flank_end = kHeight / std::tan(angle);
  const double extent = flank_end + 6e-3;  // the toe runs 6 mm beyond the flank
  const double spacing = 2.0 * kRadius;
  const int columns = static_cast<int>(extent / spacing);
  // A wedge needs only a strip along the ridge (5 columns deep in y).
  const int y_columns = geometry == PileGeometry::kWedge ? 2 : columns;
  Pile pile;
  for (int i = -columns; i <= columns; ++i) {
    for (int j = -y_columns; j <= y_columns; ++j) {
      const double x = i * spacing, y = j * spacing;
      const double s = geometry == PileGeometry::kConical ? std::hypot(x, y) : std::abs(x);
      if (s > extent) continue;
      const double surface = std::max(std::min(kPlateau, kHeight - s * std::tan(angle)), spacing);
      for (int k = 0; (k + 1) * spacing <= surface + 1e-12; ++k) {
        pile.positions.emplace_back(x, y, (k + 0.5) * spacing);
        pile.radii.push_back(kRadius);
      }
    }
  }
  return pile;
}

// The steps of 2r in the top heights scatter about the true line by ±r; over a flank of
// 15-25 bins the fitted slope is good to about 0.5°, which is also the experimental
// scatter of θ_r (0.576°, Appendix C.1).
constexpr double kAngleToleranceDeg = 0.5;

TEST(PileAngleTest, ConicalPileReturnsItsAngle) {
  for (const double angle_deg : {25.0, 35.0}) {
    const Pile pile = MakePile(angle_deg * kDegreesToRadians, PileGeometry::kConical);
    PileAngleOptions options;
    options.center_W = Eigen::Vector3d::Zero();
    const PileAngle result = PileReposeAngle(pile.positions, pile.radii, options).value();
    EXPECT_NEAR(result.angle / kDegreesToRadians, angle_deg, kAngleToleranceDeg);
    EXPECT_GE(result.flank_bins, 5);
    EXPECT_NEAR(result.base_height, 0.0, 1e-12);
  }
}

TEST(PileAngleTest, WedgePileReturnsItsAngle) {
  const double angle_deg = 14.0;  // the thesis' experimental θ_r = 13.87°
  const Pile pile = MakePile(angle_deg * kDegreesToRadians, PileGeometry::kWedge);
  PileAngleOptions options;
  options.geometry = PileGeometry::kWedge;
  options.wedge_normal = Eigen::Vector3d::UnitX();
  const PileAngle result = PileReposeAngle(pile.positions, pile.radii, options).value();
  EXPECT_NEAR(result.angle / kDegreesToRadians, angle_deg, kAngleToleranceDeg);
}

TEST(PileAngleTest, FlatLayerIsAnError) {
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
  for (int i = 0; i < 20; ++i) {
    positions.emplace_back(i * 1e-3, 0, 0.5e-3);
    radii.push_back(kRadius);
  }
  EXPECT_FALSE(PileReposeAngle(positions, radii).ok());
  EXPECT_FALSE(PileReposeAngle(std::vector<Eigen::Vector3d>{}, std::vector<double>{}).ok());
}

}  // namespace
}  // namespace granular::analysis
