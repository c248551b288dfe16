#include "analysis/coordination/coordination.h"

#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// A ring of N particles, each touching its two neighbours, plus one wall contact on particle 0:
// Z = 2 for all but particle 0 (Z = 3); ⟨Z⟩ = (2N + 1)/N.
Snapshot Ring(int n) {
  Snapshot snapshot;
  for (int i = 0; i < n; ++i) {
    snapshot.particles.ids.push_back(100 + i);
    snapshot.particles.positions.emplace_back(i * 1e-3, 0.0, 0.0);
    snapshot.particles.velocities.push_back(Eigen::Vector3d::Zero());
    snapshot.particles.radii.push_back(0.5e-3);
  }
  ContactFrame& c = snapshot.contacts;
  auto add = [&c](int64_t first, int64_t second) {
    c.first_ids.push_back(first);
    c.second_ids.push_back(second);
    c.wall_indices.push_back(second < 0 ? 0 : -1);
    c.points.push_back(Eigen::Vector3d::Zero());
    c.normals.push_back(Eigen::Vector3d::UnitX());
    c.normal_forces.push_back(Eigen::Vector3d::UnitX());
    c.tangential_forces.push_back(Eigen::Vector3d::Zero());
    c.branch_vectors.push_back(Eigen::Vector3d::UnitX());
  };
  for (int i = 0; i < n; ++i) add(100 + i, 100 + (i + 1) % n);
  add(100, -1);
  return snapshot;
}

TEST(CoordinationTest, RingWithOneWallContact) {
  const Snapshot snapshot = Ring(10);
  const std::vector<int> counts = ContactCountPerParticle(snapshot).value();
  EXPECT_EQ(counts[0], 3);
  EXPECT_EQ(counts[5], 2);
  EXPECT_DOUBLE_EQ(MeanCoordinationNumber(snapshot).value(), 21.0 / 10.0);
  CoordinationOptions no_walls;
  no_walls.filter.include_wall_contacts = false;
  EXPECT_DOUBLE_EQ(MeanCoordinationNumber(snapshot, no_walls).value(), 2.0);
}

TEST(CoordinationTest, RegionSelectionAndErrors) {
  Snapshot snapshot = Ring(10);
  CoordinationOptions options;
  Region region;
  region.center_F = Eigen::Vector3d(0.0, 0.0, 0.0);
  region.size_F = Eigen::Vector3d(1.5e-3, 1.0, 1.0);  // particle 0 only
  options.region = region;
  EXPECT_DOUBLE_EQ(MeanCoordinationNumber(snapshot, options).value(), 3.0);
  region.center_F.x() = -1.0;
  options.region = region;
  EXPECT_FALSE(MeanCoordinationNumber(snapshot, options).ok());
  snapshot.contacts.second_ids[0] = 999;  // unknown id
  EXPECT_EQ(ContactCountPerParticle(snapshot).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace granular::analysis
