#include "granular/geometry/level_set.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "granular/common/check.h"

namespace granular {
namespace {

// Bounds this close to a node (in cells) snap to it in AlignedGridCovering: it absorbs the
// rounding of e.g. 0.70e-3 / 0.05e-3 = 14.000000000000002 without ever dropping real geometry
// (a shape 1e-6 cells beyond a node is still covered by the padding).
constexpr double kSnapToNodeCells = 1e-6;

}  // namespace

absl::StatusOr<LevelSet> LevelSet::Create(int dimension, const Eigen::Vector3d& origin,
                                          double spacing, const Eigen::Vector3i& counts,
                                          std::vector<double> values) {
  if (dimension != 2 && dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("level set dimension must be 2 or 3, got ",
                                                   dimension));
  }
  if (!(spacing > 0.0) || !std::isfinite(spacing)) {
    return absl::InvalidArgumentError(
        absl::StrCat("level set spacing must be > 0 m, got ", spacing));
  }
  for (int axis = 0; axis < dimension; ++axis) {
    if (counts[axis] < 2) {
      return absl::InvalidArgumentError(absl::StrCat("level set counts[", axis,
                                                     "] must be >= 2, got ", counts[axis]));
    }
  }
  if (dimension == 2 && counts.z() != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("2D level set counts.z must be 1, got ", counts.z()));
  }
  const int64_t expected =
      static_cast<int64_t>(counts.x()) * counts.y() * static_cast<int64_t>(counts.z());
  if (static_cast<int64_t>(values.size()) != expected) {
    return absl::InvalidArgumentError(absl::StrCat("level set has ", values.size(),
                                                   " values, counts need ", expected));
  }
  for (int k = 0; k < counts.z(); ++k) {
    for (int j = 0; j < counts.y(); ++j) {
      for (int i = 0; i < counts.x(); ++i) {
        const double value = values[i + counts.x() * (j + static_cast<int64_t>(counts.y()) * k)];
        if (!std::isfinite(value)) {
          return absl::InvalidArgumentError(
              absl::StrCat("level set value at node (", i, ", ", j, ", ", k, ") is not finite"));
        }
        const bool on_boundary = i == 0 || j == 0 || i == counts.x() - 1 ||
                                 j == counts.y() - 1 ||
                                 (dimension == 3 && (k == 0 || k == counts.z() - 1));
        if (on_boundary && !(value > 0.0)) {
          return absl::InvalidArgumentError(absl::StrCat(
              "level set boundary node (", i, ", ", j, ", ", k, ") has φ = ", value,
              " m <= 0: the solid touches the grid boundary; add padding cells"));
        }
      }
    }
  }
  Eigen::Vector3d flat_origin = origin;
  if (dimension == 2) flat_origin.z() = 0.0;
  return LevelSet(dimension, flat_origin, spacing, counts, std::move(values));
}

absl::StatusOr<LevelSet> LevelSet::Sample(
    int dimension, const Eigen::Vector3d& origin, double spacing, const Eigen::Vector3i& counts,
    const std::function<double(const Eigen::Vector3d&)>& signed_distance) {
  if (counts.minCoeff() < 1) {
    return absl::InvalidArgumentError("level set counts must be positive");
  }
  std::vector<double> values(static_cast<size_t>(counts.x()) * counts.y() * counts.z());
  for (int k = 0; k < counts.z(); ++k) {
    for (int j = 0; j < counts.y(); ++j) {
      for (int i = 0; i < counts.x(); ++i) {
        Eigen::Vector3d p = origin + spacing * Eigen::Vector3d(i, j, k);
        if (dimension == 2) p.z() = 0.0;
        values[i + counts.x() * (j + static_cast<size_t>(counts.y()) * k)] = signed_distance(p);
      }
    }
  }
  return Create(dimension, origin, spacing, counts, std::move(values));
}

Eigen::Vector3d LevelSet::upper_corner() const { return upper_; }

Eigen::Vector3d LevelSet::NodePosition(int i, int j, int k) const {
  return origin_ + spacing_ * Eigen::Vector3d(i, j, k);
}

bool LevelSet::InGrid(const Eigen::Vector3d& p_B) const {
  for (int axis = 0; axis < dimension_; ++axis) {
    if (p_B[axis] < origin_[axis] || p_B[axis] > upper_[axis]) return false;
  }
  return true;
}

template <bool kOnlyIfNegative>
double LevelSet::InterpolateInBox(const Eigen::Vector3d& p_B, Eigen::Vector3d* gradient_B) const {
  // Cell index and local coordinates t in [0, 1]; the last cell absorbs the far faces.
  int cell[3] = {0, 0, 0};
  double t[3] = {0.0, 0.0, 0.0};
  for (int axis = 0; axis < dimension_; ++axis) {
    const double u = (p_B[axis] - origin_[axis]) / spacing_;
    const int c = std::clamp(static_cast<int>(std::floor(u)), 0, counts_[axis] - 2);
    cell[axis] = c;
    t[axis] = std::clamp(u - c, 0.0, 1.0);
  }
  const double tx = t[0], ty = t[1];
  if (dimension_ == 2) {
    const double c00 = NodeValue(cell[0], cell[1], 0);
    const double c10 = NodeValue(cell[0] + 1, cell[1], 0);
    const double c01 = NodeValue(cell[0], cell[1] + 1, 0);
    const double c11 = NodeValue(cell[0] + 1, cell[1] + 1, 0);
    const double value = (1 - tx) * (1 - ty) * c00 + tx * (1 - ty) * c10 + (1 - tx) * ty * c01 +
                         tx * ty * c11;
    if (gradient_B != nullptr && (!kOnlyIfNegative || value < 0.0)) {
      *gradient_B = Eigen::Vector3d(((1 - ty) * (c10 - c00) + ty * (c11 - c01)) / spacing_,
                                    ((1 - tx) * (c01 - c00) + tx * (c11 - c10)) / spacing_, 0.0);
    }
    return value;
  }
  const double tz = t[2];
  const int i = cell[0], j = cell[1], k = cell[2];
  const double c000 = NodeValue(i, j, k), c100 = NodeValue(i + 1, j, k);
  const double c010 = NodeValue(i, j + 1, k), c110 = NodeValue(i + 1, j + 1, k);
  const double c001 = NodeValue(i, j, k + 1), c101 = NodeValue(i + 1, j, k + 1);
  const double c011 = NodeValue(i, j + 1, k + 1), c111 = NodeValue(i + 1, j + 1, k + 1);
  // Interpolate along x, then y, then z; the gradient differentiates the same product form.
  const double c00 = c000 + tx * (c100 - c000), c10 = c010 + tx * (c110 - c010);
  const double c01 = c001 + tx * (c101 - c001), c11 = c011 + tx * (c111 - c011);
  const double c0 = c00 + ty * (c10 - c00), c1 = c01 + ty * (c11 - c01);
  const double value = c0 + tz * (c1 - c0);
  if (gradient_B != nullptr && (!kOnlyIfNegative || value < 0.0)) {
    const double dx00 = c100 - c000, dx10 = c110 - c010, dx01 = c101 - c001, dx11 = c111 - c011;
    const double dx0 = dx00 + ty * (dx10 - dx00), dx1 = dx01 + ty * (dx11 - dx01);
    const double dx = dx0 + tz * (dx1 - dx0);
    const double dy0 = c10 - c00, dy1 = c11 - c01;
    const double dy = dy0 + tz * (dy1 - dy0);
    const double dz = c1 - c0;
    *gradient_B = Eigen::Vector3d(dx, dy, dz) / spacing_;
  }
  return value;
}

double LevelSet::ValueAndGradientIfNegative(const Eigen::Vector3d& p_B,
                                            Eigen::Vector3d* gradient_B) const {
  if (InGrid(p_B)) {
    Eigen::Vector3d in_plane = p_B;
    if (dimension_ == 2) in_plane.z() = origin_.z();
    return InterpolateInBox<true>(in_plane, gradient_B);
  }
  // Outside the grid φ > 0 (the boundary nodes are positive); no gradient is needed.
  return ValueAndGradient(p_B, nullptr);
}

double LevelSet::ValueAndGradient(const Eigen::Vector3d& p_B, Eigen::Vector3d* gradient_B) const {
  Eigen::Vector3d clamped = p_B;
  if (dimension_ == 2) clamped.z() = origin_.z();
  for (int axis = 0; axis < dimension_; ++axis) {
    clamped[axis] = std::clamp(clamped[axis], origin_[axis], upper_[axis]);
  }
  Eigen::Vector3d offset = p_B - clamped;
  if (dimension_ == 2) offset.z() = 0.0;
  const double outside = offset.norm();
  if (outside == 0.0) return InterpolateInBox<false>(clamped, gradient_B);
  // Outside the box: φ(c) + |p − c|; its gradient keeps the box gradient along the axes that
  // were not clamped and adds the unit offset direction.
  Eigen::Vector3d box_gradient;
  const double value = InterpolateInBox<false>(clamped, &box_gradient) + outside;
  if (gradient_B != nullptr) {
    for (int axis = 0; axis < 3; ++axis) {
      if (offset[axis] != 0.0) box_gradient[axis] = 0.0;
    }
    *gradient_B = box_gradient + offset / outside;
  }
  return value;
}

double LevelSet::Value(const Eigen::Vector3d& p_B) const {
  return ValueAndGradient(p_B, nullptr);
}

Eigen::Vector3d LevelSet::Gradient(const Eigen::Vector3d& p_B) const {
  Eigen::Vector3d gradient;
  ValueAndGradient(p_B, &gradient);
  return gradient;
}

double LevelSet::ComputeLipschitzBound() const {
  double max_slope = 0.0;
  for (int k = 0; k < counts_.z(); ++k) {
    for (int j = 0; j < counts_.y(); ++j) {
      for (int i = 0; i < counts_.x(); ++i) {
        const double value = NodeValue(i, j, k);
        auto edge = [&](double neighbour) {
          max_slope = std::max(max_slope, std::abs(neighbour - value));
        };
        if (i + 1 < counts_.x()) edge(NodeValue(i + 1, j, k));
        if (j + 1 < counts_.y()) edge(NodeValue(i, j + 1, k));
        if (k + 1 < counts_.z()) edge(NodeValue(i, j, k + 1));
      }
    }
  }
  // The relative 1e-12 covers the rounding of the interpolation weights.
  return (std::sqrt(static_cast<double>(dimension_)) * max_slope / spacing_ + 1.0) * (1.0 + 1e-12);
}

Eigen::Vector3d LevelSet::NodeGradient(int i, int j, int k) const {
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  const int index[3] = {i, j, k};
  for (int axis = 0; axis < dimension_; ++axis) {
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    if (index[axis] > 0) --lo[axis];
    if (index[axis] < counts_[axis] - 1) ++hi[axis];
    gradient[axis] = (NodeValue(hi[0], hi[1], hi[2]) - NodeValue(lo[0], lo[1], lo[2])) /
                     (spacing_ * (hi[axis] - lo[axis]));
  }
  return gradient;
}

GridSpec AlignedGridCovering(int dimension, const Eigen::Vector3d& box_min,
                             const Eigen::Vector3d& box_max, double spacing,
                             int padding_cells) {
  GRANULAR_CHECK(spacing > 0.0);
  GRANULAR_CHECK(padding_cells >= 0);
  GridSpec spec;
  spec.origin = Eigen::Vector3d::Zero();
  spec.counts = Eigen::Vector3i::Ones();
  for (int axis = 0; axis < dimension; ++axis) {
    GRANULAR_CHECK(box_min[axis] <= box_max[axis]);
    const int64_t first =
        static_cast<int64_t>(std::floor(box_min[axis] / spacing + kSnapToNodeCells)) -
        padding_cells;
    const int64_t last =
        static_cast<int64_t>(std::ceil(box_max[axis] / spacing - kSnapToNodeCells)) +
        padding_cells;
    spec.origin[axis] = static_cast<double>(first) * spacing;
    spec.counts[axis] = static_cast<int>(std::max<int64_t>(last - first + 1, 2));
  }
  return spec;
}

}  // namespace granular
