// The angle-of-repose rule against piles of known slope, built bead by bead on a glued layer.
#include "studies/appC_calibration/column_collapse_observables.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kDiameter = 1e-3;  // [m]
constexpr double kPi = 3.14159265358979323846;

void AddBead(ParticleFrame* frame, const Eigen::Vector3d& position, bool fixed) {
  frame->ids.push_back(static_cast<int64_t>(frame->ids.size()));
  frame->positions.push_back(position);
  frame->radii.push_back(0.5 * kDiameter);
  frame->is_fixed.push_back(fixed ? 1 : 0);
}

// A glued square layer (bead tops at 1 d above the plate z = 0) carrying a pile of free beads,
// stacked in columns on a d x d grid, whose surface lies `surface(rho)` above the glued layer at
// distance rho from the axis, plus a one-bead-high tail out to `tail_radius`, as a collapse
// leaves it.
template <typename Surface>
Snapshot RoundPile(const Surface& surface, double tail_radius) {
  Snapshot snapshot;
  ParticleFrame& frame = snapshot.particles;
  const double base = kDiameter;  // top of the glued layer
  const int half = static_cast<int>(std::ceil(tail_radius / kDiameter)) + 2;
  for (int ix = -half; ix <= half; ++ix) {
    for (int iy = -half; iy <= half; ++iy) {
      const double x = ix * kDiameter, y = iy * kDiameter;
      AddBead(&frame, {x, y, 0.5 * kDiameter}, true);
      const double rho = std::hypot(x, y);
      int beads = static_cast<int>(std::floor(surface(rho) / kDiameter));
      if (beads < 1 && rho <= tail_radius) beads = 1;
      for (int k = 0; k < beads; ++k) {
        AddBead(&frame, {x, y, base + (k + 0.5) * kDiameter}, false);
      }
    }
  }
  return snapshot;
}

// A cone falling at `slope_deg` from `height` above the glued layer.
Snapshot ConePile(double slope_deg, double height, double tail_radius) {
  const double tan_slope = std::tan(slope_deg * kPi / 180.0);
  return RoundPile([&](double rho) { return height - rho * tan_slope; }, tail_radius);
}

TEST(ColumnCollapseObservables, RecoversTheSlopeOfAConeOnAGluedLayer) {
  for (const double slope_deg : {12.0, 20.0, 30.0}) {
    const double height = 15 * kDiameter;
    const Snapshot pile = ConePile(slope_deg, height, height / std::tan(slope_deg * kPi / 180.0) + 10 * kDiameter);
    const auto observables = ColumnCollapseObservables(pile, 0.0, kDiameter);
    ASSERT_TRUE(observables.ok()) << observables.status();
    // Columns of whole beads make a staircase of step d: the fitted line follows its mean
    // slope; 1 degree covers the staircase's discretisation at these sizes.
    EXPECT_NEAR(observables->at("angle_of_repose_deg"), slope_deg, 1.0) << slope_deg;
    EXPECT_NEAR(observables->at("pile_base_height_m"), kDiameter, 1e-12);
    EXPECT_NEAR(observables->at("pile_height_m"), height, kDiameter);
  }
}

TEST(ColumnCollapseObservables, TheOneBeadTailDoesNotFlattenTheAngle) {
  // A 12-degree cone 8 d high with a long monolayer tail, as the paper-scale collapse leaves
  // it: measured from the bare plate the tail (top at 2 d) sits at 2/9 of the height, inside
  // the 20% window, and the fit flattens to under 3 degrees.
  const double height = 8 * kDiameter;
  const Snapshot pile = ConePile(12.0, height, 90 * kDiameter);
  const auto observables = ColumnCollapseObservables(pile, 0.0, kDiameter);
  ASSERT_TRUE(observables.ok()) << observables.status();
  EXPECT_NEAR(observables->at("angle_of_repose_deg"), 12.0, 1.0);
}

TEST(ColumnCollapseObservables, BeadsStrewnBeyondTheToeDoNotCount) {
  // A 15-degree cone 10 d high, and beyond its toe a stack of four beads on the plate: its top
  // lies inside the 20-80% window, but it is not on the slope.
  const double height = 10 * kDiameter;
  const double toe = height / std::tan(15.0 * kPi / 180.0);
  Snapshot pile = ConePile(15.0, height, toe);
  for (int k = 0; k < 4; ++k) {
    AddBead(&pile.particles, {-(toe + 8 * kDiameter), 0, kDiameter + (k + 0.5) * kDiameter}, false);
  }
  const auto observables = ColumnCollapseObservables(pile, 0.0, kDiameter);
  ASSERT_TRUE(observables.ok()) << observables.status();
  EXPECT_NEAR(observables->at("flank_angle_x_low_deg"), 15.0, 1.0);
  EXPECT_NEAR(observables->at("angle_of_repose_deg"), 15.0, 1.0);
}

TEST(ColumnCollapseObservables, HalvesOfAConeReadItsSlope) {
  const double height = 20 * kDiameter;
  const Snapshot pile = ConePile(15.0, height, height / std::tan(15.0 * kPi / 180.0));
  const auto observables = ColumnCollapseObservables(pile, 0.0, kDiameter);
  ASSERT_TRUE(observables.ok()) << observables.status();
  // The staircase's 1 degree, as for the whole window.
  EXPECT_NEAR(observables->at("angle_of_repose_lower_half_deg"), 15.0, 1.0);
  EXPECT_NEAR(observables->at("angle_of_repose_upper_half_deg"), 15.0, 1.0);
}

TEST(ColumnCollapseObservables, HalvesOfAConcavePileReadItsTwoSlopes) {
  // 20 degrees from the crest down to half the height, 10 degrees below: the whole-window fit
  // lies between, the halves find each slope.
  const double height = 20 * kDiameter;
  const double tan_upper = std::tan(20.0 * kPi / 180.0), tan_lower = std::tan(10.0 * kPi / 180.0);
  const double kink = 0.5 * height / tan_upper;
  const Snapshot pile = RoundPile(
      [&](double rho) {
        return rho < kink ? height - rho * tan_upper : 0.5 * height - (rho - kink) * tan_lower;
      },
      kink + 0.5 * height / tan_lower);
  const auto observables = ColumnCollapseObservables(pile, 0.0, kDiameter);
  ASSERT_TRUE(observables.ok()) << observables.status();
  EXPECT_NEAR(observables->at("angle_of_repose_upper_half_deg"), 20.0, 1.0);
  EXPECT_NEAR(observables->at("angle_of_repose_lower_half_deg"), 10.0, 1.0);
  EXPECT_GT(observables->at("angle_of_repose_deg"), 11.0);
  EXPECT_LT(observables->at("angle_of_repose_deg"), 19.0);
}

TEST(ColumnCollapseObservables, WithoutGluedBeadsTheBaseIsThePlate) {
  Snapshot pile = ConePile(20.0, 15 * kDiameter, 45 * kDiameter);
  ParticleFrame& frame = pile.particles;
  for (size_t i = 0; i < frame.size(); ++i) frame.is_fixed[i] = 0;
  const auto observables = ColumnCollapseObservables(pile, -0.25e-3, kDiameter);
  ASSERT_TRUE(observables.ok()) << observables.status();
  EXPECT_DOUBLE_EQ(observables->at("pile_base_height_m"), -0.25e-3);
}

TEST(ColumnCollapseObservables, RefusesAPileTooSmallToMeasure) {
  Snapshot pile;
  for (int k = 0; k < 5; ++k) AddBead(&pile.particles, {k * kDiameter, 0, 0.5 * kDiameter}, false);
  EXPECT_FALSE(ColumnCollapseObservables(pile, 0.0, kDiameter).ok());
}

}  // namespace
}  // namespace granular
