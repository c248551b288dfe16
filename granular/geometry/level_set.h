// level_set.h -- a discretised signed-distance function φ on a regular grid, in a shape's body
// frame (thesis §2.2, Fig. 2.1a: φ < 0 inside, φ = 0 on the surface, φ > 0 outside).
//
// One LevelSet belongs to a shape, not to a particle: every particle of that shape stores only a
// shape index and a pose, so particle memory does not grow with the grid. Values between nodes
// come from bilinear (2D) or trilinear (3D) interpolation; the gradient is the exact derivative of
// that interpolant (continuous in value, piecewise-smooth in gradient). SI units.
//
// 2D level sets live in the z = 0 plane: counts().z() == 1 and the z coordinate of every query is
// ignored, so 2D and 3D shapes share one code path (Eigen::Vector3d everywhere).
#ifndef GRANULAR_GEOMETRY_LEVEL_SET_H_
#define GRANULAR_GEOMETRY_LEVEL_SET_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace granular {

class LevelSet {
 public:
  // An empty placeholder (no nodes); valid level sets come from Create() or Sample().
  LevelSet() = default;

  // Node (i, j, k) sits at origin + spacing * (i, j, k); values are stored x-fastest:
  // values[i + nx * (j + ny * k)]. Requirements (InvalidArgument otherwise): dimension 2 or 3;
  // spacing > 0; counts >= 2 per used axis and counts.z() == 1 in 2D; values.size() matches;
  // all values finite; every node on the grid boundary strictly positive (the solid must not touch
  // the boundary, so a query outside the box is outside the shape).
  static absl::StatusOr<LevelSet> Create(int dimension, const Eigen::Vector3d& origin,
                                         double spacing, const Eigen::Vector3i& counts,
                                         std::vector<double> values);

  // Samples `signed_distance` [m] at every node, then validates as Create().
  static absl::StatusOr<LevelSet> Sample(
      int dimension, const Eigen::Vector3d& origin, double spacing, const Eigen::Vector3i& counts,
      const std::function<double(const Eigen::Vector3d&)>& signed_distance);

  int dimension() const { return dimension_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  double spacing() const { return spacing_; }
  const Eigen::Vector3i& counts() const { return counts_; }
  // The grid's far corner (origin + spacing * (counts - 1)); z = origin z in 2D.
  Eigen::Vector3d upper_corner() const;
  int64_t num_nodes() const { return static_cast<int64_t>(values_.size()); }
  const std::vector<double>& values() const { return values_; }

  double NodeValue(int i, int j, int k) const {
    return values_[i + counts_.x() * (j + static_cast<int64_t>(counts_.y()) * k)];
  }
  Eigen::Vector3d NodePosition(int i, int j, int k) const;

  // True when `p_B` lies in the grid box (z ignored in 2D).
  bool InGrid(const Eigen::Vector3d& p_B) const;

  // φ(p_B) [m] by bilinear/trilinear interpolation. Outside the box: φ(c) + |p − c| with c the
  // nearest point of the box, an upper bound of the true distance by the triangle inequality
  // (always > 0 because the boundary nodes are).
  double Value(const Eigen::Vector3d& p_B) const;
  // φ and its gradient ∇φ [-] (the interpolant's exact derivative; |∇φ| ≈ 1 to O(h) for a
  // sampled distance function). The z component is 0 in 2D.
  double ValueAndGradient(const Eigen::Vector3d& p_B, Eigen::Vector3d* gradient_B) const;
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p_B) const;
  // As ValueAndGradient (the same bits), but `gradient_B` is written only when φ < 0: contact
  // detection needs the normal of penetrating nodes only, and most tested nodes are outside.
  double ValueAndGradientIfNegative(const Eigen::Vector3d& p_B, Eigen::Vector3d* gradient_B) const;

  // Central-difference gradient at node (i, j, k) (one-sided on the boundary); used by the
  // surface-delta quadratures in mass_properties and surface_nodes.
  Eigen::Vector3d NodeGradient(int i, int j, int k) const;

  // L with |φ(p) − φ(q)| <= L |p − q| for every p, q (inside the grid, outside it, and across its
  // boundary), so a point that moves by at most δ changes φ by at most L δ. Each interpolated
  // gradient component is a convex combination of edge slopes |Δφ|/h, hence |∇φ| <= √dim s_max
  // inside; outside, φ(c) + |p − c| adds at most 1. About √3 + 1 for a sampled distance
  // function. Contact detection uses it to know which nodes cannot reach φ < 0 soon.
  double lipschitz_bound() const { return lipschitz_bound_; }

 private:
  LevelSet(int dimension, const Eigen::Vector3d& origin, double spacing,
           const Eigen::Vector3i& counts, std::vector<double> values)
      : dimension_(dimension),
        origin_(origin),
        spacing_(spacing),
        counts_(counts),
        values_(std::move(values)),
        upper_(origin_ + spacing_ * (counts_ - Eigen::Vector3i::Ones()).cast<double>()) {
    if (dimension_ == 2) upper_.z() = origin_.z();
    lipschitz_bound_ = ComputeLipschitzBound();
  }

  double ComputeLipschitzBound() const;

  // Interpolation inside the box (p already clamped); with `only_if_negative` the gradient is
  // written only when the value is < 0.
  template <bool kOnlyIfNegative>
  double InterpolateInBox(const Eigen::Vector3d& p_B, Eigen::Vector3d* gradient_B) const;

  int dimension_ = 3;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double spacing_ = 0.0;
  Eigen::Vector3i counts_ = Eigen::Vector3i::Zero();
  std::vector<double> values_;
  Eigen::Vector3d upper_ = Eigen::Vector3d::Zero();  // upper_corner(), cached
  double lipschitz_bound_ = 0.0;
};

// A grid that covers [box_min, box_max] with `padding_cells` extra cells on every side, aligned so
// that the body origin is a node (node coordinates are integer multiples of `spacing`). Bounds
// within 1e-6 cells of a node snap to it, so a box of half-extent 0.70 mm at 0.05 mm spacing and
// one padding cell gives exactly 2 * 14 + 1 + 2 = 31 nodes (the YADE anchor grid).
struct GridSpec {
  Eigen::Vector3d origin;
  Eigen::Vector3i counts;
};
GridSpec AlignedGridCovering(int dimension, const Eigen::Vector3d& box_min,
                             const Eigen::Vector3d& box_max, double spacing, int padding_cells);

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_LEVEL_SET_H_
