#include "analysis/voronoi/voronoi.h"

#include <cmath>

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
