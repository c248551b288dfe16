#include "analysis/region/region.h"

#include <cmath>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Round-off of a handful of 3x3 products of O(1) numbers.
constexpr double kRoundOff = 1e-12;

Frame RotatedFrame(double angle) {
  Frame frame;
  frame.origin_W = Eigen::Vector3d(1.0, 2.0, 3.0);
  frame.rotation_WF = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return frame;
}

TEST(RegionTest, PositionRoundTripsThroughFrame) {
  const Frame frame = RotatedFrame(0.3);
  const Eigen::Vector3d p_F(0.1, -0.2, 0.5);
  const Eigen::Vector3d p_W = frame.origin_W + frame.rotation_WF * p_F;
  EXPECT_LT((frame.PositionInFrame(p_W) - p_F).norm(), kRoundOff);
}

TEST(RegionTest, RotatingFrameRemovesRigidRotation) {
  Frame frame;
  frame.angular_velocity_W = Eigen::Vector3d(0.0, 0.0, 2.0);  // [rad/s]
  const Eigen::Vector3d p_W(0.5, 0.0, 0.0);
  const Eigen::Vector3d rigid_velocity_W = frame.angular_velocity_W.cross(p_W);
  EXPECT_LT(frame.VelocityInFrame(p_W, rigid_velocity_W).norm(), kRoundOff);
}

TEST(RegionTest, ContainsAndMeasure) {
  Region region;
  region.frame = RotatedFrame(0.5 * kPi);  // frame x = world -z, frame z = world x
  region.center_F = Eigen::Vector3d::Zero();
  region.size_F = Eigen::Vector3d(2.0, 4.0, 6.0);
  EXPECT_TRUE(region.Contains(region.frame.origin_W + Eigen::Vector3d(2.9, 1.9, 0.9)));
  EXPECT_FALSE(region.Contains(region.frame.origin_W + Eigen::Vector3d(0.0, 0.0, 1.1)));
  EXPECT_DOUBLE_EQ(region.Measure(3), 48.0);
  EXPECT_DOUBLE_EQ(region.Measure(2), 8.0);
  EXPECT_TRUE(ValidateRegion(region, 3).ok());
  region.size_F.z() = 0.0;
  EXPECT_FALSE(ValidateRegion(region, 3).ok());
  EXPECT_TRUE(ValidateRegion(region, 2).ok());
}

TEST(RegionTest, FrameFromAxesRejectsLeftHandedAxes) {
  EXPECT_TRUE(FrameFromAxes(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                            Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())
                  .ok());
  EXPECT_FALSE(FrameFromAxes(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(),
                             Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())
                   .ok());
  EXPECT_FALSE(ValidateFrame(Frame{Eigen::Vector3d::Zero(), 2.0 * Eigen::Matrix3d::Identity(),
                                   Eigen::Vector3d::Zero()})
                   .ok());
}

TEST(RegionTest, ContactFilterDropsWallAndFixedContacts) {
  Snapshot snapshot;
  snapshot.particles.ids = {10, 11, 12};
  snapshot.particles.positions.assign(3, Eigen::Vector3d::Zero());
  snapshot.particles.velocities.assign(3, Eigen::Vector3d::Zero());
  snapshot.particles.radii.assign(3, 1.0);
  snapshot.particles.is_fixed = {0, 0, 1};
  ContactFrame& c = snapshot.contacts;
  c.first_ids = {10, 10, 11};
  c.second_ids = {11, -1, 12};
  c.wall_indices = {-1, 0, -1};
  c.points.assign(3, Eigen::Vector3d::Zero());
  c.normals.assign(3, Eigen::Vector3d::UnitX());
  c.normal_forces.assign(3, Eigen::Vector3d::UnitX());
  c.tangential_forces.assign(3, Eigen::Vector3d::Zero());
  c.branch_vectors.assign(3, Eigen::Vector3d::UnitX());
  ASSERT_TRUE(ValidateSnapshotArrays(snapshot).ok());
  Region region;
  region.size_F = Eigen::Vector3d::Constant(1.0);
  EXPECT_EQ(ContactsInRegion(snapshot, region).value().size(), 3u);
  ContactFilter filter;
  filter.include_wall_contacts = false;
  filter.include_fixed_particle_contacts = false;
  const std::vector<int> selected = ContactsInRegion(snapshot, region, filter).value();
  ASSERT_EQ(selected.size(), 1u);
  EXPECT_EQ(selected[0], 0);
  EXPECT_EQ(ParticlesInRegion(snapshot, region).size(), 2u);
  EXPECT_EQ(ParticlesInRegion(snapshot, region, /*include_fixed=*/true).size(), 3u);
}

}  // namespace
}  // namespace granular::analysis
