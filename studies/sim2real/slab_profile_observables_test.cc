#include "studies/sim2real/slab_profile_observables.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular::sim2real {
namespace {

// A staircase of unit-diameter particles whose tops follow z = H − s tan(θ) exactly at every bin
// centre: the fitted flank angle must be θ to rounding, the profile height the staircase's.
Snapshot Staircase(double angle_deg, double d, int columns) {
  Snapshot s;
  const double slope = std::tan(angle_deg * M_PI / 180.0);
  const double top0 = 20.0 * d;
  for (int c = 0; c < columns; ++c) {
    const double x = (c + 0.5) * d;
    const double top = top0 - slope * x;
    if (top < d) break;
    s.particles.ids.push_back(c);
    s.particles.positions.emplace_back(x, 0.0, top - 0.5 * d);
    s.particles.radii.push_back(0.5 * d);
    s.particles.is_fixed.push_back(0);
  }
  // Padding grains low down so the free-particle minimum is met without changing the surface.
  for (int k = 0; k < 30; ++k) {
    s.particles.ids.push_back(1000 + k);
    s.particles.positions.emplace_back(0.5 * d, 0.0, 0.5 * d);
    s.particles.radii.push_back(0.5 * d);
    s.particles.is_fixed.push_back(0);
  }
  return s;
}

TEST(SlabProfile, RecoversStaircaseAngle) {
  const double d = 1e-3;
  const Snapshot s = Staircase(25.0, d, 60);
  SlabProfileOptions options;
  options.mean_diameter = d;
  auto result = SlabScalarObservables(s, options);
  ASSERT_TRUE(result.ok()) << result.status();
  // Exact line through the bin centres: only floating-point error.
  EXPECT_NEAR(result->at("angle_of_repose_deg"), 25.0, 1e-9);
  EXPECT_NEAR(result->at("pile_height_m"), 20.0 * d - std::tan(25.0 * M_PI / 180.0) * 0.5 * d, 1e-12);
  auto h = SlabProfileHeights(s, options, {10.3 * d});
  ASSERT_TRUE(h.ok());
  // Bins centred within ±d̄ of 10.3 d̄: 9.5 and 10.5 d̄; their mean is the line at 10.0 d̄.
  EXPECT_NEAR(h->front(), 20.0 * d - std::tan(25.0 * M_PI / 180.0) * 10.0 * d, 1e-12);
}

TEST(SlabProfile, TwoSidedFoldsBothFlanks) {
  const double d = 1e-3;
  Snapshot s = Staircase(30.0, d, 60);
  const size_t n = s.particles.size();
  for (size_t i = 0; i < n; ++i) {  // mirror image on the other side of x = 0
    s.particles.ids.push_back(5000 + i);
    Eigen::Vector3d p = s.particles.positions[i];
    p.x() = -p.x();
    s.particles.positions.push_back(p);
    s.particles.radii.push_back(s.particles.radii[i]);
    s.particles.is_fixed.push_back(0);
  }
  SlabProfileOptions options;
  options.mean_diameter = d;
  options.two_sided = true;
  auto result = SlabScalarObservables(s, options);
  ASSERT_TRUE(result.ok()) << result.status();
  EXPECT_NEAR(result->at("angle_of_repose_deg"), 30.0, 1e-9);
}

TEST(SlabProfile, RejectsTooFewParticles) {
  Snapshot s;
  SlabProfileOptions options;
  options.mean_diameter = 1e-3;
  EXPECT_FALSE(SlabScalarObservables(s, options).ok());
}

}  // namespace
}  // namespace granular::sim2real
