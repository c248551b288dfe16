// level_set_contact.h -- LS-DEM contact detection between two level-set particles (thesis §2.2,
// Fig. 2.1b, eq. 2.5-2.6 and Appendix A eq. A.2).
//
// Master-slave: every surface node of the master, mapped into the slave's body frame, is tested
// against the slave's level set; φ_s(x) < 0 means the node penetrates by d = −φ_s(x). With
// `both_directions` the roles are then swapped, so neither particle's surface is privileged.
// The result is a list of contact points; the force law is applied by the caller (shared with the
// DEM engine: Hooke f_n = k_n d n with a Coulomb-capped tangential spring, hooke_contact.h).
//
// Rules for which points are returned and how they are weighted:
//   kSumOverNodes    every penetrating node (eq. 2.5-2.6): the total force grows with the node
//                    count at fixed overlap, the mesh dependence of Appendix A.
//   kMaxPenetration  only the node of largest d over both directions (eq. A.2, the thesis's
//                    choice): mesh-independent for disks, and → DEM as nodes are refined; with
//                    sparse nodes d underestimates the true overlap by up to ≈ R α² (α = half the
//                    angular node spacing) because no node may sit where the overlap is deepest.
//   kAreaWeighted    every penetrating node with its surface-area share A_z (surface_nodes.h),
//                    halved when both directions are sampled (both surfaces sample the same
//                    contact patch); a pressure-like law f_z = k_p d_z A_z n_z [k_p in Pa/m] then
//                    integrates k_p d over the patch and converges under node refinement.
//
// Conventions (as hooke_contact.h and io/snapshot.h): the normal points from `second` towards
// `first`; a force k d n acts on `first` and its reaction on `second`. SI units; 2D shapes use the
// z = 0 plane and poses rotating about z.
#ifndef GRANULAR_CONTACT_LEVEL_SET_CONTACT_H_
#define GRANULAR_CONTACT_LEVEL_SET_CONTACT_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/geometry/level_set_shape.h"

namespace granular {

// Body frame B of a particle (origin at its centroid, principal axes) in the world W.
struct Pose {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();                // centroid [m]
  Eigen::Quaterniond orientation_WB = Eigen::Quaterniond::Identity();  // body -> world
};

enum class LevelSetContactRule { kSumOverNodes, kMaxPenetration, kAreaWeighted };

struct LevelSetContactOptions {
  LevelSetContactRule rule = LevelSetContactRule::kMaxPenetration;
  bool both_directions = true;
  // Margin of the per-pair node lists (LevelSetNodeCache) as a fraction of the smaller bounding
  // radius: larger keeps more nodes per list, smaller rebuilds the lists more often. Affects
  // only the cost, never the points.
  double node_cache_margin_fraction = 0.05;
};

struct LevelSetContactPoint {
  // Midpoint of the overlap along the normal: the penetrating node moved by d/2 towards the
  // slave's surface [m], world frame.
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  // Unit normal, from `second` towards `first`: the slave's outward ∇φ at the node (negated when
  // the node belongs to `second`), world frame.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitX();
  double overlap = 0.0;  // d = −φ_slave(node) > 0 [m]
  // kAreaWeighted: the force weight A_z [m²] (2D: [m], per unit thickness), already halved when
  // both directions are sampled. Other rules: the node's area share, for information.
  double area = 0.0;
  // Stable per node for a given (first, second) ordering: (direction << 32) | node index, with
  // direction 0 for nodes of `first` and 1 for nodes of `second`. Use (pair, key) to keep
  // per-node tangential history with kSumOverNodes; with kMaxPenetration the key changes when
  // another node becomes the deepest.
  uint64_t key = 0;
};

// A surface node with, at the list's build, a lower bound on how far it must travel relative to
// the other body (or wall) before it can penetrate, and its overlap then (−φ, or minus the wall
// distance; < 0 when apart) [m]. The overlap now is at most `depth` + L × travel.
struct NodeClearance {
  double clearance = 0.0;
  double depth = 0.0;
  int32_t node = 0;
};

// The order of a node list: ascending clearance, then descending depth (deepest first), then
// node index (a deterministic order for ties).
inline bool ClearanceOrder(const NodeClearance& a, const NodeClearance& b) {
  if (a.clearance != b.clearance) return a.clearance < b.clearance;
  if (a.depth != b.depth) return a.depth > b.depth;
  return a.node < b.node;
}

// What one pair's last full search learnt about where each node is, so that while the bodies
// have moved little since, only the nodes that may have reached the other body are tested (the
// temporal coherence of a Verlet list, applied to surface nodes). Each listed node carries its
// clearance at the build: the largest of its distances to the other's reach box and bounding
// sphere and φ/L (L the level set's Lipschitz bound). A node is tested once a bound on the
// travel of every node since the build reaches its clearance; nodes with a clearance above
// `margin` are not listed, and the lists are rebuilt when the travel bound reaches `margin`.
// The points returned are therefore exactly those of the full search. Holds no results, so
// dropping it (a neighbour-list rebuild, a restart) changes nothing but the cost.
struct LevelSetNodeCache {
  bool valid = false;
  Pose pose_first;   // poses at the build
  Pose pose_second;
  double margin = 0.0;                  // [m] node travel the lists stay valid for
  // Per direction (0: nodes of `first`), in ClearanceOrder.
  std::vector<NodeClearance> nodes[2];
  int64_t builds = 0;                   // full searches so far (for tests and statistics)

  // True when `travel` has reached the clearance of some listed node of `direction`.
  bool Reached(int direction, double travel) const {
    return !nodes[direction].empty() && !(nodes[direction].front().clearance > travel);
  }
};

// True when `cache` alone proves that no node of the pair penetrates at these poses (lists valid,
// travel below the margin and short of every listed clearance): DetectLevelSetContact with it
// would return no point. Lets a caller skip assembling the pair's state.
bool NodeCacheRulesOutContact(const LevelSetNodeCache& cache, const LevelSetShape& first,
                              const Pose& pose_first, const LevelSetShape& second,
                              const Pose& pose_second, const LevelSetContactOptions& options);

// An upper bound of ‖R(q) − R(q0)‖ (operator norm, = 2 sin(θ/2) for the rotation θ between the
// two orientations): a body-frame point at radius r has moved at most that times r.
double RotationChangeBound(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q);

// Bounding-sphere test used for early rejection: false when the centres are farther apart than
// the sum of the bounding radii, in which case no node can penetrate (level_set_shape.h).
bool BoundingSpheresOverlap(const LevelSetShape& first, const Pose& pose_first,
                            const LevelSetShape& second, const Pose& pose_second);

// Clears `points` and fills it per `options.rule`; returns the number of points (0: no contact).
// Early rejection, all exact (the points are those of a plain loop over every node, in key
// order): bounding spheres, then the oriented reach boxes (level_set_shape.h) of the pair; per
// direction, node clusters whose bounding sphere misses the slave's reach box or bounding
// sphere, then per node the reach box and bounding sphere before the level-set lookup.
// With `cache` (kept by the caller per pair, poses in one consistent frame) the node lists of the
// last full search are reused while they are valid (LevelSetNodeCache); the full search inflates
// its tests by `options.node_cache_margin_fraction` times the smaller bounding radius.
int DetectLevelSetContact(const LevelSetShape& first, const Pose& pose_first,
                          const LevelSetShape& second, const Pose& pose_second,
                          const LevelSetContactOptions& options,
                          std::vector<LevelSetContactPoint>* points,
                          LevelSetNodeCache* cache = nullptr);

// Key helpers.
inline uint64_t LevelSetContactKey(int direction, int node) {
  return (static_cast<uint64_t>(direction) << 32) | static_cast<uint32_t>(node);
}

}  // namespace granular

#endif  // GRANULAR_CONTACT_LEVEL_SET_CONTACT_H_
