#include "granular/sim/stationary_walls.h"

#include "gtest/gtest.h"

namespace granular {
namespace {

proto::Wall* AddPlane(proto::Study& study, const Eigen::Vector3d& normal, double x) {
  proto::Wall* wall = study.add_walls();
  wall->mutable_plane()->mutable_point_m()->set_x(x);
  wall->mutable_plane()->mutable_normal()->set_x(normal.x());
  wall->mutable_plane()->mutable_normal()->set_y(normal.y());
  wall->mutable_plane()->mutable_normal()->set_z(normal.z());
  return wall;
}

TEST(StationaryWallsTest, PlanesThatStayPutWithUnitNormals) {
  proto::Study study;
  AddPlane(study, Eigen::Vector3d(2.0, 0.0, 0.0), 0.0);
  // A drum's front glass: turning with the drum about its own normal, so it stays put.
  proto::Wall* front = AddPlane(study, -Eigen::Vector3d::UnitX(), 0.012);
  front->mutable_rotation()->mutable_axis()->set_x(1.0);
  front->mutable_rotation()->set_angular_speed_deg_per_s(14.0);
  study.add_walls()->mutable_cylinder();  // not a plane
  const std::vector<Eigen::Hyperplane<double, 3>> planes = StationaryPlaneWalls(study);
  ASSERT_EQ(planes.size(), 2u);
  EXPECT_EQ(planes[0].normal(), Eigen::Vector3d::UnitX());
  EXPECT_EQ(planes[0].offset(), 0.0);
  EXPECT_EQ(planes[1].normal(), -Eigen::Vector3d::UnitX());
  EXPECT_EQ(planes[1].signedDistance(Eigen::Vector3d(0.012, 0.3, -0.4)), 0.0);
}

TEST(StationaryWallsTest, PlanesThatMoveAreLeftOut) {
  for (int change = 0; change < 4; ++change) {
    proto::Study study;
    proto::Wall* wall = AddPlane(study, -Eigen::Vector3d::UnitX(), 0.012);
    if (change == 0) wall->mutable_translation()->mutable_velocity_m_per_s()->set_x(0.01);
    if (change == 1) wall->set_remove_at_time_s(1.0);
    if (change == 2) {  // turning about an axis across its normal: it sweeps through the box
      wall->mutable_rotation()->mutable_axis()->set_z(1.0);
      wall->mutable_rotation()->set_angular_speed_deg_per_s(14.0);
    }
    if (change == 3) wall->mutable_plane()->mutable_normal()->set_x(0.0);  // no normal at all
    EXPECT_TRUE(StationaryPlaneWalls(study).empty()) << change;
  }
  // A rotation at zero speed does not move it.
  proto::Study still;
  AddPlane(still, Eigen::Vector3d::UnitX(), 0.0)->mutable_rotation()->mutable_axis()->set_z(1.0);
  EXPECT_EQ(StationaryPlaneWalls(still).size(), 1u);
}

}  // namespace
}  // namespace granular
