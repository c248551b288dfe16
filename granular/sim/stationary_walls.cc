#include "granular/sim/stationary_walls.h"

#include <cmath>

#include "granular/sim/proto_vector.h"

namespace granular {

std::vector<Eigen::Hyperplane<double, 3>> StationaryPlaneWalls(const proto::Study& study) {
  // Normals and axes are unit vectors on input; a rotation axis this close to ±normal is
  // "about the normal".
  constexpr double kAlong = 1.0 - 1e-9;
  std::vector<Eigen::Hyperplane<double, 3>> planes;
  for (const proto::Wall& wall : study.walls()) {
    if (!wall.has_plane() || wall.has_translation() || wall.remove_at_time_s() > 0.0) continue;
    const Eigen::Vector3d normal = ToEigen(wall.plane().normal());
    if (!(normal.norm() > 0.0)) continue;
    const Eigen::Vector3d n = normal.normalized();
    if (wall.has_rotation() && wall.rotation().angular_speed_deg_per_s() != 0.0) {
      const Eigen::Vector3d axis = ToEigen(wall.rotation().axis());
      if (!(axis.norm() > 0.0) || std::abs(axis.normalized().dot(n)) < kAlong) continue;
    }
    planes.emplace_back(n, ToEigen(wall.plane().point_m()));
  }
  return planes;
}

}  // namespace granular
