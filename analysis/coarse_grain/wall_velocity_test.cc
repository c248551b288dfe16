#include "analysis/coarse_grain/wall_velocity.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kDiameter = 1.125e-3;  // [m]

// Particles on a line of depths; v_y = a·exp(−z/λ) near the wall at x = 0; particles 3 d̄ from
// the wall move with 10× that and must be ignored. Two snapshots with ±10 % velocity give a
// mean equal to the profile and a temporal spread of 0.1·sqrt(2)·v (sample sd of two values).
TEST(WallVelocityTest, BandAveragesOfNearWallParticles) {
  const double amplitude = 0.05, decay = 4.0 * kDiameter;
  std::vector<Snapshot> snapshots;
  for (const double factor : {0.9, 1.1}) {
    Snapshot snapshot;
    int64_t id = 0;
    for (int k = 0; k <= 20; ++k) {
      for (const double y : {-5 * kDiameter, 0.0, 5 * kDiameter}) {
        for (const double x : {0.5 * kDiameter, 3.0 * kDiameter}) {
          const double z = k * kDiameter;
          const double speed = amplitude * std::exp(-z / decay) * (x < kDiameter ? 1.0 : 10.0);
          snapshot.particles.ids.push_back(id++);
          snapshot.particles.positions.emplace_back(x, y, z);
          snapshot.particles.velocities.emplace_back(0.0, factor * speed, 0.0);
          snapshot.particles.radii.push_back(0.5 * kDiameter);
        }
      }
    }
    snapshots.push_back(snapshot);
  }
  // Bands of height 1.5 d̄ (instead of 2 d̄) hold exactly one layer of particles each.
  WallBandOptions options = DefaultWallBands(Frame{}, Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::UnitX(), kDiameter, 10 * kDiameter);
  options.band_height_z = 1.5 * kDiameter;
  const std::vector<WallBandVelocity> profile = NearWallVelocityProfile(snapshots, options).value();
  ASSERT_EQ(profile.size(), 11u);
  for (const WallBandVelocity& band : profile) {
    const double expected = amplitude * std::exp(-band.z / decay);
    EXPECT_EQ(band.sample_count, 6);  // 3 y positions × 2 snapshots, wall particles only
    EXPECT_NEAR(*band.mean_downstream_velocity, expected, 1e-12);
    EXPECT_NEAR(*band.temporal_spread, 0.1 * std::sqrt(2.0) * expected, 1e-12);
  }
  EXPECT_FALSE(NearWallVelocityProfile({}, options).ok());
}

}  // namespace
}  // namespace granular::analysis
