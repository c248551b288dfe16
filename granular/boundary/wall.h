// wall.h -- rigid walls: planes, finite plates and the inside of a cylinder, optionally turning
// about an axis at a prescribed rate (the rotating drum). SI units, world frame.
#ifndef GRANULAR_BOUNDARY_WALL_H_
#define GRANULAR_BOUNDARY_WALL_H_

#include <string>

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace granular {

enum class WallShape { kPlane, kPlate, kCylinderInside };

struct PrescribedRotationMotion {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   // unit
  double angular_speed = 0.0;                         // [rad/s]
  double start_time = 0.0;                            // [s]

  double AngleAt(double time) const {
    return time > start_time ? angular_speed * (time - start_time) : 0.0;
  }
  // At rest up to and at start_time, as the angle: a motion started at the instant a stage
  // starts (start_stage) is then the run with that absolute start_time, bit for bit.
  double SpeedAt(double time) const { return time > start_time ? angular_speed : 0.0; }
  Eigen::Matrix3d RotationAt(double time) const {
    return Eigen::AngleAxisd(AngleAt(time), axis).toRotationMatrix();
  }
};

// Translation at a constant velocity from `start_time` (a displacement-controlled platen, thesis
// Appendix A): the wall is displaced by velocity (t − start_time) for t > start_time. Combined
// with a rotation, the wall is first turned about the rotation's (fixed) centre, then translated.
struct PrescribedTranslationMotion {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s]
  double start_time = 0.0;                              // [s]

  Eigen::Vector3d DisplacementAt(double time) const {
    return time > start_time ? Eigen::Vector3d(velocity * (time - start_time))
                             : Eigen::Vector3d::Zero();
  }
  Eigen::Vector3d VelocityAt(double time) const {
    return time > start_time ? velocity : Eigen::Vector3d::Zero();  // as SpeedAt
  }
};

// A wall's prescribed motion evaluated at one time, so that moving many points with it (the
// glued beads of a turning drum) costs one rotation matrix per step instead of one per point.
// Rotation about `center` first, then translation. Wall::MovedPoint and Wall::VelocityAt are
// this map's, so both routes give the same bits.
struct RigidMotionAt {
  bool rotates = false;
  bool translates = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();                // rotation centre, time 0 [m]
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();          // [m]
  Eigen::Vector3d translation_velocity = Eigen::Vector3d::Zero();  // [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // [rad/s]

  // Where a point that was at `x0` at time 0 is now [m].
  Eigen::Vector3d MovedPoint(const Eigen::Vector3d& x0) const {
    Eigen::Vector3d x = x0;
    if (rotates) x = center + rotation * (x0 - center);
    if (translates) x += displacement;
    return x;
  }
  // Velocity of the moving material at the point `x` [m/s].
  Eigen::Vector3d VelocityAt(const Eigen::Vector3d& x) const {
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    if (translates) velocity = translation_velocity;
    if (!rotates) return velocity;
    // The rotation centre travels with the translation: x − c(t), c(t) = c + displacement.
    const Eigen::Vector3d center_now =
        translates ? Eigen::Vector3d(center + displacement) : center;
    return velocity + angular_velocity.cross(x - center_now);
  }
};

// Where a sphere centre stands relative to a wall.
struct WallProximity {
  double distance;              // centre to surface along `normal` [m]
  Eigen::Vector3d normal;       // unit, from the wall towards the particle centre
  Eigen::Vector3d wall_point;   // closest point of the wall surface [m]
};

class Wall {
 public:
  static Wall Plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);
  // two_sided: particles behind the face see it as a face too (proto::PlateWall.two_sided).
  static Wall Plate(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                    const Eigen::Vector3d& edge_direction, double half_length, double half_width,
                    bool two_sided = false);
  static Wall CylinderInside(const Eigen::Vector3d& axis_point, const Eigen::Vector3d& axis,
                             double radius);

  void set_rotation(const PrescribedRotationMotion& motion) {
    rotation_ = motion;
    has_rotation_ = true;
  }
  bool has_rotation() const { return has_rotation_; }
  const PrescribedRotationMotion& rotation() const { return rotation_; }

  void set_translation(const PrescribedTranslationMotion& motion) {
    translation_ = motion;
    has_translation_ = true;
  }
  bool has_translation() const { return has_translation_; }
  const PrescribedTranslationMotion& translation() const { return translation_; }
  // The prescribed motion at `time` (the identity for a wall that does not move).
  RigidMotionAt MotionAt(double time) const;
  // Where the prescribed motion takes a point that was at `x0` at time 0 [m].
  Eigen::Vector3d MovedPoint(const Eigen::Vector3d& x0, double time) const {
    return MotionAt(time).MovedPoint(x0);
  }
  // True when the motion maps the surface onto itself, so that only the wall's material moves
  // and every distance to the surface stays what it was: no motion, a cylinder turning about
  // its own axis or sliding along it, a plane turning about an axis along its normal or
  // sliding within itself (a drum's mantle and end walls, a shear cell's sliding platen).
  // A plate's edges move with any motion.
  bool SurfaceInvariantUnderMotion() const;

  // Moves the wall to its pose at `time` (walls without prescribed motion stay put).
  void UpdatePose(double time);

  // Proximity of a point to the wall in its current pose.
  WallProximity Proximity(const Eigen::Vector3d& x) const;

  // Velocity of the wall material at a point [m/s].
  Eigen::Vector3d VelocityAt(const Eigen::Vector3d& x, double time) const;
  Eigen::Vector3d AngularVelocity(double time) const;

  WallShape shape() const { return shape_; }

 private:
  // MotionAt without the rotation matrix (and its trigonometry): all a velocity needs.
  RigidMotionAt VelocityFieldAt(double time) const;

  WallShape shape_ = WallShape::kPlane;
  // Reference pose (time 0) and current pose.
  Eigen::Vector3d point0_, normal0_, edge0_;
  Eigen::Vector3d point_, normal_, edge_;
  double half_length_ = 0.0, half_width_ = 0.0, radius_ = 0.0;
  bool two_sided_ = false;
  PrescribedRotationMotion rotation_;
  bool has_rotation_ = false;
  PrescribedTranslationMotion translation_;
  bool has_translation_ = false;
};

}  // namespace granular

#endif  // GRANULAR_BOUNDARY_WALL_H_
