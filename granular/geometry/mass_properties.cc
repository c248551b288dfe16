#include "granular/geometry/mass_properties.h"

#include <cmath>

#include "Eigen/Dense"
#include "granular/common/check.h"
#include "granular/common/constants.h"

namespace granular {
namespace {

// Column with its largest-magnitude component made positive: a sign convention that turns an
// eigenbasis close to the level-set axes into (nearly) the identity.
Eigen::Vector3d CanonicalSign(const Eigen::Vector3d& v) {
  int largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  return v[largest] < 0 ? Eigen::Vector3d(-v) : v;
}

// The level-set axis most perpendicular to `normal`, projected onto the plane ⟂ `normal`.
Eigen::Vector3d PerpendicularSourceAxis(const Eigen::Vector3d& normal) {
  int least = 0;
  normal.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d axis = Eigen::Vector3d::Unit(least);
  axis -= axis.dot(normal) * normal;
  return axis.normalized();
}

}  // namespace

double SmoothedHeaviside(double phi, double epsilon) {
  if (phi < -epsilon) return 0.0;
  if (phi > epsilon) return 1.0;
  return 0.5 * (1.0 + phi / epsilon + std::sin(kPi * phi / epsilon) / kPi);
}

double SmoothedDelta(double phi, double epsilon) {
  if (phi < -epsilon || phi > epsilon) return 0.0;
  return 0.5 / epsilon * (1.0 + std::cos(kPi * phi / epsilon));
}

void PrincipalFrame(const Eigen::Matrix3d& inertia, int dimension, Eigen::Vector3d* moments,
                    Eigen::Matrix3d* axes) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  if (dimension == 2) {
    const Eigen::Matrix2d planar = inertia.topLeftCorner<2, 2>();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(planar);
    const Eigen::Vector2d values = solver.eigenvalues();
    const double scale = std::max(std::abs(values[1]), std::abs(inertia(2, 2)));
    if (values[1] - values[0] > kDegenerateMomentTolerance * scale) {
      Eigen::Vector3d a0(solver.eigenvectors()(0, 0), solver.eigenvectors()(1, 0), 0.0);
      a0 = CanonicalSign(a0.normalized());
      r.col(0) = a0;
      r.col(1) = Eigen::Vector3d::UnitZ().cross(a0);
      r.col(2) = Eigen::Vector3d::UnitZ();
    }
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
    const Eigen::Vector3d values = solver.eigenvalues();
    const Eigen::Matrix3d vectors = solver.eigenvectors();
    const double scale = std::abs(values[2]);
    const bool tie01 = values[1] - values[0] <= kDegenerateMomentTolerance * scale;
    const bool tie12 = values[2] - values[1] <= kDegenerateMomentTolerance * scale;
    if (tie01 && tie12) {
      // Isotropic: any frame is principal; keep the level-set axes.
    } else if (tie01) {
      const Eigen::Vector3d a2 = CanonicalSign(vectors.col(2));
      const Eigen::Vector3d a0 = PerpendicularSourceAxis(a2);
      r.col(0) = a0;
      r.col(1) = a2.cross(a0);
      r.col(2) = a2;
    } else if (tie12) {
      const Eigen::Vector3d a0 = CanonicalSign(vectors.col(0));
      const Eigen::Vector3d a1 = PerpendicularSourceAxis(a0);
      r.col(0) = a0;
      r.col(1) = a1;
      r.col(2) = a0.cross(a1);
    } else {
      r.col(0) = CanonicalSign(vectors.col(0));
      r.col(1) = CanonicalSign(vectors.col(1));
      r.col(2) = r.col(0).cross(r.col(1));
    }
  }
  // Moments in the chosen frame (exact diagonal for non-degenerate cases, the degenerate value
  // repeated otherwise).
  const Eigen::Matrix3d diagonal = r.transpose() * inertia * r;
  *moments = diagonal.diagonal();
  *axes = r;
}

MassProperties ComputeMassProperties(const LevelSet& level_set,
                                     const MassPropertiesOptions& options) {
  GRANULAR_CHECK(options.smoothing_width_cells > 0.0);
  const int d = level_set.dimension();
  const double h = level_set.spacing();
  const double cell_measure = d == 2 ? h * h : h * h * h;
  const double epsilon = options.smoothing_width_cells * h;
  const Eigen::Vector3i& n = level_set.counts();

  MassProperties result;
  double volume = 0.0, area = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const double phi = level_set.NodeValue(i, j, k);
        if (phi > epsilon) continue;
        const double chi = 1.0 - SmoothedHeaviside(phi, epsilon);
        volume += chi;
        first_moment += chi * level_set.NodePosition(i, j, k);
        if (phi >= -epsilon) {
          area += SmoothedDelta(phi, epsilon) * level_set.NodeGradient(i, j, k).norm();
        }
      }
    }
  }
  GRANULAR_CHECK(volume > 0.0, "ComputeMassProperties: the level set encloses no solid");
  result.volume = volume * cell_measure;
  result.surface_area = area * cell_measure;
  result.centroid = first_moment / volume;

  // Second pass about the centroid (avoids the cancellation of the parallel-axis shift).
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const double phi = level_set.NodeValue(i, j, k);
        if (phi > epsilon) continue;
        const double chi = 1.0 - SmoothedHeaviside(phi, epsilon);
        const Eigen::Vector3d r = level_set.NodePosition(i, j, k) - result.centroid;
        inertia += chi * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
      }
    }
  }
  result.inertia_per_density = inertia * cell_measure;
  PrincipalFrame(result.inertia_per_density, d, &result.principal_moments_per_density,
                 &result.principal_axes);
  return result;
}

}  // namespace granular
