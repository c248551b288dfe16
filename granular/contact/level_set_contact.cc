#include "granular/contact/level_set_contact.h"

#include <algorithm>
#include <cmath>

#include "granular/common/check.h"

namespace granular {
namespace {

// Relative inflation of the rejection volumes, so rounding never rejects a node or a pair that
// the exact test would keep.
constexpr double kRelativeSlack = 1e-9;

// True when `x` lies in the closed box [lo, hi] (in 2D lo.z = hi.z = x.z = 0).
inline bool InBox(const Eigen::Vector3d& x, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return x.x() >= lo.x() && x.x() <= hi.x() && x.y() >= lo.y() && x.y() <= hi.y() &&
         x.z() >= lo.z() && x.z() <= hi.z();
}

// Tests the nodes of `master` against the level set of `slave`; appends every penetrating node.
// `master_is_first` sets the normal's sign (from second towards first) and the key direction.
// Nodes outside the slave's reach box or bounding sphere cannot penetrate (level_set_shape.h)
// and are skipped without a lookup; the gradient is evaluated for penetrating nodes only.
void NodesAgainstLevelSet(const LevelSetShape& master, const Pose& pose_master,
                          const Eigen::Matrix3d& r_master, const LevelSetShape& slave,
                          const Pose& pose_slave, const Eigen::Matrix3d& r_slave,
                          bool master_is_first, double area_factor,
                          std::vector<LevelSetContactPoint>* points) {
  // Node positions in the slave's frame: x_S = R_sᵀ (p_m + R_m x_M − p_s).
  const Eigen::Matrix3d r_slave_master = r_slave.transpose() * r_master;
  const Eigen::Vector3d offset_S =
      r_slave.transpose() * (pose_master.position_W - pose_slave.position_W);
  const double radius_sq = slave.bounding_radius * slave.bounding_radius;
  const Eigen::Vector3d& box_lo = slave.reach_box_min;
  const Eigen::Vector3d& box_hi = slave.reach_box_max;
  const SurfaceNodes& nodes = master.surface_nodes;
  const int direction = master_is_first ? 0 : 1;
  const bool flat = slave.dimension == 2;
  // Candidate nodes: all of them, or those of the clusters whose bounding sphere reaches the
  // slave's reach box and bounding sphere (the slack keeps rounding from dropping a node the
  // per-node tests would keep).
  thread_local std::vector<int32_t> candidates;
  candidates.clear();
  if (master.cluster_begin.empty()) {
    for (size_t z = 0; z < nodes.size(); ++z) candidates.push_back(static_cast<int32_t>(z));
  } else {
    const double slack = kRelativeSlack * slave.bounding_radius;
    const int clusters = static_cast<int>(master.cluster_centre.size());
    for (int c = 0; c < clusters; ++c) {
      Eigen::Vector3d centre_S = offset_S + r_slave_master * master.cluster_centre[c];
      if (flat) centre_S.z() = 0.0;
      const double rho = master.cluster_radius[c] + slack;
      const Eigen::Vector3d excess =
          (box_lo - centre_S).cwiseMax(centre_S - box_hi).cwiseMax(Eigen::Vector3d::Zero());
      if (excess.squaredNorm() > rho * rho) continue;
      const double reach = slave.bounding_radius + rho;
      if (centre_S.squaredNorm() > reach * reach) continue;
      candidates.insert(candidates.end(), master.cluster_nodes.begin() + master.cluster_begin[c],
                        master.cluster_nodes.begin() + master.cluster_begin[c + 1]);
    }
  }
  for (const int32_t z : candidates) {
    Eigen::Vector3d x_S = offset_S + r_slave_master * nodes.positions[z];
    if (flat) x_S.z() = 0.0;
    if (!InBox(x_S, box_lo, box_hi)) continue;
    if (x_S.squaredNorm() > radius_sq) continue;
    Eigen::Vector3d gradient_S;
    const double phi = slave.level_set.ValueAndGradientIfNegative(x_S, &gradient_S);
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
    point.key = LevelSetContactKey(direction, z);
    points->push_back(point);
  }
}

// Separating-axis test of the two reach boxes (oriented boxes in the world; Gottschalk, Lin &
// Manocha 1996, "OBBTree", 15 axes). False only when an axis separates them, in which case no
// node of either body can reach the other's negative region. The boxes are inflated by a
// relative 1e-9 so rounding never separates boxes that touch.
bool ReachBoxesOverlap(const LevelSetShape& a, const Pose& pose_a, const Eigen::Matrix3d& r_a,
                       const LevelSetShape& b, const Pose& pose_b, const Eigen::Matrix3d& r_b) {
  const Eigen::Vector3d half_a = 0.5 * (a.reach_box_max - a.reach_box_min);
  const Eigen::Vector3d half_b = 0.5 * (b.reach_box_max - b.reach_box_min);
  const double slack = kRelativeSlack * (half_a.maxCoeff() + half_b.maxCoeff());
  const Eigen::Vector3d ea = half_a.array() + slack;
  const Eigen::Vector3d eb = half_b.array() + slack;
  const Eigen::Vector3d centre_a =
      pose_a.position_W + r_a * (0.5 * (a.reach_box_max + a.reach_box_min));
  const Eigen::Vector3d centre_b =
      pose_b.position_W + r_b * (0.5 * (b.reach_box_max + b.reach_box_min));
  // B's axes and centre in A's frame.
  const Eigen::Matrix3d r = r_a.transpose() * r_b;
  const Eigen::Vector3d t = r_a.transpose() * (centre_b - centre_a);
  Eigen::Matrix3d abs_r = r.cwiseAbs();
  abs_r.array() += 1e-12;  // parallel edges: keeps the cross-product axes conservative
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > ea[i] + abs_r.row(i).dot(eb)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(r.col(j))) > abs_r.col(j).dot(ea) + eb[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double distance = std::abs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      const double reach = ea[i1] * abs_r(i2, j) + ea[i2] * abs_r(i1, j) +
                           eb[j1] * abs_r(i, j2) + eb[j2] * abs_r(i, j1);
      if (distance > reach) return false;
    }
  }
  return true;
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
  const Eigen::Matrix3d r_first = pose_first.orientation_WB.toRotationMatrix();
  const Eigen::Matrix3d r_second = pose_second.orientation_WB.toRotationMatrix();
  if (!ReachBoxesOverlap(first, pose_first, r_first, second, pose_second, r_second)) return 0;
  const double area_factor =
      options.rule == LevelSetContactRule::kAreaWeighted && options.both_directions ? 0.5 : 1.0;
  NodesAgainstLevelSet(first, pose_first, r_first, second, pose_second, r_second,
                       /*master_is_first=*/true, area_factor, points);
  if (options.both_directions) {
    NodesAgainstLevelSet(second, pose_second, r_second, first, pose_first, r_first,
                         /*master_is_first=*/false, area_factor, points);
  }
  // Clusters visit nodes out of index order; restore it (direction, then node), so the points
  // come out as a plain node loop gives them (the records' merge needs them sorted by key).
  if (points->size() > 1) {
    std::sort(points->begin(), points->end(),
              [](const LevelSetContactPoint& a, const LevelSetContactPoint& b) {
                return a.key < b.key;
              });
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
