#include "granular/boundary/wall.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kTolerance = 1e-15;  // exact geometry up to rounding of O(1e-3 m) values

TEST(WallTest, PlaneDistanceAndNormal) {
  const Wall wall = Wall::Plane(Eigen::Vector3d(0, 0, 1e-3), Eigen::Vector3d(0, 0, 2));
  const WallProximity p = wall.Proximity(Eigen::Vector3d(5e-3, 1e-3, 1.5e-3));
  EXPECT_NEAR(p.distance, 0.5e-3, kTolerance);
  EXPECT_NEAR((p.normal - Eigen::Vector3d::UnitZ()).norm(), 0.0, kTolerance);
}

TEST(WallTest, PlateFaceAndEdge) {
  const Wall plate = Wall::Plate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                 Eigen::Vector3d::UnitX(), 1e-3, 2e-3);
  const WallProximity over_face = plate.Proximity(Eigen::Vector3d(0.5e-3, 1e-3, 0.3e-3));
  EXPECT_NEAR(over_face.distance, 0.3e-3, kTolerance);
  // Beyond the +x edge by 0.3 mm and 0.4 mm above: distance 0.5 mm to the edge line.
  const WallProximity past_edge = plate.Proximity(Eigen::Vector3d(1.3e-3, 0, 0.4e-3));
  EXPECT_NEAR(past_edge.distance, 0.5e-3, kTolerance);
  EXPECT_NEAR(past_edge.normal.x(), 0.6, 1e-12);
  EXPECT_NEAR(past_edge.normal.z(), 0.8, 1e-12);
}

TEST(WallTest, TwoSidedPlatePushesFromBothFaces) {
  const Wall one_sided = Wall::Plate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                     Eigen::Vector3d::UnitX(), 1e-3, 2e-3);
  const Wall sheet = Wall::Plate(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                 Eigen::Vector3d::UnitX(), 1e-3, 2e-3, /*two_sided=*/true);
  const Eigen::Vector3d behind(0.5e-3, 1e-3, -0.3e-3);
  // One-sided, a point 0.3 mm behind the face reads as 0.3 mm inside it.
  EXPECT_NEAR(one_sided.Proximity(behind).distance, -0.3e-3, kTolerance);
  const WallProximity from_behind = sheet.Proximity(behind);
  EXPECT_NEAR(from_behind.distance, 0.3e-3, kTolerance);
  EXPECT_NEAR((from_behind.normal + Eigen::Vector3d::UnitZ()).norm(), 0.0, kTolerance);
  EXPECT_NEAR((from_behind.wall_point - Eigen::Vector3d(0.5e-3, 1e-3, 0)).norm(), 0.0, kTolerance);
  // In front and past an edge nothing changes.
  const Eigen::Vector3d in_front(0.5e-3, 1e-3, 0.3e-3), past_edge(1.3e-3, 0, -0.4e-3);
  EXPECT_EQ(sheet.Proximity(in_front).distance, one_sided.Proximity(in_front).distance);
  EXPECT_NEAR(sheet.Proximity(past_edge).distance, 0.5e-3, kTolerance);
  EXPECT_NEAR(sheet.Proximity(past_edge).normal.z(), -0.8, 1e-12);
}

TEST(WallTest, CylinderInsideAndRotationVelocity) {
  Wall drum = Wall::CylinderInside(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 0.1);
  const WallProximity p = drum.Proximity(Eigen::Vector3d(0.06, 0.01, -0.08));
  EXPECT_NEAR(p.distance, 0.0, 1e-15);  // r = 0.1 exactly
  EXPECT_NEAR(p.normal.x(), -0.6, 1e-12);
  EXPECT_NEAR(p.normal.z(), 0.8, 1e-12);
  PrescribedRotationMotion motion;
  motion.axis = Eigen::Vector3d::UnitY();
  motion.angular_speed = 0.2;
  drum.set_rotation(motion);
  // v = omega x r: |v| = omega * rho at the mantle.
  EXPECT_NEAR(drum.VelocityAt(Eigen::Vector3d(0.1, 0, 0), 1.0).norm(), 0.02, 1e-15);
}

TEST(WallTest, RotatingPlaneFollowsPrescribedAngle) {
  Wall wall = Wall::Plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  PrescribedRotationMotion motion;
  motion.axis = Eigen::Vector3d::UnitY();
  motion.angular_speed = M_PI / 2;  // a quarter turn per second
  wall.set_rotation(motion);
  wall.UpdatePose(1.0);
  // Unit z rotated by +90 deg about y is +x.
  const WallProximity p = wall.Proximity(Eigen::Vector3d(2e-3, 0, 0));
  EXPECT_NEAR(p.distance, 2e-3, 1e-15);
}

// A translating plane: displacement v (t − t0) after the start, zero before; the material
// velocity is v everywhere (exact kinematics, so only rounding of O(1e-3 m) values remains).
TEST(WallTest, TranslatingPlaneMovesAtPrescribedVelocity) {
  Wall wall = Wall::Plane(Eigen::Vector3d(0, 2e-3, 0), -Eigen::Vector3d::UnitY());
  PrescribedTranslationMotion motion;
  motion.velocity = Eigen::Vector3d(0, -1e-3, 0);  // [m/s]
  motion.start_time = 0.5;                          // [s]
  wall.set_translation(motion);
  const Eigen::Vector3d x(1e-3, 0.5e-3, 0);
  wall.UpdatePose(0.25);
  EXPECT_NEAR(wall.Proximity(x).distance, 1.5e-3, kTolerance);
  EXPECT_NEAR(wall.VelocityAt(x, 0.25).norm(), 0.0, kTolerance);
  wall.UpdatePose(1.5);  // moved down by 1 mm
  EXPECT_NEAR(wall.Proximity(x).distance, 0.5e-3, kTolerance);
  EXPECT_NEAR((wall.VelocityAt(x, 1.5) - motion.velocity).norm(), 0.0, kTolerance);
  EXPECT_NEAR((wall.Proximity(x).normal + Eigen::Vector3d::UnitY()).norm(), 0.0, kTolerance);
}

// Rotation and translation together: a material point follows x(t) = c + R(t)(x0 − c) + v t,
// so its velocity is v + ω × (x − c − v t); checked against a central difference of MovedPoint
// (step 1e-6 s: truncation O(ω³ |x| dt²) ~ 1e-15 m/s).
TEST(WallTest, RotatingAndTranslatingVelocityMatchesMotion) {
  Wall wall = Wall::Plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  PrescribedRotationMotion rotation;
  rotation.center = Eigen::Vector3d(1e-3, 0, 0);
  rotation.axis = Eigen::Vector3d::UnitZ();
  rotation.angular_speed = 2.0;  // [rad/s]
  wall.set_rotation(rotation);
  PrescribedTranslationMotion translation;
  translation.velocity = Eigen::Vector3d(3e-3, -1e-3, 2e-3);
  wall.set_translation(translation);
  const Eigen::Vector3d x0(2e-3, 1e-3, 0);
  const double t = 0.3, dt = 1e-6;
  const Eigen::Vector3d x = wall.MovedPoint(x0, t);
  const Eigen::Vector3d numeric =
      (wall.MovedPoint(x0, t + dt) - wall.MovedPoint(x0, t - dt)) / (2.0 * dt);
  EXPECT_NEAR((wall.VelocityAt(x, t) - numeric).norm(), 0.0, 1e-9);
}

// The motion evaluated once (as the engine moves a drum's glued beads) is the motion
// evaluated per point, bit for bit, and turns a point by the prescribed angle: a quarter turn
// about z through (1, 0, 0) mm takes (2, 0, 0) mm to (1, 1, 0) mm.
TEST(WallTest, MotionAtIsMovedPointAndVelocityAt) {
  Wall wall = Wall::Plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  PrescribedRotationMotion rotation;
  rotation.center = Eigen::Vector3d(1e-3, 0, 0);
  rotation.axis = Eigen::Vector3d::UnitZ();
  rotation.angular_speed = M_PI / 2;  // a quarter turn per second
  wall.set_rotation(rotation);
  const RigidMotionAt motion = wall.MotionAt(1.0);
  const Eigen::Vector3d x0(2e-3, 0, 0);
  const Eigen::Vector3d x = motion.MovedPoint(x0);
  EXPECT_NEAR((x - Eigen::Vector3d(1e-3, 1e-3, 0)).norm(), 0.0, kTolerance);
  EXPECT_EQ(x, wall.MovedPoint(x0, 1.0));
  EXPECT_EQ(motion.VelocityAt(x), wall.VelocityAt(x, 1.0));
  PrescribedTranslationMotion translation;
  translation.velocity = Eigen::Vector3d(3e-3, -1e-3, 2e-3);
  wall.set_translation(translation);
  const RigidMotionAt both = wall.MotionAt(0.3);
  EXPECT_EQ(both.MovedPoint(x0), wall.MovedPoint(x0, 0.3));
  EXPECT_EQ(both.VelocityAt(x), wall.VelocityAt(x, 0.3));
}

Wall Turning(Wall wall, const Eigen::Vector3d& center, const Eigen::Vector3d& axis) {
  PrescribedRotationMotion motion;
  motion.center = center;
  motion.axis = axis;
  motion.angular_speed = 1.0;  // [rad/s]
  wall.set_rotation(motion);
  return wall;
}

Wall Sliding(Wall wall, const Eigen::Vector3d& velocity) {
  PrescribedTranslationMotion motion;
  motion.velocity = velocity;
  wall.set_translation(motion);
  return wall;
}

// Which motions leave a surface in place (the engine then skips walls out of reach, as it
// does static ones). Over a turn and a slide, the distance of a fixed point to every wall
// called invariant must not change, and to every other one it must.
TEST(WallTest, SurfaceInvariantUnderMotionIsExactlyTheMotionsThatKeepDistances) {
  const Eigen::Vector3d probe(1e-3, 2e-3, 3e-3);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ(), origin = Eigen::Vector3d::Zero();
  const Eigen::Vector3d off(0, 1e-3, 0);
  const Wall plane = Wall::Plane(origin, z);
  const Wall mantle = Wall::CylinderInside(origin, x, 0.01);
  const Wall plate = Wall::Plate(origin, z, x, 5e-3, 5e-3);
  struct Case {
    const char* name;
    Wall wall;
    bool invariant;
  };
  const std::vector<Case> cases = {
      {"static plane", plane, true},
      {"static plate", plate, true},
      {"plane turning about its normal, off-centre", Turning(plane, off, z), true},
      {"plane turning about an in-plane axis", Turning(plane, off, x), false},
      {"plane sliding within itself", Sliding(plane, Eigen::Vector3d(1e-3, 2e-3, 0)), true},
      {"plane moving along its normal", Sliding(plane, 1e-3 * z), false},
      {"drum end wall turning and sliding within", Sliding(Turning(plane, off, z), 1e-3 * x), true},
      {"mantle turning about its axis", Turning(mantle, 4e-3 * x, x), true},
      {"mantle turning about a parallel axis", Turning(mantle, off, x), false},
      {"mantle turning about a crossing axis", Turning(mantle, origin, y), false},
      {"mantle sliding along its axis", Sliding(mantle, 2e-3 * x), true},
      {"mantle sliding across its axis", Sliding(mantle, 2e-3 * y), false},
      {"plate turning about its normal", Turning(plate, 6e-3 * x, z), false},
      {"plate sliding within its plane", Sliding(plate, 4e-3 * x), false},
  };
  for (const Case& c : cases) {
    Wall wall = c.wall;
    EXPECT_EQ(wall.SurfaceInvariantUnderMotion(), c.invariant) << c.name;
    wall.UpdatePose(0.0);
    const double before = wall.Proximity(probe).distance;
    double largest_change = 0.0;
    for (const double time : {0.4, 1.3, 2.9}) {
      wall.UpdatePose(time);
      largest_change = std::max(largest_change, std::abs(wall.Proximity(probe).distance - before));
    }
    if (c.invariant) {
      EXPECT_LT(largest_change, 1e-15) << c.name;
    } else {
      EXPECT_GT(largest_change, 1e-5) << c.name;  // the probe is millimetres from each wall
    }
  }
}

}  // namespace
}  // namespace granular
