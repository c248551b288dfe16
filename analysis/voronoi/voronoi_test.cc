#include "analysis/voronoi/voronoi.h"

#include <cmath>
#include <utility>
#include <vector>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Voro++ cuts cells with planes in double precision; volumes of O(1e-9 m^3) cells come out to
// ~1e-12 relative. 1e-9 relative leaves room and is far below any physical difference.
constexpr double kRelativeTolerance = 1e-9;
constexpr double kRadius = 0.5625e-3;  // d̄/2 [m]

Snapshot CubicLattice(int per_axis, double spacing, double radius, int dimension) {
  Snapshot snapshot;
  snapshot.dimension = dimension;
  const int nz = dimension == 3 ? per_axis : 1;
  int64_t id = 0;
  for (int i = 0; i < per_axis; ++i) {
    for (int j = 0; j < per_axis; ++j) {
      for (int k = 0; k < nz; ++k) {
        snapshot.particles.ids.push_back(id++);
        snapshot.particles.positions.emplace_back((i + 0.5) * spacing, (j + 0.5) * spacing,
                                                  dimension == 3 ? (k + 0.5) * spacing : 0.0);
        snapshot.particles.velocities.push_back(Eigen::Vector3d::Zero());
        snapshot.particles.radii.push_back(radius);
      }
    }
  }
  snapshot.domain_min = Eigen::Vector3d::Zero();
  snapshot.domain_max = Eigen::Vector3d::Constant(per_axis * spacing);
  if (dimension == 2) snapshot.domain_max.z() = 0.0;
  return snapshot;
}

Region CentralRegion(const Snapshot& snapshot, double edge) {
  Region region;
  region.center_F = 0.5 * (snapshot.domain_min + snapshot.domain_max);
  region.size_F = Eigen::Vector3d::Constant(edge);
  return region;
}

// Simple cubic packing of touching spheres: every cell is a cube of edge 2r, so
// φ = (4/3 π r³)/(8 r³) = π/6 exactly.
TEST(VoronoiTest, SimpleCubicLatticeGivesPiOverSix) {
  for (const bool periodic : {true, false}) {
    Snapshot snapshot = CubicLattice(6, 2.0 * kRadius, kRadius, 3);
    snapshot.periodic[0] = snapshot.periodic[1] = snapshot.periodic[2] = periodic;
    // Non-periodic: faces half a spacing beyond the outer centres, so edge cells are cubes too.
    const std::vector<std::optional<double>> cells = RadicalVoronoiCellMeasures(snapshot).value();
    const std::vector<double> solid = ParticleSolidMeasures(snapshot).value();
    for (const std::optional<double>& cell : cells) {
      ASSERT_TRUE(cell.has_value());
      EXPECT_NEAR(*cell, 8.0 * kRadius * kRadius * kRadius,
                  kRelativeTolerance * 8.0 * kRadius * kRadius * kRadius);
    }
    const double phi =
        VolumeFractionInRegion(snapshot, CentralRegion(snapshot, 4.1 * kRadius), cells, solid)
            .value();
    EXPECT_NEAR(phi, kPi / 6.0, kRelativeTolerance);
  }
}

// Square lattice of touching disks (2D): area fraction π r²/(4 r²) = π/4.
TEST(VoronoiTest, SquareLatticeOfDisksGivesPiOverFour) {
  Snapshot snapshot = CubicLattice(8, 2.0 * kRadius, kRadius, 2);
  snapshot.periodic[0] = snapshot.periodic[1] = true;
  const std::vector<std::optional<double>> cells = RadicalVoronoiCellMeasures(snapshot).value();
  const double phi = VolumeFractionInRegion(snapshot, CentralRegion(snapshot, 6.1 * kRadius), cells,
                                            ParticleSolidMeasures(snapshot).value())
                         .value();
  EXPECT_NEAR(phi, kPi / 4.0, kRelativeTolerance);
}

// Two spheres at x1 = L/4, x2 = 3L/4 in a closed cube of edge L: the radical plane sits at
// x* = (x1 + x2)/2 + (r1² − r2²)/(2 (x2 − x1)), so cell 1 has volume x* L².
TEST(VoronoiTest, RadicalPlaneOfTwoUnequalSpheres) {
  const double edge = 4e-3, r1 = 1.0e-3, r2 = 0.5e-3;
  const double x1 = 0.25 * edge, x2 = 0.75 * edge;
  VoronoiContainer box;
  box.max = Eigen::Vector3d::Constant(edge);
  const std::vector<std::optional<double>> cells =
      RadicalVoronoiCellMeasures({Eigen::Vector3d(x1, 2e-3, 2e-3), Eigen::Vector3d(x2, 2e-3, 2e-3)},
                                 {r1, r2}, box)
          .value();
  const double plane = 0.5 * (x1 + x2) + (r1 * r1 - r2 * r2) / (2.0 * (x2 - x1));
  EXPECT_NEAR(*cells[0], plane * edge * edge, kRelativeTolerance * edge * edge * edge);
  EXPECT_NEAR(*cells[1], (edge - plane) * edge * edge, kRelativeTolerance * edge * edge * edge);
}

// Random weakly-polydisperse spheres in a periodic box: cells tile the box exactly.
TEST(VoronoiTest, PolydisperseCellsTileThePeriodicBox) {
  Rng rng(17);
  const double edge = 10e-3;
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
  for (int i = 0; i < 400; ++i) {
    positions.emplace_back(rng.Uniform(0, edge), rng.Uniform(0, edge), rng.Uniform(0, edge));
    radii.push_back(0.5 * rng.TruncatedNormal(1.125e-3, 0.04e-3, 1.0e-3, 1.25e-3));
  }
  VoronoiContainer box;
  box.max = Eigen::Vector3d::Constant(edge);
  box.periodic = {true, true, true};
  const std::vector<std::optional<double>> cells =
      RadicalVoronoiCellMeasures(positions, radii, box).value();
  double total = 0.0;
  for (const std::optional<double>& cell : cells) total += cell.value_or(0.0);
  EXPECT_NEAR(total, edge * edge * edge, kRelativeTolerance * edge * edge * edge);
}

// A simple cubic packing of 1 mm spheres, spacing a = 1.25 mm, five layers between a plane at
// x = 0 (normal +x) and one at x = 5a (normal −x), periodic in y and z, in a box that reaches
// 2.5 mm past both planes (as the drum configs' domain does). With the faces on the planes every
// cell is the lattice cube a³; in the box alone the front layer's cells reach its face.
TEST(VoronoiTest, CellsAgainstWallPlanesAreClippedByThem) {
  const double a = 1.25e-3, d = 1e-3, margin = 2.5e-3;
  VoronoiContainer box;
  box.min = Eigen::Vector3d(-margin, 0.0, 0.0);
  box.max = Eigen::Vector3d(5 * a + margin, 4 * a, 4 * a);
  box.periodic = {false, true, true};
  const std::vector<Eigen::Hyperplane<double, 3>> walls = {
      {Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()},
      {-Eigen::Vector3d::UnitX(), Eigen::Vector3d(5 * a, 1.0, -2.0)}};
  const VoronoiContainer walled = ContainerOnWallPlanes(box, walls);
  EXPECT_EQ(walled.min.x(), 0.0);
  EXPECT_EQ(walled.max.x(), 5 * a);
  EXPECT_EQ(walled.min.tail<2>(), box.min.tail<2>());
  EXPECT_EQ(walled.max.tail<2>(), box.max.tail<2>());
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        positions.emplace_back((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a);
  const std::vector<double> radii(positions.size(), 0.5 * d);
  absl::StatusOr<std::vector<std::optional<double>>> cells =
      RadicalVoronoiCellMeasures(positions, radii, walled);
  ASSERT_TRUE(cells.ok()) << cells.status();
  for (size_t p = 0; p < positions.size(); ++p) {
    ASSERT_TRUE((*cells)[p].has_value()) << p;
    EXPECT_NEAR(*(*cells)[p], a * a * a, kRelativeTolerance * a * a * a) << p;
  }
  cells = RadicalVoronoiCellMeasures(positions, radii, box);
  ASSERT_TRUE(cells.ok()) << cells.status();
  // The front layer's cell runs from 4a (half-way to the layer behind) to the box face
  // 5a + 2.5 mm: a + 2.5 mm = 3a long, so its φ is a third of the bed's.
  EXPECT_NEAR(*(*cells).back(), (a + margin) * a * a, kRelativeTolerance * a * a * a);
}

TEST(VoronoiTest, OnlyPlanesAlongAnAxisInsideANonPeriodicBoxMoveItsFaces) {
  VoronoiContainer box;
  box.min = Eigen::Vector3d(0.0, 0.0, 0.0);
  box.max = Eigen::Vector3d(1.0, 2.0, 3.0);
  box.periodic = {false, true, false};
  const auto moved = [&box](const Eigen::Vector3d& normal, const Eigen::Vector3d& point) {
    return ContainerOnWallPlanes(box, {Eigen::Hyperplane<double, 3>(normal, point)});
  };
  // Along z, inside: the low face moves up (normal +z), or the high one down (normal −z).
  EXPECT_EQ(moved(Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.5, 0.5, 0.25)).min.z(), 0.25);
  EXPECT_EQ(moved(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.5, 0.5, 2.5)).max.z(), 2.5);
  // Left as it is: a periodic axis, a tilted plane, a plane outside or on a face.
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> unchanged = {
      {Eigen::Vector3d::UnitY(), Eigen::Vector3d(0.5, 1.0, 1.0)},
      {Eigen::Vector3d(0.0, 0.6, 0.8), Eigen::Vector3d(0.5, 1.0, 1.0)},
      {Eigen::Vector3d::UnitX(), Eigen::Vector3d(-0.5, 1.0, 1.0)},
      {-Eigen::Vector3d::UnitX(), Eigen::Vector3d(1.0, 1.0, 1.0)}};
  for (const auto& [normal, point] : unchanged) {
    const VoronoiContainer same = moved(normal, point);
    EXPECT_EQ(same.min, box.min) << normal.transpose();
    EXPECT_EQ(same.max, box.max) << normal.transpose();
  }
}

TEST(VoronoiTest, ErrorsAreReported) {
  VoronoiContainer empty;
  EXPECT_FALSE(RadicalVoronoiCellMeasures({Eigen::Vector3d::Zero()}, {1.0}, empty).ok());
  Snapshot snapshot = CubicLattice(2, 2.0 * kRadius, kRadius, 3);
  snapshot.particles.shape_ids = {0, 0, 0, 0, 0, 0, 0, 0};
  EXPECT_FALSE(ParticleSolidMeasures(snapshot).ok());  // level-set shapes need a density
  Region far;
  far.center_F = Eigen::Vector3d::Constant(1.0);
  far.size_F = Eigen::Vector3d::Constant(1e-3);
  EXPECT_EQ(VolumeFractionInRegion(snapshot, far, std::vector<std::optional<double>>(8, 1.0),
                                   std::vector<double>(8, 1.0))
                .status()
                .code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace granular::analysis
