#include "granular/geometry/shape_library.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "granular/common/constants.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_sources.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr uint64_t kSeed = 20240611;
constexpr double kDiameter = 1.0e-3;  // [m]

TEST(ShapeLibraryTest, SandGrainsAreDeterministicAndSpanSphericity) {
  const auto grains = SandGrainParameters(kSeed);
  ASSERT_EQ(grains.size(), static_cast<size_t>(kNumSandGrains));
  double lowest = 1.0, highest = 0.0;
  std::vector<double> circularity;
  for (const FourierGrainParameters& grain : grains) {
    auto outline = FourierGrainOutline(grain, kDiameter, 256);
    ASSERT_TRUE(outline.ok()) << outline.status();
    auto again = FourierGrainOutline(grain, kDiameter, 256);
    EXPECT_EQ((*outline)[17], (*again)[17]);  // same seed, same bytes
    circularity.push_back(Circularity(*outline));
    lowest = std::min(lowest, circularity.back());
    highest = std::max(highest, circularity.back());
    ASSERT_TRUE(Polygon(*outline).ok());  // simple (star-shaped) outline
  }
  for (double c : circularity) std::printf("circularity %.3f\n", c);
  // Elongation grows from grain 0 to grain 10, so circularity must fall across the set, and the
  // set must span a real range (natural sands: ~0.75-0.95).
  EXPECT_GT(circularity.front(), circularity.back());
  EXPECT_GT(highest - lowest, 0.1);
  EXPECT_GT(lowest, 0.6);
  EXPECT_LT(highest, 1.0);
  // Another seed changes the phases, hence the outlines.
  const auto other = SandGrainParameters(kSeed + 1);
  EXPECT_NE(other[3].seed, grains[3].seed);
}

// Each grain becomes a 2D LS shape of the requested area-equivalent diameter; the grid area has
// the O((h/R)²) curvature bias (~0.3 (h/R)², mass_properties_test) plus corner terms, < 2 % here.
TEST(ShapeLibraryTest, SandGrainLevelSetShapesHaveTheRequestedSize) {
  auto sources = SandGrainSources(kSeed, kDiameter);
  ASSERT_TRUE(sources.ok()) << sources.status();
  ASSERT_EQ(sources->size(), static_cast<size_t>(kNumSandGrains));
  LevelSetShapeOptions options;
  options.grid_spacing = kDiameter / 30;
  options.num_surface_nodes = 64;
  for (const ShapeSource& source : *sources) {
    auto shape = BuildLevelSetShape(source, options);
    ASSERT_TRUE(shape.ok()) << source.name << ": " << shape.status();
    EXPECT_NEAR(shape->mass_properties.volume / (kPi * kDiameter * kDiameter / 4), 1.0, 0.02)
        << source.name;
    EXPECT_EQ(shape->surface_nodes.size(), 64u);
    EXPECT_LT(shape->mass_properties.centroid.norm(), 0.05 * options.grid_spacing);
  }
}

// Union of n round bars (radius r, centre-line length L): it can be no larger than the sum of
// the capsules, n (π r² L + 4/3 π r³), and no smaller than the disjoint parts of the cylinders,
// n π r² (L − 2 r / sin(θ/2)), with θ the smallest angle between bars at a vertex (60° for
// triangles, 90° for squares). Grid error: O(h²) curvature bias of thin bars, ~0.9 (h/r)²-
// relative like a cylinder-sphere, at h = r/4 about 5 %, allowed on top.
void ExpectFrameVolumeBetweenBounds(const LevelSetShape& shape, int bars, double length, double r,
                                    double theta) {
  const double upper = bars * (kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r);
  const double lower = bars * kPi * r * r * (length - 2.0 * r / std::sin(theta / 2));
  const double volume = shape.mass_properties.volume;
  std::printf("%s volume %.4e in [%.4e, %.4e]\n", shape.name.c_str(), volume, lower, upper);
  constexpr double kGridAllowance = 0.05;
  EXPECT_LT(volume, upper * (1 + kGridAllowance));
  EXPECT_GT(volume, lower * (1 - kGridAllowance));
}

// Cubic or tetrahedral symmetry on a symmetric grid: the inertia is isotropic, so no rotation
// is applied.
void ExpectIsotropicInertia(const LevelSetShape& shape) {
  const Eigen::Vector3d& m = shape.mass_properties.principal_moments_per_density;
  EXPECT_NEAR(m.minCoeff() / m.maxCoeff(), 1.0, 1e-9) << shape.name;
  EXPECT_TRUE(shape.rotation_SB.isIdentity(0.0)) << shape.name;
}

// Thicker bars than the defaults keep the test grids small (2 cores); the geometry is the same.
FrameParameters ThickBarFrame() {
  FrameParameters parameters;
  parameters.edge_length = 10e-3;
  parameters.bar_radius = 1.0e-3;
  return parameters;
}

LevelSetShapeOptions FrameGrid(int nodes) {
  LevelSetShapeOptions options;
  options.grid_spacing = 0.25e-3;  // r/4
  options.num_surface_nodes = nodes;
  return options;
}

TEST(ShapeLibraryTest, FramesVolumeIsAboutTheSumOfTheirBars) {
  const FrameParameters parameters = ThickBarFrame();
  const LevelSetShapeOptions options = FrameGrid(300);
  const auto start = std::chrono::steady_clock::now();
  auto octahedron = OctahedralFrame(parameters);
  ASSERT_TRUE(octahedron.ok()) << octahedron.status();
  auto octahedral_shape = BuildLevelSetShape(*octahedron, options);
  ASSERT_TRUE(octahedral_shape.ok()) << octahedral_shape.status();
  ExpectFrameVolumeBetweenBounds(*octahedral_shape, 12, parameters.edge_length,
                                 parameters.bar_radius, kPi / 3);
  ExpectIsotropicInertia(*octahedral_shape);
  auto cube = CubicalFrame(parameters);
  ASSERT_TRUE(cube.ok()) << cube.status();
  auto cubical_shape = BuildLevelSetShape(*cube, options);
  ASSERT_TRUE(cubical_shape.ok()) << cubical_shape.status();
  ExpectFrameVolumeBetweenBounds(*cubical_shape, 12, parameters.edge_length,
                                 parameters.bar_radius, kPi / 2);
  ExpectIsotropicInertia(*cubical_shape);
  std::printf("frames built in %.2f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  // Frames are not star-shaped about their centroid (it is outside the bars), so kAuto fell back
  // to farthest-point nodes; every node is on a bar surface.
  EXPECT_EQ(octahedral_shape->surface_nodes.size(), 300u);
  EXPECT_GT(octahedral_shape->level_set.Value(Eigen::Vector3d::Zero()), 0.0);
  // The bounding radius reaches the vertices plus the bar radius.
  EXPECT_GE(octahedral_shape->bounding_radius,
            parameters.edge_length / std::sqrt(2.0) + parameters.bar_radius);
}

TEST(ShapeLibraryTest, TheOtherFig43FramesAreTheirBars) {
  const FrameParameters parameters = ThickBarFrame();
  const LevelSetShapeOptions options = FrameGrid(200);
  struct Case {
    absl::StatusOr<ShapeSource> source;
    int bars;
    double smallest_angle;
  };
  const Case cases[] = {
      {TetrahedralFrame(parameters), 6, kPi / 3},
      {TriangularPrismFrame(parameters), 9, kPi / 3},
      {HexagonalPrismFrame(parameters), 18, kPi / 2},
      {SquareRing(parameters), 4, kPi / 2},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(c.source.ok()) << c.source.status();
    auto shape = BuildLevelSetShape(*c.source, options);
    ASSERT_TRUE(shape.ok()) << shape.status();
    ExpectFrameVolumeBetweenBounds(*shape, c.bars, parameters.edge_length, parameters.bar_radius,
                                   c.smallest_angle);
    // Every design is centred: its centroid is the origin (to the grid's round-off).
    EXPECT_LT(shape->mass_properties.centroid.norm(), 0.05 * options.grid_spacing) << shape->name;
    // Frames are hollow: the centre lies outside the bars.
    EXPECT_GT(shape->level_set.Value(Eigen::Vector3d::Zero()), 0.0) << shape->name;
  }
  auto tetrahedron = BuildLevelSetShape(*cases[0].source, options);
  ASSERT_TRUE(tetrahedron.ok());
  // The regular tetrahedron's inertia is isotropic, like the octahedron's and the cube's; the
  // grid is not tetrahedrally symmetric, so to the grid's discretisation only.
  const Eigen::Vector3d& m = tetrahedron->mass_properties.principal_moments_per_density;
  EXPECT_NEAR(m.minCoeff() / m.maxCoeff(), 1.0, 2e-3);
  // The square ring's axis (z) is its largest moment, twice the in-plane ones (a thin ring).
  auto ring = BuildLevelSetShape(*cases[3].source, options);
  ASSERT_TRUE(ring.ok());
  const Eigen::Vector3d& ring_m = ring->mass_properties.principal_moments_per_density;
  EXPECT_NEAR(ring_m.maxCoeff() / ring_m.minCoeff(), 2.0, 0.1);
}

TEST(ShapeLibraryTest, FramesRejectWindowsTooSmallToInterlock) {
  FrameParameters parameters;
  parameters.edge_length = 3e-3;
  parameters.bar_radius = 0.5e-3;  // octahedral window inradius 0.87 mm − r < r
  EXPECT_FALSE(OctahedralFrame(parameters).ok());
  parameters.edge_length = 1.9e-3;
  EXPECT_FALSE(CubicalFrame(parameters).ok());
  EXPECT_TRUE(OctahedralFrame(FrameParameters{}).ok());
  EXPECT_TRUE(CubicalFrame(FrameParameters{}).ok());
  parameters.edge_length = 3e-3;  // triangular windows: inradius 0.87 mm − r < r
  EXPECT_FALSE(TetrahedralFrame(parameters).ok());
  EXPECT_FALSE(TriangularPrismFrame(parameters).ok());
  parameters.edge_length = 1.9e-3;  // square windows: half-width 0.95 mm − r < r
  EXPECT_FALSE(HexagonalPrismFrame(parameters).ok());
  EXPECT_FALSE(SquareRing(parameters).ok());
  for (auto* make : {&TetrahedralFrame, &TriangularPrismFrame, &HexagonalPrismFrame, &SquareRing}) {
    EXPECT_TRUE((*make)(FrameParameters{}).ok());
  }
}

// The YADE anchor: grid 31 × 25 × 21 at 0.05 mm, 102 surface nodes, volume vs the beta-function
// formula (+0.57 % curvature bias, mass_properties_test), principal frame = source frame.
TEST(ShapeLibraryTest, YadeSuperellipsoidMatchesItsAnchor) {
  auto shape = YadeSuperellipsoidShape();
  ASSERT_TRUE(shape.ok()) << shape.status();
  EXPECT_EQ(shape->level_set.counts(), Eigen::Vector3i(31, 25, 21));
  EXPECT_NEAR(shape->level_set.spacing(), kYadeGridSpacing, 1e-20);
  EXPECT_EQ(shape->surface_nodes.size(), static_cast<size_t>(kYadeSurfaceNodes));
  const Eigen::Vector3d half(kYadeSuperellipsoidHalfExtentX, kYadeSuperellipsoidHalfExtentY,
                             kYadeSuperellipsoidHalfExtentZ);
  EXPECT_NEAR(shape->mass_properties.volume /
                  SuperellipsoidVolume(half, kYadeSuperellipsoidEpsilon, kYadeSuperellipsoidEpsilon),
              1.0, 0.01);
  EXPECT_TRUE(shape->rotation_SB.isIdentity(0.0));
  const Eigen::Vector3d& m = shape->mass_properties.principal_moments_per_density;
  EXPECT_LT(m.x(), m.y());
  EXPECT_LT(m.y(), m.z());
  // Nodes on the surface: the exact SDF there is within the O(h²) interpolation error.
  auto source = YadeSuperellipsoidSource();
  for (const Eigen::Vector3d& node : shape->surface_nodes.positions) {
    EXPECT_NEAR(source->signed_distance(node), 0.0, 0.1 * kYadeGridSpacing);
  }
}

}  // namespace
}  // namespace granular
