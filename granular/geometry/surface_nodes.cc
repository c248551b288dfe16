#include "granular/geometry/surface_nodes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "granular/common/check.h"
#include "granular/common/constants.h"
#include "granular/geometry/mass_properties.h"

namespace granular {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Newton projection onto φ = 0 stops at |φ| below this fraction of a cell: far below the O(h²)
// interpolation error, so the node is on the interpolated surface for all purposes.
constexpr double kProjectionToleranceCells = 1e-10;
constexpr int kProjectionIterations = 20;
// Ray marching step for RayNodes3d, in cells: a quarter cell resolves every sign change of the
// (piecewise trilinear) interpolant that spans more than a quarter cell along the ray.
constexpr double kRayStepCells = 0.25;
constexpr int kBisectionIterations = 60;
// Smoothed-delta half-width used for area shares; matches MassPropertiesOptions' default so the
// shares sum to MassProperties::surface_area.
constexpr double kAreaSmoothingCells = 1.5;

Eigen::Vector3d FibonacciDirection(int i, int count) {
  const double z = 1.0 - (2.0 * i + 1.0) / count;
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double azimuth = i * kPi * (3.0 - std::sqrt(5.0));
  return Eigen::Vector3d(rho * std::cos(azimuth), rho * std::sin(azimuth), z);
}

// Distance along the unit direction u from p (inside the box) to the box boundary.
double DistanceToBoxExit(const LevelSet& level_set, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& u) {
  const Eigen::Vector3d lo = level_set.origin(), hi = level_set.upper_corner();
  double t_exit = kInf;
  for (int axis = 0; axis < 3; ++axis) {
    if (u[axis] > 0) t_exit = std::min(t_exit, (hi[axis] - p[axis]) / u[axis]);
    if (u[axis] < 0) t_exit = std::min(t_exit, (lo[axis] - p[axis]) / u[axis]);
  }
  return t_exit;
}

}  // namespace

bool ProjectOntoSurface(const LevelSet& level_set, double tolerance, int max_iterations,
                        Eigen::Vector3d* p_B) {
  for (int iteration = 0; iteration <= max_iterations; ++iteration) {
    Eigen::Vector3d gradient;
    const double phi = level_set.ValueAndGradient(*p_B, &gradient);
    if (std::abs(phi) < tolerance) return true;
    if (iteration == max_iterations) break;
    const double g2 = gradient.squaredNorm();
    if (!(g2 > 0.0)) return false;
    *p_B -= phi * gradient / g2;
  }
  return false;
}

void AssignAreaShares(const LevelSet& level_set, double smoothing_width_cells,
                      SurfaceNodes* nodes) {
  GRANULAR_CHECK(!nodes->positions.empty());
  const double h = level_set.spacing();
  const double epsilon = smoothing_width_cells * h;
  const int d = level_set.dimension();
  const double cell_measure = d == 2 ? h * h : h * h * h;
  const Eigen::Vector3i& n = level_set.counts();

  // Surface points carrying the delta measure.
  std::vector<std::pair<Eigen::Vector3d, double>> samples;
  double total = 0.0;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const double phi = level_set.NodeValue(i, j, k);
        if (phi < -epsilon || phi > epsilon) continue;
        const Eigen::Vector3d gradient = level_set.NodeGradient(i, j, k);
        const double g = gradient.norm();
        const double weight = SmoothedDelta(phi, epsilon) * g * cell_measure;
        if (!(weight > 0.0)) continue;
        samples.emplace_back(level_set.NodePosition(i, j, k) - phi * gradient / (g * g), weight);
        total += weight;
      }
    }
  }
  // Bucket the nodes at about twice their typical spacing so a nearest-node query scans a few
  // buckets.
  const size_t count = nodes->positions.size();
  const double typical_spacing =
      d == 2 ? total / count : std::sqrt(total / static_cast<double>(count));
  const double bucket = std::max(h, 2.0 * typical_spacing);
  auto bucket_of = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor((p.x() - level_set.origin().x()) / bucket)),
                           static_cast<int>(std::floor((p.y() - level_set.origin().y()) / bucket)),
                           d == 2 ? 0
                                  : static_cast<int>(std::floor(
                                        (p.z() - level_set.origin().z()) / bucket)));
  };
  auto key_of = [](const Eigen::Vector3i& b) {
    return (static_cast<int64_t>(b.x() + (1 << 20)) << 42) |
           (static_cast<int64_t>(b.y() + (1 << 20)) << 21) | static_cast<int64_t>(b.z() + (1 << 20));
  };
  std::unordered_map<int64_t, std::vector<int>> buckets;
  for (size_t node = 0; node < count; ++node) {
    buckets[key_of(bucket_of(nodes->positions[node]))].push_back(static_cast<int>(node));
  }
  nodes->areas.assign(count, 0.0);
  for (const auto& [point, weight] : samples) {
    const Eigen::Vector3i center = bucket_of(point);
    int best = -1;
    double best_sq = kInf;
    // Scan rings of buckets until the ring's inner distance exceeds the best distance found;
    // past kMaxRings (a sample far from every node, as on a grid too coarse for the shape) a
    // linear scan is cheaper than ever-larger rings.
    constexpr int kMaxRings = 3;
    for (int ring = 0;; ++ring) {
      if (best >= 0 && (ring - 1) * bucket > std::sqrt(best_sq)) break;
      if (ring > kMaxRings) {
        for (size_t node = 0; node < count; ++node) {
          const double d_sq = (nodes->positions[node] - point).squaredNorm();
          if (d_sq < best_sq) {
            best_sq = d_sq;
            best = static_cast<int>(node);
          }
        }
        break;
      }
      const int z_range = d == 2 ? 0 : ring;
      for (int dz = -z_range; dz <= z_range; ++dz) {
        for (int dy = -ring; dy <= ring; ++dy) {
          for (int dx = -ring; dx <= ring; ++dx) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != ring) continue;
            auto it = buckets.find(key_of(center + Eigen::Vector3i(dx, dy, dz)));
            if (it == buckets.end()) continue;
            for (int node : it->second) {
              const double d_sq = (nodes->positions[node] - point).squaredNorm();
              if (d_sq < best_sq || (d_sq == best_sq && node < best)) {
                best_sq = d_sq;
                best = node;
              }
            }
          }
        }
      }
    }
    nodes->areas[best] += weight;
  }
}

absl::StatusOr<SurfaceNodes> ContourNodes2d(const LevelSet& level_set, int count) {
  if (level_set.dimension() != 2) {
    return absl::InvalidArgumentError("ContourNodes2d needs a 2D level set");
  }
  if (count < 3) {
    return absl::InvalidArgumentError(absl::StrCat("surface node count must be >= 3, got ", count));
  }
  const int nx = level_set.counts().x(), ny = level_set.counts().y();
  const int num_horizontal = (nx - 1) * ny;
  auto horizontal = [&](int i, int j) { return i + (nx - 1) * j; };
  auto vertical = [&](int i, int j) { return num_horizontal + i + nx * j; };
  std::map<int, Eigen::Vector3d> crossing;     // edge id -> zero crossing
  std::map<int, std::vector<int>> neighbours;  // edge id -> edges joined by a segment
  auto crossing_point = [&](int i0, int j0, int i1, int j1) {
    const double a = level_set.NodeValue(i0, j0, 0), b = level_set.NodeValue(i1, j1, 0);
    const double t = a / (a - b);
    return Eigen::Vector3d(level_set.NodePosition(i0, j0, 0) +
                           t * (level_set.NodePosition(i1, j1, 0) -
                                level_set.NodePosition(i0, j0, 0)));
  };
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      // Corners counter-clockwise from (i, j); edge e joins corner e and corner e + 1.
      const int ci[4] = {i, i + 1, i + 1, i};
      const int cj[4] = {j, j, j + 1, j + 1};
      const int edge_id[4] = {horizontal(i, j), vertical(i + 1, j), horizontal(i, j + 1),
                              vertical(i, j)};
      bool inside[4];
      double sum = 0.0;
      for (int c = 0; c < 4; ++c) {
        const double v = level_set.NodeValue(ci[c], cj[c], 0);
        inside[c] = v < 0.0;
        sum += v;
      }
      std::vector<int> cut;
      for (int e = 0; e < 4; ++e) {
        if (inside[e] != inside[(e + 1) % 4]) {
          cut.push_back(e);
          if (crossing.find(edge_id[e]) == crossing.end()) {
            crossing[edge_id[e]] =
                crossing_point(ci[e], cj[e], ci[(e + 1) % 4], cj[(e + 1) % 4]);
          }
        }
      }
      auto join = [&](int e0, int e1) {
        neighbours[edge_id[e0]].push_back(edge_id[e1]);
        neighbours[edge_id[e1]].push_back(edge_id[e0]);
      };
      if (cut.size() == 2) {
        join(cut[0], cut[1]);
      } else if (cut.size() == 4) {
        // Saddle: the cell-centre value decides which diagonal is connected; each corner whose
        // state differs from the centre's is cut off by the segment joining its two edges.
        const bool center_inside = sum < 0.0;
        for (int c = 0; c < 4; ++c) {
          if (inside[c] != center_inside) join((c + 3) % 4, c);
        }
      }
    }
  }
  if (crossing.empty()) {
    return absl::InvalidArgumentError("level set has no zero contour");
  }
  // Walk the closed loops.
  std::vector<std::vector<Eigen::Vector3d>> loops;
  std::map<int, bool> visited;
  for (const auto& [start, point] : crossing) {
    if (visited[start]) continue;
    std::vector<Eigen::Vector3d> loop;
    int previous = -1, current = start;
    while (!visited[current]) {
      visited[current] = true;
      loop.push_back(crossing[current]);
      const std::vector<int>& next = neighbours[current];
      GRANULAR_CHECK(next.size() == 2, "ContourNodes2d: open contour");
      const int following = next[0] != previous ? next[0] : next[1];
      previous = current;
      current = following;
    }
    // Start each loop at its largest-x point so node placement is independent of traversal.
    const auto first = std::max_element(
        loop.begin(), loop.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
          return a.x() < b.x() || (a.x() == b.x() && a.y() > b.y());
        });
    std::rotate(loop.begin(), first, loop.end());
    loops.push_back(std::move(loop));
  }
  std::vector<double> lengths;
  double total_length = 0.0;
  for (const auto& loop : loops) {
    double length = 0.0;
    for (size_t v = 0; v < loop.size(); ++v) length += (loop[(v + 1) % loop.size()] - loop[v]).norm();
    lengths.push_back(length);
    total_length += length;
  }
  if (count < static_cast<int>(loops.size())) {
    return absl::InvalidArgumentError(absl::StrCat("surface node count ", count, " is below the ",
                                                   loops.size(), " contour loops"));
  }
  // Nodes per loop in proportion to its length (largest remainder, at least one each).
  std::vector<int> per_loop(loops.size(), 1);
  int assigned = static_cast<int>(loops.size());
  std::vector<std::pair<double, size_t>> remainders;
  for (size_t l = 0; l < loops.size(); ++l) {
    const double share = (count - static_cast<double>(loops.size())) * lengths[l] / total_length;
    per_loop[l] += static_cast<int>(std::floor(share));
    assigned += static_cast<int>(std::floor(share));
    remainders.emplace_back(share - std::floor(share), l);
  }
  std::sort(remainders.begin(), remainders.end(),
            [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (size_t r = 0; assigned < count; ++r, ++assigned) ++per_loop[remainders[r].second];

  SurfaceNodes nodes;
  const double tolerance = kProjectionToleranceCells * level_set.spacing();
  for (size_t l = 0; l < loops.size(); ++l) {
    const std::vector<Eigen::Vector3d>& loop = loops[l];
    const double spacing = lengths[l] / per_loop[l];
    size_t segment = 0;
    double segment_start = 0.0;  // arc length at loop[segment]
    for (int node = 0; node < per_loop[l]; ++node) {
      const double s = node * spacing;
      double segment_length = (loop[(segment + 1) % loop.size()] - loop[segment]).norm();
      while (segment_start + segment_length < s && segment + 1 < loop.size()) {
        segment_start += segment_length;
        ++segment;
        segment_length = (loop[(segment + 1) % loop.size()] - loop[segment]).norm();
      }
      const double t = segment_length > 0 ? (s - segment_start) / segment_length : 0.0;
      Eigen::Vector3d p = loop[segment] + std::clamp(t, 0.0, 1.0) *
                                              (loop[(segment + 1) % loop.size()] - loop[segment]);
      ProjectOntoSurface(level_set, tolerance, kProjectionIterations, &p);
      nodes.positions.push_back(p);
      nodes.areas.push_back(spacing);
    }
  }
  return nodes;
}

absl::StatusOr<SurfaceNodes> RayNodes3d(const LevelSet& level_set, int count,
                                        const Eigen::Vector3d& center_B) {
  if (level_set.dimension() != 3) return absl::InvalidArgumentError("RayNodes3d needs 3D");
  if (count < 4) {
    return absl::InvalidArgumentError(absl::StrCat("surface node count must be >= 4, got ", count));
  }
  if (!level_set.InGrid(center_B) || !(level_set.Value(center_B) < 0.0)) {
    return absl::InvalidArgumentError("RayNodes3d: the ray centre must lie inside the solid");
  }
  const double step = kRayStepCells * level_set.spacing();
  SurfaceNodes nodes;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d u = FibonacciDirection(i, count);
    const double t_exit = DistanceToBoxExit(level_set, center_B, u);
    double t_in = 0.0, t_out = -1.0;
    for (double t = step; t <= t_exit + step; t += step) {
      const double tt = std::min(t, t_exit);
      const double phi = level_set.Value(center_B + tt * u);
      if (t_out < 0.0) {
        if (phi >= 0.0) t_out = tt; else t_in = tt;
      } else if (phi < 0.0) {
        return absl::InvalidArgumentError(absl::StrCat(
            "RayNodes3d: ray ", i, " re-enters the solid: the shape is not star-shaped about the "
            "centre; use FarthestPointNodes3d"));
      }
      if (tt == t_exit) break;
    }
    if (t_out < 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("RayNodes3d: ray ", i, " never leaves the solid"));
    }
    // Bisection on [t_in, t_out] (φ < 0 at t_in, φ >= 0 at t_out).
    for (int iteration = 0; iteration < kBisectionIterations; ++iteration) {
      const double mid = 0.5 * (t_in + t_out);
      if (level_set.Value(center_B + mid * u) < 0.0) t_in = mid; else t_out = mid;
    }
    nodes.positions.push_back(center_B + 0.5 * (t_in + t_out) * u);
  }
  AssignAreaShares(level_set, kAreaSmoothingCells, &nodes);
  return nodes;
}

absl::StatusOr<SurfaceNodes> FarthestPointNodes3d(const LevelSet& level_set, int count) {
  if (level_set.dimension() != 3) {
    return absl::InvalidArgumentError("FarthestPointNodes3d needs 3D");
  }
  if (count < 4) {
    return absl::InvalidArgumentError(absl::StrCat("surface node count must be >= 4, got ", count));
  }
  const Eigen::Vector3i& n = level_set.counts();
  const double h = level_set.spacing();
  const double tolerance = kProjectionToleranceCells * h;
  std::vector<Eigen::Vector3d> candidates;
  for (int k = 0; k + 1 < n.z(); ++k) {
    for (int j = 0; j + 1 < n.y(); ++j) {
      for (int i = 0; i + 1 < n.x(); ++i) {
        bool any_inside = false, any_outside = false;
        for (int corner = 0; corner < 8; ++corner) {
          const double v =
              level_set.NodeValue(i + (corner & 1), j + ((corner >> 1) & 1), k + (corner >> 2));
          (v < 0.0 ? any_inside : any_outside) = true;
        }
        if (!(any_inside && any_outside)) continue;
        Eigen::Vector3d p = level_set.NodePosition(i, j, k) + Eigen::Vector3d::Constant(0.5 * h);
        if (ProjectOntoSurface(level_set, tolerance, kProjectionIterations, &p)) {
          candidates.push_back(p);
        }
      }
    }
  }
  if (static_cast<int>(candidates.size()) < count) {
    return absl::InvalidArgumentError(absl::StrCat(
        "FarthestPointNodes3d: only ", candidates.size(), " surface cells for ", count,
        " nodes; refine the grid"));
  }
  // Deterministic seed: the lexicographically largest candidate.
  size_t seed = 0;
  for (size_t c = 1; c < candidates.size(); ++c) {
    const Eigen::Vector3d& a = candidates[c];
    const Eigen::Vector3d& b = candidates[seed];
    if (std::tie(a.x(), a.y(), a.z()) > std::tie(b.x(), b.y(), b.z())) seed = c;
  }
  std::vector<double> distance_sq(candidates.size(), kInf);
  SurfaceNodes nodes;
  size_t next = seed;
  for (int node = 0; node < count; ++node) {
    nodes.positions.push_back(candidates[next]);
    const Eigen::Vector3d chosen = candidates[next];
    double farthest = -1.0;
    size_t farthest_index = 0;
    for (size_t c = 0; c < candidates.size(); ++c) {
      distance_sq[c] = std::min(distance_sq[c], (candidates[c] - chosen).squaredNorm());
      if (distance_sq[c] > farthest) {
        farthest = distance_sq[c];
        farthest_index = c;
      }
    }
    next = farthest_index;
  }
  AssignAreaShares(level_set, kAreaSmoothingCells, &nodes);
  return nodes;
}

}  // namespace granular
