// shape_library.h -- the particle shapes of the thesis.
//
//   * Chapter 2: 11 sand-like 2D grains spanning sphericity and roundness (the experiment used 11
//     outlines from X-ray CT of Caicos ooids, §2.3; the CT data are not public, so the outlines
//     come from a seeded Fourier-descriptor model of the same two morphological axes).
//   * Chapter 4: the octahedral frame (Fig. 4.1) and the cubical frame (Fig. 4.3/4.4b), unions of
//     bars of the same thickness along the polyhedron edges.
//   * The YADE LS-DEM anchor: a superellipsoid with half-extents 0.70/0.55/0.45 mm, exponents
//     εe = εn = 0.5, grid spacing 0.05 mm (31 × 25 × 21 nodes) and 102 surface nodes, for
//     cross-checking against YADE's LevelSet (Duriez & Galusa 2021).
// SI units throughout.
#ifndef GRANULAR_GEOMETRY_SHAPE_LIBRARY_H_
#define GRANULAR_GEOMETRY_SHAPE_LIBRARY_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_sources.h"

namespace granular {

// ---------------------------------------------------------------------------------------------
// Chapter 2 grains. Radius in polar form (Fourier descriptors, as in Mollon & Zhao 2012):
//   r(θ) = r0 [1 + Σ_{n=2}^{N} a_n cos(n θ − φ_n)]
// a_2 sets the elongation (sphericity: 2D circularity 4πA/P² falls as a_2 grows), a_3 the
// irregularity, and a_n = angularity · (n/4)^(−decay) for 4 <= n <= N the corners (roundness falls
// as the angularity amplitude grows). Phases φ_n are drawn from the project Rng.
struct FourierGrainParameters {
  double elongation = 0.0;    // a_2 [-]
  double irregularity = 0.0;  // a_3 [-]
  double angularity = 0.0;    // a_4 [-]
  double decay = 1.0;         // spectral decay exponent of a_n, n >= 4 [-]
  int max_mode = 16;          // N
  uint64_t seed = 0;          // phases
};

inline constexpr int kNumSandGrains = 11;

// The 11 grain models: elongation increases linearly from grain 0 to 10 (0.02 … 0.22) and the
// angularity follows the permutation 3i mod 11 (0.004 … 0.04), so the set covers the
// sphericity-roundness plane instead of a single diagonal; small seeded jitter on each amplitude.
std::vector<FourierGrainParameters> SandGrainParameters(uint64_t seed);

// The outline (counter-clockwise, `num_vertices` >= 16 equally spaced in θ) scaled to the
// area-equivalent diameter `equivalent_diameter` [m] and centred on its area centroid. Error if
// r(θ) would fall below 20 % of r0 anywhere (the amplitudes are too large for a star-shaped
// grain).
absl::StatusOr<std::vector<Eigen::Vector2d>> FourierGrainOutline(
    const FourierGrainParameters& parameters, double equivalent_diameter, int num_vertices);

// Polygon sources of the 11 grains at one size (the studies scale per particle by rebuilding at
// the sampled diameter, or share one shape per size class).
absl::StatusOr<std::vector<ShapeSource>> SandGrainSources(uint64_t seed,
                                                          double equivalent_diameter);

// 2D circularity 4πA/P² (1 for a disk) of a closed outline.
double Circularity(const std::vector<Eigen::Vector2d>& outline);

// ---------------------------------------------------------------------------------------------
// Chapter 4 frames. The thesis fixes neither the bar thickness nor the frame size (only that all
// frames share the octahedron's bar thickness, §4), so these defaults are assumptions.
struct FrameParameters {
  double edge_length = 10.0e-3;     // polyhedron edge, bar centre line to centre line [m]
  double bar_radius = 0.5e-3;       // round bars, shared by every frame [m]
};

// Octahedral frame: round bars along the 12 edges of a regular octahedron with vertices on the
// axes, ±(edge/√2) e_i. Error if a bar of the same radius could not pass through a triangular
// face window (window inradius edge/(2√3) − r must exceed r), since interlocking needs that.
absl::StatusOr<ShapeSource> OctahedralFrame(const FrameParameters& parameters);
// Cubical frame: round bars along the 12 edges of a cube of side `edge_length`, centred at the
// origin. Same window check on the square faces (half-width edge/2 − r > r).
absl::StatusOr<ShapeSource> CubicalFrame(const FrameParameters& parameters);
// The other interlocking designs of Fig. 4.3, same bar radius (how each interlocks: in
// shape_library.cc). Every edge is `edge_length` long; each refuses windows too small for a
// neighbour's bar.
// Regular tetrahedron (6 bars, triangular windows), centroid at the origin.
absl::StatusOr<ShapeSource> TetrahedralFrame(const FrameParameters& parameters);
// Upright triangular prism (9 bars: two triangles in z = ±edge/2 and three verticals).
absl::StatusOr<ShapeSource> TriangularPrismFrame(const FrameParameters& parameters);
// Upright hexagonal prism (18 bars).
absl::StatusOr<ShapeSource> HexagonalPrismFrame(const FrameParameters& parameters);
// Planar square ring in the x-y plane (4 bars).
absl::StatusOr<ShapeSource> SquareRing(const FrameParameters& parameters);

// ---------------------------------------------------------------------------------------------
// YADE anchor.
inline constexpr double kYadeSuperellipsoidHalfExtentX = 0.70e-3;  // [m]
inline constexpr double kYadeSuperellipsoidHalfExtentY = 0.55e-3;  // [m]
inline constexpr double kYadeSuperellipsoidHalfExtentZ = 0.45e-3;  // [m]
inline constexpr double kYadeSuperellipsoidEpsilon = 0.5;           // εe = εn [-]
inline constexpr double kYadeGridSpacing = 0.05e-3;                 // [m]
inline constexpr int kYadeSurfaceNodes = 102;

absl::StatusOr<ShapeSource> YadeSuperellipsoidSource();
LevelSetShapeOptions YadeSuperellipsoidOptions();
absl::StatusOr<LevelSetShape> YadeSuperellipsoidShape();

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_SHAPE_LIBRARY_H_
