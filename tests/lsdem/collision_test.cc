// LS-DEM binary collisions against the DEM sphere/disk (thesis Appendix A: with the
// max-penetration rule LS-DEM converges to DEM as surface nodes are added).
//
// Two identical LS spheres (3D) or disks (2D), R = 1 mm, collide head-on in the engine; so do two
// DEM spheres/disks of the same mass. The linear spring-dashpot gives restitution e and duration
// t_c = π / sqrt(k/m* − γ²/4m*²) independently of the impact speed (dem_test_util.h). LS-DEM
// sees the overlap through the deepest surface node only, which sits at an angle θ ~ node
// spacing from the line of centres: the contact starts late by an offset ~ R θ² and the normal
// (∇φ at that node) is tilted by ~θ, so e and t_c carry errors ~ θ²: θ² ∝ 1/N in 3D and 1/N² in
// 2D. The grid adds an O(h²/R) error in φ (h = R/16: ~5e-4 R, 1 % of the 0.05 R peak overlap).
#include <cmath>
#include <cstdio>
#include <vector>

#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kRadius = 1e-3;           // [m]
constexpr double kDensity = 2500.0;        // [kg/m³]
constexpr double kThickness = 1e-3;        // 2D disks [m]
constexpr double kApproachSpeed = 0.1;     // relative [m/s]
constexpr double kPeakOverlap = 0.05 * kRadius;  // sets k_n [m]
constexpr double kRestitution = 0.7;
constexpr double kGridSpacing = kRadius / 16.0;

struct CollisionResult {
  double restitution = 0.0;
  double duration = 0.0;      // [s]
  double onset_gap = 0.0;     // centre distance − 2R when contact began [m]
};

// Runs a head-on collision; `shape` < 0: DEM bodies of mass `mass`.
CollisionResult Collide(int dimension, const ShapeTable& table, int shape, double mass) {
  const double effective_mass = 0.5 * mass;
  const double stiffness =
      effective_mass * (kApproachSpeed / kPeakOverlap) * (kApproachSpeed / kPeakOverlap);
  const double t_c = dem_test::AnalyticCollisionTime(
      effective_mass, stiffness,
      dem_test::AnalyticDamping(kRestitution, effective_mass, stiffness));
  SystemSettings settings;
  settings.dimension = dimension;
  settings.box = dem_test::OpenBox(20.0 * kRadius);
  settings.time_step = t_c / 200.0;
  settings.neighbor_skin = 0.2 * kRadius;
  settings.threads = 1;
  settings.level_set_contact.options.rule = LevelSetContactRule::kMaxPenetration;
  Particles particles;
  const double gap = 0.03 * kRadius;
  const Eigen::Vector3d x1(-(kRadius + 0.5 * gap), 0.0, 0.0);
  const Eigen::Vector3d x2(kRadius + 0.5 * gap, 0.0, 0.0);
  // A fixed, generic orientation so no node sits on the line of centres by construction.
  const Eigen::Quaterniond q1 =
      dimension == 3 ? Eigen::Quaterniond(0.9, 0.3, -0.2, 0.25).normalized()
                     : Eigen::Quaterniond(Eigen::AngleAxisd(0.37, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond q2 =
      dimension == 3 ? Eigen::Quaterniond(0.4, -0.7, 0.5, 0.3).normalized()
                     : Eigen::Quaterniond(Eigen::AngleAxisd(-1.21, Eigen::Vector3d::UnitZ()));
  if (shape < 0) {
    const double factor = dimension == 3 ? dem_test::kSphereInertiaFactor
                                         : dem_test::kDiskInertiaFactor;
    particles.Add(1, x1, kRadius, mass, factor, 0, Particles::kFree);
    particles.Add(2, x2, kRadius, mass, factor, 0, Particles::kFree);
  } else {
    lsdem_test::AddBody(*table, shape, 1, x1, q1, kDensity, &particles, kThickness);
    lsdem_test::AddBody(*table, shape, 2, x2, q2, kDensity, &particles, kThickness);
  }
  particles.velocity[0] = Eigen::Vector3d(0.5 * kApproachSpeed, 0.0, 0.0);
  particles.velocity[1] = Eigen::Vector3d(-0.5 * kApproachSpeed, 0.0, 0.0);
  DemSystem system(settings, std::move(particles), {},
                   dem_test::UniformPairTable(1, dem_test::RestitutionContact(stiffness,
                                                                              kRestitution)),
                   table);
  system.Initialize();
  CollisionResult result;
  int touching_steps = 0;
  bool began = false;
  for (int step = 0; step < 2000; ++step) {
    EXPECT_TRUE(system.Step().ok());
    const bool touching = system.ContactCount() > 0;
    if (touching && !began) {
      began = true;
      const Particles& p = system.particles();
      result.onset_gap = (p.position[0] - p.position[1]).norm() - 2.0 * kRadius;
    }
    if (touching) ++touching_steps;
    if (began && !touching) break;
  }
  EXPECT_TRUE(began);
  const Particles& p = system.particles();
  const int first = p.id[0] == 1 ? 0 : 1;
  const double relative_after = (p.velocity[1 - first] - p.velocity[first]).x();
  result.restitution = relative_after / kApproachSpeed;
  result.duration = touching_steps * settings.time_step;
  return result;
}

void CheckConvergence(int dimension, const std::vector<int>& node_counts, double error_scale,
                      double exponent) {
  std::vector<LevelSetShape> shapes;
  for (int nodes : node_counts) {
    shapes.push_back(lsdem_test::MakeShape(dimension == 3 ? Sphere(kRadius) : Disk(kRadius),
                                           kGridSpacing, nodes));
  }
  const ShapeTable table = lsdem_test::MakeTable(shapes);
  // The DEM reference has the LS body's mass (the level set's volume is within O(h²) of πR²
  // or 4/3 πR³), so only the contact geometry differs.
  const double mass = lsdem_test::ShapeMass(shapes.back(), kDensity, kThickness);
  const CollisionResult dem = Collide(dimension, nullptr, -1, mass);
  std::printf("%dD DEM: e = %.5f, t_c = %.5e s\n", dimension, dem.restitution, dem.duration);
  double first_gap_error = 0.0;
  for (size_t k = 0; k < node_counts.size(); ++k) {
    const CollisionResult ls = Collide(dimension, table, static_cast<int>(k), mass);
    const double e_error = std::abs(ls.restitution - dem.restitution);
    const double t_error = std::abs(ls.duration - dem.duration) / dem.duration;
    const double gap_error = std::abs(ls.onset_gap - dem.onset_gap) / kRadius;
    std::printf("%dD LS N = %4d: e = %.5f (|Δe| %.2e), t_c = %.5e s (%.2e rel), onset gap "
                "error %.2e R\n",
                dimension, node_counts[k], ls.restitution, e_error, ls.duration, t_error,
                gap_error);
    // Tolerance ~ θ² ∝ N^-exponent (header), plus the step resolution of t_c (1/200) and the
    // O(h²/R) grid error (1e-2 of the overlap).
    const double tolerance = error_scale * std::pow(node_counts[k], -exponent);
    EXPECT_LT(e_error, tolerance + 0.01) << "N = " << node_counts[k];
    EXPECT_LT(t_error, tolerance + 0.01) << "N = " << node_counts[k];
    EXPECT_LT(gap_error, tolerance + 0.001) << "N = " << node_counts[k];
    if (k == 0) first_gap_error = gap_error;
    if (k + 1 == node_counts.size()) {
      // Refinement must pay: the contact onset error falls by at least half of the θ² ratio.
      EXPECT_LT(gap_error, first_gap_error *
                               (0.5 + 0.5 * std::pow(static_cast<double>(node_counts[0]) /
                                                         node_counts[k], exponent)) +
                               1e-4);
    }
  }
  // DEM itself against the analytic e (step resolution and the O(Δt) dashpot error).
  EXPECT_NEAR(dem.restitution, kRestitution, 0.01);
}

TEST(LevelSetCollisionTest, DiskConvergesToDemWithNodes) {
  // 2D: θ = π/N, offset ~ R θ²/2 ≈ 5/N²; the bound 10/N² keeps a factor 2.
  CheckConvergence(2, {30, 50, 70, 200}, 10.0, 2.0);
}

TEST(LevelSetCollisionTest, SphereConvergesToDemWithNodes) {
  // 3D: θ² ~ 4π/N (one node per 4π/N steradians). The tilted normal's line of action misses
  // the master's centre, so part of the energy goes into spin and e drops: measured |Δe| = 0.25,
  // 0.042, 0.020 at N = 50, 200, 800 (the last near the O(h²/R) grid floor); bound 15/N + 0.01.
  CheckConvergence(3, {50, 200, 800}, 15.0, 1.0);
}

}  // namespace
}  // namespace granular
