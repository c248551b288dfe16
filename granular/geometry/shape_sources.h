// shape_sources.h -- signed-distance functions (SDFs) that a LevelSet is sampled from.
//
// A ShapeSource is the continuous description of a solid in its own "source" frame S; the
// level-set pipeline (level_set_shape.h) samples it, finds the centroid and principal axes, and
// resamples it in the principal (body) frame, so no accuracy is lost to re-interpolation. SI
// units; φ < 0 inside (thesis §2.2). 2D sources live in the z = 0 plane and ignore z.
//
// Exactness: Disk/Sphere/Rectangle/Box/Polygon/TriangleMesh/capsule and square bars return the
// Euclidean signed distance. Superellipse/Superellipsoid return it to the tolerance of a
// closest-point Newton solve (no closed form exists). BarUnion is min(φ_i): exact outside the
// union and on its surface, but inside a junction it underestimates the depth (a conservative
// penetration, flagged by `distance_is_exact = false`).
#ifndef GRANULAR_GEOMETRY_SHAPE_SOURCES_H_
#define GRANULAR_GEOMETRY_SHAPE_SOURCES_H_

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace granular {

using SignedDistanceFunction = std::function<double(const Eigen::Vector3d&)>;

struct ShapeSource {
  std::string name;
  int dimension = 3;
  SignedDistanceFunction signed_distance;  // [m], < 0 inside, source frame
  // A box containing the solid in the source frame [m] (tight for the primitives; the level-set
  // grid adds padding cells around it). z components are 0 in 2D.
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();
  bool distance_is_exact = true;
};

// 2D primitives (z ignored).
absl::StatusOr<ShapeSource> Disk(double radius);
absl::StatusOr<ShapeSource> Rectangle(const Eigen::Vector2d& half_extents);
// |x/a|^n + |y/b|^n = 1 with n = `exponent` >= 2 (n = 2: ellipse; n -> ∞: rectangle).
absl::StatusOr<ShapeSource> Superellipse(const Eigen::Vector2d& half_extents, double exponent);
// A simple polygon (no self-intersections, >= 3 vertices, either winding) in the xy plane.
absl::StatusOr<ShapeSource> Polygon(const std::vector<Eigen::Vector2d>& outline);

// 3D primitives.
absl::StatusOr<ShapeSource> Sphere(double radius);
absl::StatusOr<ShapeSource> Box(const Eigen::Vector3d& half_extents);
// YADE's superellipsoid (ShopLS, Duriez & Galusa 2021):
//   (|x/rx|^(2/εe) + |y/ry|^(2/εe))^(εe/εn) + |z/rz|^(2/εn) = 1,
// εe = `epsilon_e` (east-west, in the xy plane), εn = `epsilon_n` (north-south), both in
// [0.1, 1] (convex and C² so the closest-point Newton solve is well posed; 1, 1 = ellipsoid).
absl::StatusOr<ShapeSource> Superellipsoid(const Eigen::Vector3d& half_extents, double epsilon_e,
                                           double epsilon_n);
// Volume of that superellipsoid (Jaklič, Leonardis & Solina 2000, "Segmentation and Recovery of
// Superquadrics", §2.5):
//   V = 2 rx ry rz εe εn B(εe/2, εe/2) B(εn/2 + 1, εn),   B = Euler beta function.
double SuperellipsoidVolume(const Eigen::Vector3d& half_extents, double epsilon_e,
                            double epsilon_n);
// A closed, consistently oriented triangle mesh (every edge shared by exactly two triangles with
// opposite directions). Winding may be outward or inward (it is detected from the signed volume).
// Inside test by the generalised winding number (sum of solid angles / 4π > 1/2), so it is
// robust to rays grazing edges.
absl::StatusOr<ShapeSource> TriangleMesh(const std::vector<Eigen::Vector3d>& vertices,
                                         const std::vector<std::array<int, 3>>& triangles);

// Straight bars for frame particles (chapter 4). A round bar is a capsule (cylinder with
// hemispherical caps: neighbouring bars meeting at a vertex fuse smoothly); a square bar is a
// box of side 2 * half_thickness around the segment, its faces aligned with `up` (projected
// perpendicular to the segment).
enum class BarSection { kRound, kSquare };
struct Bar {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d end = Eigen::Vector3d::Zero();    // [m]
  double half_thickness = 0.0;                      // radius of a round bar [m]
  BarSection section = BarSection::kRound;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();    // square bars only
};
// Constructive union min(φ_i) of the bars (see the exactness note at the top).
absl::StatusOr<ShapeSource> BarUnion(const std::string& name, const std::vector<Bar>& bars);

// Exact SDFs of single primitives, exposed for tests and for composing sources.
double CapsuleSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, double radius);
double BoxSignedDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half_extents);

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_SHAPE_SOURCES_H_
