#include "granular/sim/level_set_contacts.h"

#include <algorithm>
#include <cmath>

#include "granular/common/check.h"

namespace granular {
namespace {

constexpr uint64_t kDirectionBit = uint64_t{1} << 32;

// The pair's law scaled by the area weight w (kAreaWeighted), with the restitution damping
// resolved at the unscaled stiffness first so every spring and dashpot scales linearly in w.
PairParameters WeightedParameters(const PairParameters& params, double effective_mass,
                                  double weight) {
  PairParameters scaled = params;
  double gamma_n = params.absolute_normal_damping;
  if (gamma_n < 0.0) {
    gamma_n = params.restitution_damping_factor >= 0.0
                  ? params.restitution_damping_factor *
                        std::sqrt(effective_mass * params.normal_stiffness)
                  : NormalDampingFromRestitution(params.restitution, effective_mass,
                                                 params.normal_stiffness);
  }
  scaled.absolute_normal_damping = weight * gamma_n;
  scaled.normal_stiffness *= weight;
  scaled.tangential_stiffness *= weight;
  scaled.tangential_damping *= weight;
  return scaled;
}

// Velocity of body `b`'s material at `point`.
Eigen::Vector3d PointVelocity(const ContactBody& b, const Eigen::Vector3d& point) {
  return b.velocity + b.angular_velocity.cross(point - b.pose.position_W);
}

// Evaluates the shared Hooke/Coulomb law at one point and stores it in `record`.
void EvaluatePoint(const PairParameters& params, double effective_mass, double dt,
                   const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double overlap,
                   const Eigen::Vector3d& relative_velocity, LevelSetContactRecord* record) {
  const ContactGeometry geometry{normal, overlap, relative_velocity, effective_mass};
  const ContactForce force = HookeContactForce(params, geometry, dt, record->history);
  record->point = point;
  record->normal = normal;
  record->overlap = overlap;
  record->force = force.normal_force + force.tangential_force;
  record->elastic_energy =
      0.5 * params.normal_stiffness * overlap * overlap +
      0.5 * params.tangential_stiffness * record->history.tangential_displacement.squaredNorm();
}

// Scratch for the new record list of the per-node rules (one per thread; only its capacity
// carries over between calls, never its contents).
std::vector<LevelSetContactRecord>& FreshRecords() {
  thread_local std::vector<LevelSetContactRecord> fresh;
  fresh.clear();
  return fresh;
}

// History of `key` among `old` (sorted by key), advancing the merge cursor.
ContactHistory MatchHistory(const std::vector<LevelSetContactRecord>& old, uint64_t key,
                            size_t* cursor) {
  while (*cursor < old.size() && old[*cursor].key < key) ++*cursor;
  if (*cursor < old.size() && old[*cursor].key == key) return old[*cursor].history;
  return ContactHistory{};
}

}  // namespace

LevelSetContactResult LevelSetPairContact(const ContactBody& first, const ContactBody& second,
                                          const PairParameters& params, double effective_mass,
                                          double dt, const LevelSetContactSettings& settings,
                                          std::vector<LevelSetContactRecord>* records,
                                          std::vector<LevelSetContactPoint>* scratch,
                                          LevelSetNodeCache* node_cache) {
  GRANULAR_CHECK(first.shape != nullptr || second.shape != nullptr,
                 "LevelSetPairContact: a sphere-sphere pair belongs to the DEM kernel");
  LevelSetContactResult result;
  scratch->clear();
  const LevelSetContactRule rule = settings.options.rule;
  bool single_point = rule == LevelSetContactRule::kMaxPenetration;
  if (first.shape != nullptr && second.shape != nullptr) {
    DetectLevelSetContact(*first.shape, first.pose, *second.shape, second.pose, settings.options,
                          scratch, node_cache);
  } else {
    // LS body against a sphere: the level set at the sphere's centre.
    single_point = true;
    const bool sphere_is_first = first.shape == nullptr;
    const ContactBody& sphere = sphere_is_first ? first : second;
    const ContactBody& body = sphere_is_first ? second : first;
    const Eigen::Matrix3d rotation = body.pose.orientation_WB.toRotationMatrix();
    Eigen::Vector3d centre_B =
        rotation.transpose() * (sphere.pose.position_W - body.pose.position_W);
    if (body.shape->dimension == 2) centre_B.z() = 0.0;
    if (centre_B.norm() < body.shape->bounding_radius + sphere.radius) {
      Eigen::Vector3d gradient_B;
      const double phi = body.shape->level_set.ValueAndGradient(centre_B, &gradient_B);
      const double overlap = sphere.radius - phi;
      if (overlap > 0.0) {
        const double gradient_norm = gradient_B.norm();
        const Eigen::Vector3d outward_W =
            rotation * (gradient_norm > 0.0 ? Eigen::Vector3d(gradient_B / gradient_norm)
                                            : centre_B.normalized());
        LevelSetContactPoint point;
        point.overlap = overlap;
        point.normal_W = sphere_is_first ? outward_W : Eigen::Vector3d(-outward_W);
        // Midpoint of the overlap along the normal, as for two spheres.
        point.point_W = sphere.pose.position_W - (sphere.radius - 0.5 * overlap) * outward_W;
        scratch->push_back(point);
      }
    }
  }
  if (scratch->empty()) {
    records->clear();
    return result;
  }
  result.touching = true;
  if (single_point) {
    const LevelSetContactPoint& point = (*scratch)[0];
    if (records->size() != 1) {
      records->assign(1, LevelSetContactRecord{});
    }
    LevelSetContactRecord& record = (*records)[0];
    record.key = point.key;
    const Eigen::Vector3d relative_velocity =
        PointVelocity(first, point.point_W) - PointVelocity(second, point.point_W);
    EvaluatePoint(params, effective_mass, dt, point.point_W, point.normal_W, point.overlap,
                  relative_velocity, &record);
  } else {
    std::vector<LevelSetContactRecord>& fresh = FreshRecords();
    size_t cursor = 0;
    const bool weighted = rule == LevelSetContactRule::kAreaWeighted;
    for (const LevelSetContactPoint& point : *scratch) {
      LevelSetContactRecord record;
      record.key = point.key;
      record.history = MatchHistory(*records, point.key, &cursor);
      const Eigen::Vector3d relative_velocity =
          PointVelocity(first, point.point_W) - PointVelocity(second, point.point_W);
      EvaluatePoint(weighted ? WeightedParameters(params, effective_mass,
                                                  point.area / settings.reference_area)
                             : params,
                    effective_mass, dt, point.point_W, point.normal_W, point.overlap,
                    relative_velocity, &record);
      fresh.push_back(record);
    }
    records->swap(fresh);
  }
  for (const LevelSetContactRecord& record : *records) {
    result.force += record.force;
    result.torque_first += (record.point - first.pose.position_W).cross(record.force);
    result.torque_second -= (record.point - second.pose.position_W).cross(record.force);
    result.max_overlap = std::max(result.max_overlap, record.overlap);
  }
  return result;
}

LevelSetContactResult LevelSetWallContact(const ContactBody& body, const Wall& wall, double time,
                                          const PairParameters& params, double mass, double dt,
                                          const LevelSetContactSettings& settings,
                                          std::vector<LevelSetContactRecord>* records,
                                          LevelSetNodeCache* node_cache) {
  GRANULAR_CHECK(body.shape != nullptr, "LevelSetWallContact: needs a level-set body");
  LevelSetContactResult result;
  const Eigen::Vector3d& centre = body.pose.position_W;
  const WallProximity centre_proximity = wall.Proximity(centre);
  const double centre_distance = centre_proximity.distance;
  // Nodes lie within the bounding radius of the centre: a wall farther away cannot touch.
  if (!(centre_distance > 0.0) || centre_distance >= body.shape->bounding_radius) {
    records->clear();
    return result;
  }
  const bool plane = wall.shape() == WallShape::kPlane;
  // A static plane may keep the near nodes in `node_cache`: a node's plane distance changes by
  // at most |Δc| + ‖ΔR‖ r (r the bounding radius) as the body moves, so only the nodes whose
  // distance at the build that travel reaches are screened.
  const bool cached = plane && node_cache != nullptr && !wall.has_rotation() &&
                      !wall.has_translation() &&
                      settings.options.node_cache_margin_fraction > 0.0;
  double travel = 0.0;
  bool rebuild = false;
  if (cached) {
    const LevelSetNodeCache& cache = *node_cache;
    if (cache.valid) {
      travel = ((centre - cache.pose_first.position_W).norm() +
                RotationChangeBound(cache.pose_first.orientation_WB, body.pose.orientation_WB) *
                    body.shape->bounding_radius) *
               (1.0 + 1e-9);
    }
    rebuild = !cache.valid || !(travel < cache.margin);
    if (!rebuild && !cache.Reached(0, travel)) {
      records->clear();
      return result;
    }
  }
  const Eigen::Matrix3d rotation = body.pose.orientation_WB.toRotationMatrix();
  const SurfaceNodes& nodes = body.shape->surface_nodes;
  const LevelSetContactRule rule = settings.options.rule;
  auto relative_velocity_at = [&](const Eigen::Vector3d& point) -> Eigen::Vector3d {
    return PointVelocity(body, point) - wall.VelocityAt(point, time);
  };
  // A plane's signed distance is affine, d(c + R x_B) = d(c) + (Rᵀ n)·x_B, so the reach box
  // (level_set_shape.h) bounds every node's distance from below: no node can touch when the
  // box's lowest corner is in front. Surviving nodes are screened with that formula and the
  // wall's own Proximity() is evaluated only where it may be negative (the screen's margin
  // covers its rounding), so the contacts are those of the plain node loop.
  Eigen::Vector3d normal_B = Eigen::Vector3d::Zero();
  double screen_margin = 0.0;
  if (plane) {
    normal_B = rotation.transpose() * centre_proximity.normal;
    const Eigen::Vector3d& lo = body.shape->reach_box_min;
    const Eigen::Vector3d& hi = body.shape->reach_box_max;
    double lowest = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      lowest += normal_B[axis] * (normal_B[axis] >= 0.0 ? lo[axis] : hi[axis]);
    }
    constexpr double kScreenRelativeMargin = 1e-9;
    screen_margin =
        kScreenRelativeMargin * (centre.cwiseAbs().maxCoeff() + body.shape->bounding_radius);
    if (centre_distance + lowest > screen_margin) {
      records->clear();
      return result;
    }
  }
  // False when node z certainly does not touch the plane (always true for other walls).
  auto may_touch = [&](size_t z) {
    return !plane || centre_distance + normal_B.dot(nodes.positions[z]) <= screen_margin;
  };
  // The nodes that may touch, ascending.
  thread_local std::vector<int32_t> screened;
  screened.clear();
  if (cached) {
    LevelSetNodeCache& cache = *node_cache;
    if (rebuild) {
      cache.valid = true;
      cache.pose_first = body.pose;
      cache.margin = settings.options.node_cache_margin_fraction * body.shape->bounding_radius;
      ++cache.builds;
      travel = 0.0;
      cache.nodes[0].clear();
      for (size_t z = 0; z < nodes.size(); ++z) {
        const double clearance =
            centre_distance + normal_B.dot(nodes.positions[z]) - screen_margin;
        if (clearance <= cache.margin) {
          cache.nodes[0].push_back({clearance, -clearance, static_cast<int32_t>(z)});
        }
      }
      std::sort(cache.nodes[0].begin(), cache.nodes[0].end(), ClearanceOrder);
    }
    // The list runs deepest first. With kMaxPenetration a node whose overlap cannot exceed the
    // deepest one found (its overlap at the build plus the travel: a plane distance is
    // 1-Lipschitz) is not looked at; what could tie is.
    const bool deepest_only = rule == LevelSetContactRule::kMaxPenetration;
    double deepest_found = 0.0;
    for (const NodeClearance& entry : cache.nodes[0]) {
      if (entry.clearance > travel) break;
      if (!may_touch(entry.node)) continue;
      if (deepest_only) {
        if (entry.depth + travel < deepest_found) continue;
        const Eigen::Vector3d node_W = centre + rotation * nodes.positions[entry.node];
        deepest_found = std::max(deepest_found, -wall.Proximity(node_W).distance);
      }
      screened.push_back(entry.node);
    }
    std::sort(screened.begin(), screened.end());
  } else {
    for (size_t z = 0; z < nodes.size(); ++z) {
      if (may_touch(z)) screened.push_back(static_cast<int32_t>(z));
    }
  }
  if (rule == LevelSetContactRule::kMaxPenetration) {
    int deepest = -1;
    double deepest_overlap = 0.0;
    WallProximity deepest_proximity{};
    for (const int32_t z : screened) {
      const Eigen::Vector3d node_W = centre + rotation * nodes.positions[z];
      const WallProximity proximity = wall.Proximity(node_W);
      if (-proximity.distance > deepest_overlap) {
        deepest_overlap = -proximity.distance;
        deepest_proximity = proximity;
        deepest = z;
      }
    }
    if (deepest < 0) {
      records->clear();
      return result;
    }
    if (records->size() != 1) records->assign(1, LevelSetContactRecord{});
    LevelSetContactRecord& record = (*records)[0];
    record.key = static_cast<uint64_t>(deepest);
    EvaluatePoint(params, mass, dt, deepest_proximity.wall_point, deepest_proximity.normal,
                  deepest_overlap, relative_velocity_at(deepest_proximity.wall_point), &record);
  } else {
    std::vector<LevelSetContactRecord>& fresh = FreshRecords();
    size_t cursor = 0;
    const bool weighted = rule == LevelSetContactRule::kAreaWeighted;
    for (const int32_t z : screened) {
      const Eigen::Vector3d node_W = centre + rotation * nodes.positions[z];
      const WallProximity proximity = wall.Proximity(node_W);
      if (!(proximity.distance < 0.0)) continue;
      LevelSetContactRecord record;
      record.key = static_cast<uint64_t>(z);
      record.history = MatchHistory(*records, record.key, &cursor);
      // Only the body's surface is sampled against a wall, so the full area share applies.
      EvaluatePoint(
          weighted ? WeightedParameters(params, mass, nodes.areas[z] / settings.reference_area)
                   : params,
          mass, dt, proximity.wall_point, proximity.normal, -proximity.distance,
          relative_velocity_at(proximity.wall_point), &record);
      fresh.push_back(record);
    }
    records->swap(fresh);
  }
  for (const LevelSetContactRecord& record : *records) {
    result.force += record.force;
    result.torque_first += (record.point - centre).cross(record.force);
    result.max_overlap = std::max(result.max_overlap, record.overlap);
  }
  result.touching = !records->empty();
  return result;
}

void SwapLevelSetRecords(std::vector<LevelSetContactRecord>* records) {
  for (LevelSetContactRecord& record : *records) {
    record.key ^= kDirectionBit;
    record.normal = -record.normal;
    record.force = -record.force;
    record.history = record.history.SeenFromOtherBody();
  }
  std::sort(records->begin(), records->end(),
            [](const LevelSetContactRecord& a, const LevelSetContactRecord& b) {
              return a.key < b.key;
            });
}

}  // namespace granular
