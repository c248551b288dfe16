#include "granular/boundary/wall.h"

#include <algorithm>
#include <cmath>

namespace granular {

Wall Wall::Plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  Wall wall;
  wall.shape_ = WallShape::kPlane;
  wall.point0_ = wall.point_ = point;
  wall.normal0_ = wall.normal_ = normal.normalized();
  wall.edge0_ = wall.edge_ = Eigen::Vector3d::Zero();
  return wall;
}

Wall Wall::Plate(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                 const Eigen::Vector3d& edge_direction, double half_length, double half_width,
                 bool two_sided) {
  Wall wall = Plane(center, normal);
  wall.shape_ = WallShape::kPlate;
  const Eigen::Vector3d edge =
      (edge_direction - edge_direction.dot(wall.normal_) * wall.normal_).normalized();
  wall.edge0_ = wall.edge_ = edge;
  wall.half_length_ = half_length;
  wall.half_width_ = half_width;
  wall.two_sided_ = two_sided;
  return wall;
}

Wall Wall::CylinderInside(const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis,
                          double radius) {
  Wall wall = Plane(axis_point, axis);  // normal_ holds the axis direction
  wall.shape_ = WallShape::kCylinderInside;
  wall.radius_ = radius;
  return wall;
}

RigidMotionAt Wall::VelocityFieldAt(double time) const {
  RigidMotionAt motion;
  motion.rotates = has_rotation_;
  motion.translates = has_translation_;
  if (has_rotation_) {
    motion.center = rotation_.center;
    motion.angular_velocity = AngularVelocity(time);
  }
  if (has_translation_) {
    motion.displacement = translation_.DisplacementAt(time);
    motion.translation_velocity = translation_.VelocityAt(time);
  }
  return motion;
}

RigidMotionAt Wall::MotionAt(double time) const {
  RigidMotionAt motion = VelocityFieldAt(time);
  if (has_rotation_) motion.rotation = rotation_.RotationAt(time);
  return motion;
}

bool Wall::SurfaceInvariantUnderMotion() const {
  // Directions within 1e-12 rad of the invariant ones: the surface then wobbles by at most
  // 1e-12 of its size, far below any neighbour skin.
  constexpr double kParallelTolerance = 1e-12;
  const bool turns = has_rotation_ && rotation_.angular_speed != 0.0;
  const bool slides = has_translation_ && translation_.velocity.squaredNorm() > 0.0;
  if (!turns && !slides) return true;
  if (shape_ == WallShape::kPlate) return false;
  // normal0_ is the plane's normal or the cylinder's axis.
  const bool axis_along_normal =
      !turns || rotation_.axis.normalized().cross(normal0_).norm() <= kParallelTolerance;
  const Eigen::Vector3d& velocity = translation_.velocity;
  const double slide_tolerance = kParallelTolerance * velocity.norm();
  if (shape_ == WallShape::kPlane) {
    return axis_along_normal && (!slides || std::abs(velocity.dot(normal0_)) <= slide_tolerance);
  }
  // A cylinder turns about its own axis (its centre on that axis) and slides along it.
  const Eigen::Vector3d offset = rotation_.center - point0_;
  const bool centre_on_axis =
      !turns || (offset - offset.dot(normal0_) * normal0_).norm() <= kParallelTolerance * radius_;
  return axis_along_normal && centre_on_axis &&
         (!slides || velocity.cross(normal0_).norm() <= slide_tolerance);
}

void Wall::UpdatePose(double time) {
  if (!has_rotation_ && !has_translation_) return;
  const RigidMotionAt motion = MotionAt(time);
  point_ = motion.MovedPoint(point0_);
  if (has_rotation_) {
    normal_ = motion.rotation * normal0_;
    edge_ = motion.rotation * edge0_;
  }
}

WallProximity Wall::Proximity(const Eigen::Vector3d& x) const {
  WallProximity result;
  switch (shape_) {
    case WallShape::kPlane: {
      result.distance = (x - point_).dot(normal_);
      result.normal = normal_;
      result.wall_point = x - result.distance * normal_;
      return result;
    }
    case WallShape::kPlate: {
      const Eigen::Vector3d offset = x - point_;
      const Eigen::Vector3d width_direction = normal_.cross(edge_);
      const double along = std::clamp(offset.dot(edge_), -half_length_, half_length_);
      const double across = std::clamp(offset.dot(width_direction), -half_width_, half_width_);
      result.wall_point = point_ + along * edge_ + across * width_direction;
      const Eigen::Vector3d to_centre = x - result.wall_point;
      const double height = offset.dot(normal_);
      const double distance = to_centre.norm();
      // Over the face the contact is with the face; past an edge, with the edge line.
      if (distance <= std::abs(height) * (1.0 + 1e-12) || distance == 0.0) {
        const bool behind = two_sided_ && height < 0.0;
        result.distance = behind ? -height : height;
        result.normal = behind ? Eigen::Vector3d(-normal_) : normal_;
      } else {
        result.distance = distance;
        result.normal = to_centre / distance;
      }
      return result;
    }
    case WallShape::kCylinderInside: {
      const Eigen::Vector3d offset = x - point_;
      const Eigen::Vector3d radial = offset - offset.dot(normal_) * normal_;
      const double rho = radial.norm();
      // On the axis every direction is equally far; pick one deterministically.
      const Eigen::Vector3d outward =
          rho > 0.0 ? Eigen::Vector3d(radial / rho) : normal_.unitOrthogonal();
      result.distance = radius_ - rho;
      result.normal = -outward;
      result.wall_point = x + result.distance * outward;
      return result;
    }
  }
  return result;
}

Eigen::Vector3d Wall::AngularVelocity(double time) const {
  if (!has_rotation_) return Eigen::Vector3d::Zero();
  return rotation_.SpeedAt(time) * rotation_.axis;
}

Eigen::Vector3d Wall::VelocityAt(const Eigen::Vector3d& x, double time) const {
  return VelocityFieldAt(time).VelocityAt(x);
}

}  // namespace granular
