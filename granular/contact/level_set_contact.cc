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

// A master's nodes in the slave's body frame: x_S = R_sᵀ (p_m + R_m x_M − p_s) = offset_S +
// r_slave_master x_M (z dropped for 2D slaves).
struct DirectionFrame {
  Eigen::Matrix3d r_slave_master;
  Eigen::Vector3d offset_S;
  bool flat = false;

  Eigen::Vector3d ToSlave(const Eigen::Vector3d& x_M) const {
    Eigen::Vector3d x_S = offset_S + r_slave_master * x_M;
    if (flat) x_S.z() = 0.0;
    return x_S;
  }
};

DirectionFrame MakeDirectionFrame(const Pose& pose_master, const Eigen::Matrix3d& r_master,
                                  const LevelSetShape& slave, const Pose& pose_slave,
                                  const Eigen::Matrix3d& r_slave) {
  DirectionFrame frame;
  frame.r_slave_master = r_slave.transpose() * r_master;
  frame.offset_S = r_slave.transpose() * (pose_master.position_W - pose_slave.position_W);
  frame.flat = slave.dimension == 2;
  return frame;
}

// Appends to `candidates` the master's nodes that may come within `margin` of the slave's reach
// box and bounding sphere: all of them, or those of the clusters whose bounding sphere reaches
// that far (the slack keeps rounding from dropping a node the per-node tests would keep).
void GatherCandidates(const LevelSetShape& master, const LevelSetShape& slave,
                      const DirectionFrame& frame, double margin,
                      std::vector<int32_t>* candidates) {
  const SurfaceNodes& nodes = master.surface_nodes;
  if (master.cluster_begin.empty()) {
    for (size_t z = 0; z < nodes.size(); ++z) candidates->push_back(static_cast<int32_t>(z));
    return;
  }
  const Eigen::Vector3d& box_lo = slave.reach_box_min;
  const Eigen::Vector3d& box_hi = slave.reach_box_max;
  const double slack = kRelativeSlack * slave.bounding_radius;
  const int clusters = static_cast<int>(master.cluster_centre.size());
  for (int c = 0; c < clusters; ++c) {
    const Eigen::Vector3d centre_S = frame.ToSlave(master.cluster_centre[c]);
    const double rho = master.cluster_radius[c] + slack + margin;
    const Eigen::Vector3d excess =
        (box_lo - centre_S).cwiseMax(centre_S - box_hi).cwiseMax(Eigen::Vector3d::Zero());
    if (excess.squaredNorm() > rho * rho) continue;
    const double reach = slave.bounding_radius + rho;
    if (centre_S.squaredNorm() > reach * reach) continue;
    candidates->insert(candidates->end(), master.cluster_nodes.begin() + master.cluster_begin[c],
                       master.cluster_nodes.begin() + master.cluster_begin[c + 1]);
  }
}

// Lists in `list` the candidates whose clearance (LevelSetNodeCache) is at most `margin`,
// ascending by clearance (then node). Any other node must travel more than `margin` relative to
// the slave before it can penetrate.
void ListNearNodes(const LevelSetShape& master, const LevelSetShape& slave,
                   const DirectionFrame& frame, double margin,
                   const std::vector<int32_t>& candidates, std::vector<NodeClearance>* list) {
  list->clear();
  // Rounding of positions and φ at the build and later is far below this.
  const double slack = kRelativeSlack * slave.bounding_radius;
  const double inverse_lipschitz = 1.0 / slave.level_set.lipschitz_bound();
  for (const int32_t z : candidates) {
    const Eigen::Vector3d x_S = frame.ToSlave(master.surface_nodes.positions[z]);
    const double box_distance = (slave.reach_box_min - x_S)
                                    .cwiseMax(x_S - slave.reach_box_max)
                                    .cwiseMax(Eigen::Vector3d::Zero())
                                    .norm();
    double clearance = std::max(box_distance, x_S.norm() - slave.bounding_radius);
    if (clearance - slack > margin) continue;
    const double phi = slave.level_set.Value(x_S);
    clearance = std::max(clearance, phi * inverse_lipschitz) - slack;
    if (clearance > margin) continue;
    list->push_back({clearance, -phi, z});
  }
  std::sort(list->begin(), list->end(), ClearanceOrder);
}

// Tests node z of `master` against the level set of `slave`; appends it when it penetrates.
// `master_is_first` sets the normal's sign (from second towards first) and the key direction.
// Nodes outside the slave's reach box or bounding sphere cannot penetrate (level_set_shape.h)
// and are skipped without a lookup; the gradient is evaluated for penetrating nodes only.
inline void TestNode(const LevelSetShape& master, const LevelSetShape& slave,
                     const Pose& pose_slave, const Eigen::Matrix3d& r_slave,
                     const DirectionFrame& frame, int32_t z, bool master_is_first,
                     double area_factor, std::vector<LevelSetContactPoint>* points) {
  const Eigen::Vector3d x_S = frame.ToSlave(master.surface_nodes.positions[z]);
  if (!InBox(x_S, slave.reach_box_min, slave.reach_box_max)) return;
  if (x_S.squaredNorm() > slave.bounding_radius * slave.bounding_radius) return;
  Eigen::Vector3d gradient_S;
  const double phi = slave.level_set.ValueAndGradientIfNegative(x_S, &gradient_S);
  if (!(phi < 0.0)) return;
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
  point.area = area_factor * master.surface_nodes.areas[z];
  point.key = LevelSetContactKey(master_is_first ? 0 : 1, z);
  points->push_back(point);
}

// A bound on how far any node has moved relative to the other body since the build (rounding
// included). For the nodes of a (radius r_a) in b's frame, x = R_bᵀ (p_a − p_b + R_a x_a)
// changes by at most |Δ(p_a − p_b)| + ‖ΔR_a‖ r_a + ‖ΔR_b‖ (|p_a − p_b|₀ + r_a), and
// symmetrically.
double TravelSinceBuild(const LevelSetNodeCache& cache, const LevelSetShape& first,
                        const Pose& pose_first, const LevelSetShape& second,
                        const Pose& pose_second) {
  const Eigen::Vector3d separation_then =
      cache.pose_first.position_W - cache.pose_second.position_W;
  const double shift =
      (pose_first.position_W - pose_second.position_W - separation_then).norm();
  const double distance_then = separation_then.norm();
  const double turn_first =
      RotationChangeBound(cache.pose_first.orientation_WB, pose_first.orientation_WB);
  const double turn_second =
      RotationChangeBound(cache.pose_second.orientation_WB, pose_second.orientation_WB);
  const double r1 = first.bounding_radius, r2 = second.bounding_radius;
  const double travel = shift + std::max(turn_first * r1 + turn_second * (distance_then + r1),
                                         turn_second * r2 + turn_first * (distance_then + r2));
  return travel * (1.0 + 1e-9);
}

// Separating-axis test of the two reach boxes (oriented boxes in the world; Gottschalk, Lin &
// Manocha 1996, "OBBTree", 15 axes). False only when an axis separates them, in which case no
// node of either body can reach the other's negative region. The boxes are inflated by a
// relative 1e-9 so rounding never separates boxes that touch.
// With `inflation_a` > 0, a's box is grown by it on every side: false then means the boxes are
// farther apart than `inflation_a`.
bool ReachBoxesOverlap(const LevelSetShape& a, const Pose& pose_a, const Eigen::Matrix3d& r_a,
                       const LevelSetShape& b, const Pose& pose_b, const Eigen::Matrix3d& r_b,
                       double inflation_a = 0.0) {
  const Eigen::Vector3d half_a = 0.5 * (a.reach_box_max - a.reach_box_min);
  const Eigen::Vector3d half_b = 0.5 * (b.reach_box_max - b.reach_box_min);
  const double slack = kRelativeSlack * (half_a.maxCoeff() + half_b.maxCoeff());
  const Eigen::Vector3d ea = half_a.array() + slack + inflation_a;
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

bool NodeCacheRulesOutContact(const LevelSetNodeCache& cache, const LevelSetShape& first,
                              const Pose& pose_first, const LevelSetShape& second,
                              const Pose& pose_second, const LevelSetContactOptions& options) {
  if (!cache.valid || !(options.node_cache_margin_fraction > 0.0)) return false;
  const double travel = TravelSinceBuild(cache, first, pose_first, second, pose_second);
  return travel < cache.margin && !cache.Reached(0, travel) && !cache.Reached(1, travel);
}

double RotationChangeBound(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q) {
  const double c = std::abs(q0.dot(q)) / std::sqrt(q0.squaredNorm() * q.squaredNorm());
  // Covers the cancellation in 1 − c² when θ is tiny (an error of ~1e-16 in c).
  constexpr double kAngleSlack = 1e-7;
  return 2.0 * std::sqrt(std::max(0.0, 1.0 - c * c)) + kAngleSlack;
}

bool BoundingSpheresOverlap(const LevelSetShape& first, const Pose& pose_first,
                            const LevelSetShape& second, const Pose& pose_second) {
  const double reach = first.bounding_radius + second.bounding_radius;
  return (pose_first.position_W - pose_second.position_W).squaredNorm() <= reach * reach;
}

int DetectLevelSetContact(const LevelSetShape& first, const Pose& pose_first,
                          const LevelSetShape& second, const Pose& pose_second,
                          const LevelSetContactOptions& options,
                          std::vector<LevelSetContactPoint>* points, LevelSetNodeCache* cache) {
  GRANULAR_CHECK(points != nullptr);
  GRANULAR_CHECK(first.dimension == second.dimension,
                 "DetectLevelSetContact: 2D and 3D shapes cannot touch");
  points->clear();
  if (!BoundingSpheresOverlap(first, pose_first, second, pose_second)) return 0;
  const bool cached = cache != nullptr && options.node_cache_margin_fraction > 0.0;
  double travel = 0.0;
  bool rebuild = false;
  if (cached) {
    travel = cache->valid ? TravelSinceBuild(*cache, first, pose_first, second, pose_second) : 0.0;
    rebuild = !cache->valid || !(travel < cache->margin);
    // Most listed pairs of a resting pile: no node can have reached the other body yet.
    if (!rebuild && !cache->Reached(0, travel) && !cache->Reached(1, travel)) return 0;
  }
  const Eigen::Matrix3d r_first = pose_first.orientation_WB.toRotationMatrix();
  const Eigen::Matrix3d r_second = pose_second.orientation_WB.toRotationMatrix();
  const double area_factor =
      options.rule == LevelSetContactRule::kAreaWeighted && options.both_directions ? 0.5 : 1.0;
  // A direction whose list the travel has not reached needs no frame (cached path).
  const bool need_first_in_second = !cached || rebuild || cache->Reached(0, travel);
  const bool need_second_in_first = !cached || rebuild || cache->Reached(1, travel);
  const DirectionFrame first_in_second =
      need_first_in_second
          ? MakeDirectionFrame(pose_first, r_first, second, pose_second, r_second)
          : DirectionFrame{};
  const DirectionFrame second_in_first =
      need_second_in_first
          ? MakeDirectionFrame(pose_second, r_second, first, pose_first, r_first)
          : DirectionFrame{};
  thread_local std::vector<int32_t> candidates;
  if (cached) {
    if (rebuild) {
      // Full search with every test widened by the margin.
      const double margin = options.node_cache_margin_fraction *
                            std::min(first.bounding_radius, second.bounding_radius);
      cache->valid = true;
      cache->pose_first = pose_first;
      cache->pose_second = pose_second;
      cache->margin = margin;
      ++cache->builds;
      travel = 0.0;
      cache->nodes[0].clear();
      cache->nodes[1].clear();
      if (ReachBoxesOverlap(first, pose_first, r_first, second, pose_second, r_second, margin)) {
        candidates.clear();
        GatherCandidates(first, second, first_in_second, margin, &candidates);
        ListNearNodes(first, second, first_in_second, margin, candidates, &cache->nodes[0]);
        if (options.both_directions) {
          candidates.clear();
          GatherCandidates(second, first, second_in_first, margin, &candidates);
          ListNearNodes(second, first, second_in_first, margin, candidates, &cache->nodes[1]);
        }
      }
    }
    // Only nodes whose clearance the travel has reached can penetrate. With kMaxPenetration a
    // node whose overlap cannot exceed the deepest one found (depth at the build + L × travel)
    // is not looked at; one that could tie is. The lists run deepest first.
    const bool deepest_only = options.rule == LevelSetContactRule::kMaxPenetration;
    double deepest_found = 0.0;
    auto test_list = [&](const std::vector<NodeClearance>& list, const LevelSetShape& master,
                         const LevelSetShape& slave, const Pose& pose_slave,
                         const Eigen::Matrix3d& r_slave, const DirectionFrame& frame,
                         bool master_is_first) {
      const double reach = slave.level_set.lipschitz_bound() * travel +
                           kRelativeSlack * slave.bounding_radius;
      for (const NodeClearance& entry : list) {
        if (entry.clearance > travel) break;
        if (deepest_only && entry.depth + reach < deepest_found) continue;
        const size_t before = points->size();
        TestNode(master, slave, pose_slave, r_slave, frame, entry.node, master_is_first,
                 area_factor, points);
        if (points->size() > before) {
          deepest_found = std::max(deepest_found, points->back().overlap);
        }
      }
    };
    test_list(cache->nodes[0], first, second, pose_second, r_second, first_in_second, true);
    test_list(cache->nodes[1], second, first, pose_first, r_first, second_in_first, false);
  } else {
    if (!ReachBoxesOverlap(first, pose_first, r_first, second, pose_second, r_second)) return 0;
    candidates.clear();
    GatherCandidates(first, second, first_in_second, 0.0, &candidates);
    for (const int32_t z : candidates) {
      TestNode(first, second, pose_second, r_second, first_in_second, z,
               /*master_is_first=*/true, area_factor, points);
    }
    if (options.both_directions) {
      candidates.clear();
      GatherCandidates(second, first, second_in_first, 0.0, &candidates);
      for (const int32_t z : candidates) {
        TestNode(second, first, pose_first, r_first, second_in_first, z,
                 /*master_is_first=*/false, area_factor, points);
      }
    }
  }
  // Clusters and clearance lists visit nodes out of index order; restore it (direction, then
  // node), so the points come out as a plain node loop gives them (the records' merge needs
  // them sorted by key).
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
