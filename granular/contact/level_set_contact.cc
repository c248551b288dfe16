#include "granular/contact/level_set_contact.h"

#include "granular/common/check.h"

namespace granular {
namespace {

// Tests the nodes of `master` against the level set of `slave`; appends every penetrating node.
// `master_is_first` sets the normal's sign (from second towards first) and the key direction.
void NodesAgainstLevelSet(const LevelSetShape& master, const Pose& pose_master,
                          const LevelSetShape& slave, const Pose& pose_slave, bool master_is_first,
                          double area_factor, std::vector<LevelSetContactPoint>* points) {
  const Eigen::Matrix3d r_master = pose_master.orientation_WB.toRotationMatrix();
  const Eigen::Matrix3d r_slave = pose_slave.orientation_WB.toRotationMatrix();
  // Node positions in the slave's frame: x_S = R_sᵀ (p_m + R_m x_M − p_s).
  const Eigen::Matrix3d r_slave_master = r_slave.transpose() * r_master;
  const Eigen::Vector3d offset_S =
      r_slave.transpose() * (pose_master.position_W - pose_slave.position_W);
  const double radius_sq = slave.bounding_radius * slave.bounding_radius;
  const SurfaceNodes& nodes = master.surface_nodes;
  const int direction = master_is_first ? 0 : 1;
  for (size_t z = 0; z < nodes.size(); ++z) {
    Eigen::Vector3d x_S = offset_S + r_slave_master * nodes.positions[z];
    if (slave.dimension == 2) x_S.z() = 0.0;
    if (x_S.squaredNorm() > radius_sq) continue;
    Eigen::Vector3d gradient_S;
    const double phi = slave.level_set.ValueAndGradient(x_S, &gradient_S);
    if (!(phi < 0.0)) continue;
    const double gradient_norm = gradient_S.norm();
    // A vanishing interpolated gradient only occurs on a medial point deep inside the slave;
    // fall back to the centre-to-node direction there.
    const Eigen::Vector3d n_S =
        gradient_norm > 0.0 ? Eigen::Vector3d(gradient_S / gradient_norm) : x_S.normalized();
    const Eigen::Vector3d n_W = r_slave * n_S;  // outward from the slave
    LevelSetContactPoint point;
    point.overlap = -phi;
    point.normal_W = master_is_first ? n_W : Eigen::Vector3d(-n_W);
    point.point_W = pose_slave.position_W + r_slave * x_S + 0.5 * point.overlap * n_W;
    point.area = area_factor * nodes.areas[z];
    point.key = LevelSetContactKey(direction, static_cast<int>(z));
    points->push_back(point);
  }
}

}  // namespace

bool BoundingSpheresOverlap(const LevelSetShape& first, const Pose& pose_first,
                            const LevelSetShape& second, const Pose& pose_second) {
  const double reach = first.bounding_radius + second.bounding_radius;
  return (pose_first.position_W - pose_second.position_W).squaredNorm() <= reach * reach;
}

int DetectLevelSetContact(const LevelSetShape& first, const Pose& pose_first,
                          const LevelSetShape& second, const Pose& pose_second,
                          const LevelSetContactOptions& options,
                          std::vector<LevelSetContactPoint>* points) {
  GRANULAR_CHECK(points != nullptr);
  GRANULAR_CHECK(first.dimension == second.dimension,
                 "DetectLevelSetContact: 2D and 3D shapes cannot touch");
  points->clear();
  if (!BoundingSpheresOverlap(first, pose_first, second, pose_second)) return 0;
  const double area_factor =
      options.rule == LevelSetContactRule::kAreaWeighted && options.both_directions ? 0.5 : 1.0;
  NodesAgainstLevelSet(first, pose_first, second, pose_second, /*master_is_first=*/true,
                       area_factor, points);
  if (options.both_directions) {
    NodesAgainstLevelSet(second, pose_second, first, pose_first, /*master_is_first=*/false,
                         area_factor, points);
  }
  if (options.rule == LevelSetContactRule::kMaxPenetration && points->size() > 1) {
    // Eq. A.2: keep only the deepest node (the first one found on ties, for determinism).
    size_t deepest = 0;
    for (size_t p = 1; p < points->size(); ++p) {
      if ((*points)[p].overlap > (*points)[deepest].overlap) deepest = p;
    }
    const LevelSetContactPoint kept = (*points)[deepest];
    points->assign(1, kept);
  }
  return static_cast<int>(points->size());
}

}  // namespace granular
