#include "analysis/coarse_grain/coarse_grain.h"

#include <cmath>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kDiameter = 1.125e-3;      // d̄ [m]
constexpr double kShearRate = 20.0;         // γ̇_0 [1/s]
constexpr double kContactForce = 2e-4;      // [N]
constexpr double kSolidDensity = 2450.0;    // ρ_s [kg/m^3], glass
constexpr double kDrumSpeed = 33.69 * kDegreesToRadians;  // ω [rad/s]
constexpr int kNx = 8, kNy = 24, kNz = 12;  // periodic simple cubic lattice of spacing d̄
// Round-off of sums of a few thousand O(1)-relative terms.
constexpr double kRelative = 1e-9;

// Frame F has the lattice at (i, j, k) d̄; in F the velocity is simple shear
// v = (0, γ̇_0 (z − z_0), 0) and every lattice bond (periodic) carries a compressive force F.
Snapshot ShearedLattice(const Frame& frame) {
  Snapshot snapshot;
  const double z0 = 4.0 * kDiameter;
  auto world = [&frame](const Eigen::Vector3d& p_F) {
    return Eigen::Vector3d(frame.origin_W + frame.rotation_WF * p_F);
  };
  auto id = [](int i, int j, int k) { return static_cast<int64_t>(i + kNx * (j + kNy * k)); };
  for (int k = 0; k < kNz; ++k) {
    for (int j = 0; j < kNy; ++j) {
      for (int i = 0; i < kNx; ++i) {
        const Eigen::Vector3d p_F = Eigen::Vector3d((i + 0.5), (j + 0.5), (k + 0.5)) * kDiameter;
        snapshot.particles.ids.push_back(id(i, j, k));
        snapshot.particles.positions.push_back(world(p_F));
        snapshot.particles.velocities.push_back(
            frame.rotation_WF * Eigen::Vector3d(0.0, kShearRate * (p_F.z() - z0), 0.0));
        snapshot.particles.radii.push_back(0.5 * kDiameter);
        snapshot.particles.masses.push_back(1e-6);
        for (int axis = 0; axis < 3; ++axis) {
          const int ni = (i + (axis == 0)) % kNx, nj = (j + (axis == 1)) % kNy,
                    nk = (k + (axis == 2)) % kNz;
          const Eigen::Vector3d branch_F = kDiameter * Eigen::Vector3d::Unit(axis);
          ContactFrame& c = snapshot.contacts;
          c.first_ids.push_back(id(i, j, k));
          c.second_ids.push_back(id(ni, nj, nk));
          c.wall_indices.push_back(-1);
          c.points.push_back(world(p_F + 0.5 * branch_F));
          c.normals.push_back(-(frame.rotation_WF * Eigen::Vector3d::Unit(axis)));
          c.normal_forces.push_back(-kContactForce *
                                    (frame.rotation_WF * Eigen::Vector3d::Unit(axis)));
          c.tangential_forces.push_back(Eigen::Vector3d::Zero());
          c.branch_vectors.push_back(frame.rotation_WF * branch_F);
        }
      }
    }
  }
  snapshot.domain_min = Eigen::Vector3d::Zero();
  snapshot.domain_max = Eigen::Vector3d(kNx, kNy, kNz) * kDiameter;
  snapshot.periodic[0] = snapshot.periodic[1] = snapshot.periodic[2] = true;
  return snapshot;
}

// Grid on lattice points i = 2..5, k = 3..8 at y = 12.5 d̄. Boxes 2.5 × 20.5 × 2.5 d̄ keep every
// lattice point and bond midpoint off the box faces: each box holds 3 × 21 × 3 particles and
// 126 x-, 180 y- and 126 z-bonds.
CoarseGrainGrid LatticeGrid(const Frame& frame) {
  CoarseGrainGrid grid;
  grid.frame = frame;
  for (int i = 2; i <= 5; ++i) grid.x_values.push_back((i + 0.5) * kDiameter);
  for (int k = 3; k <= 8; ++k) grid.z_values.push_back((k + 0.5) * kDiameter);
  grid.y_center = 12.5 * kDiameter;
  grid.box_size = Eigen::Vector3d(2.5, 20.5, 2.5) * kDiameter;
  return grid;
}

CoarseGrainOptions Options(bool volume_fraction) {
  CoarseGrainOptions options;
  options.mean_diameter = kDiameter;
  options.solid_density = kSolidDensity;
  options.drum_angular_speed = kDrumSpeed;
  options.compute_volume_fraction = volume_fraction;
  return options;
}

void ExpectAnalyticFields(const CoarseGrainedFields& fields) {
  const double volume = 2.5 * 20.5 * 2.5 * kDiameter * kDiameter * kDiameter;
  const double unit = kContactForce * kDiameter / volume;  // F d̄ / V [Pa]
  const double pressure = unit * (126 + 180 + 126) / 3.0;
  // s = F d̄/V · diag(18, −36, 18), so τ = sqrt(s:s/2) = sqrt(972) F d̄/V.
  const double shear_stress = std::sqrt(972.0) * unit;
  for (int iz = 0; iz < fields.grid.z_count(); ++iz) {
    for (int ix = 0; ix < fields.grid.x_count(); ++ix) {
      const BoxFields& box = fields.at(ix, iz);
      ASSERT_TRUE(box.velocity.has_value());
      EXPECT_DOUBLE_EQ(box.mean_particle_count, 189.0);
      EXPECT_NEAR(box.velocity->y(), kShearRate * (box.z - 4.0 * kDiameter),
                  kRelative * kShearRate * kDiameter);
      // Simple shear v_y = γ̇_0 z: γ̇_yz = γ̇_0/2, |γ̇^d| = γ̇_0 (central or one-sided alike).
      ASSERT_TRUE(box.shear_rate_magnitude.has_value());
      EXPECT_NEAR((*box.shear_rate)(1, 2), 0.5 * kShearRate, kRelative * kShearRate);
      EXPECT_NEAR(*box.shear_rate_magnitude, kShearRate, kRelative * kShearRate);
      // Three equally weighted layers at z_c, z_c ± d̄: δv = γ̇_0 d̄ sqrt(2/3).
      EXPECT_NEAR(*box.velocity_fluctuation, kShearRate * kDiameter * std::sqrt(2.0 / 3.0),
                  1e-6 * kShearRate * kDiameter);
      EXPECT_NEAR(*box.pressure, pressure, kRelative * pressure);
      EXPECT_NEAR(*box.shear_stress, shear_stress, kRelative * pressure);
      EXPECT_NEAR(*box.friction_ratio, shear_stress / pressure, kRelative);
      EXPECT_NEAR(*box.inertial_number,
                  kShearRate * kDiameter * std::sqrt(kSolidDensity / pressure), 1e-8);
      EXPECT_NEAR(*box.local_deformation, kShearRate * kPi / kDrumSpeed, 1e-8);
      EXPECT_DOUBLE_EQ(*box.coordination_number, 6.0);
      // χ^c ∝ diag(126, 180, 126): major along y, so θ_c = θ_f = 0 in the y-z plane, δθ = 0.
      ASSERT_TRUE(box.theta_c.has_value() && box.theta_f.has_value());
      EXPECT_NEAR(std::sin(*box.theta_c), 0.0, 1e-9);
      EXPECT_NEAR(*box.misalignment, 0.0, 1e-9);
      // Axisymmetric about y with χ^c_yy − 1/3 = 180/432 − 1/3 = 1/12: a = (15/2)(3/2)/12.
      ASSERT_TRUE(box.contact_anisotropy.has_value() && box.force_anisotropy.has_value());
      EXPECT_NEAR(*box.contact_anisotropy, 0.9375, 1e-12);
      EXPECT_NEAR(*box.force_anisotropy, 0.9375, 1e-12);
      // s ∝ diag(18, −36, 18) has two equal largest eigenvalues: no major axis, so no α.
      EXPECT_FALSE(box.codirectionality_misalignment.has_value());
    }
  }
}

// Two frames whose force-transmission direction tilts by +15° and by −15° from a contact
// direction fixed along y: the time-averaged tensors are aligned (δθ = 0), each frame is not.
// Normals (0, cos 30°, ±sin 30°) carry |f| = 2 and 1 (then 1 and 2): χ^f_yz / (χ^f_yy − χ^f_zz)
// = sin 60° (1/3) / cos 60°, so θ_f = ±½ atan(tan 60° / 3) = ±15°, θ_c = 0.
TEST(CoarseGrainTest, PerSnapshotMisalignmentAveragesEachFramesAngle) {
  Frame frame;
  CoarseGrainGrid grid;
  grid.frame = frame;
  grid.x_values = {0.0};
  grid.z_values = {0.0};
  grid.y_center = 0.0;
  grid.box_size = Eigen::Vector3d(4, 4, 4) * kDiameter;
  auto frame_with_forces = [](double first, double second) {
    Snapshot snapshot;
    const double phi = 30.0 * kDegreesToRadians;
    for (int k = 0; k < 2; ++k) {
      snapshot.particles.ids.push_back(k);
      snapshot.particles.positions.push_back(Eigen::Vector3d(0, (k - 0.5) * kDiameter, 0));
      snapshot.particles.velocities.push_back(Eigen::Vector3d::Zero());
      snapshot.particles.radii.push_back(0.5 * kDiameter);
      snapshot.particles.masses.push_back(1e-6);
    }
    for (int c = 0; c < 2; ++c) {
      const Eigen::Vector3d n(0.0, std::cos(phi), c == 0 ? std::sin(phi) : -std::sin(phi));
      const double f = c == 0 ? first : second;
      ContactFrame& contacts = snapshot.contacts;
      contacts.first_ids.push_back(0);
      contacts.second_ids.push_back(1);
      contacts.wall_indices.push_back(-1);
      contacts.points.push_back(Eigen::Vector3d::Zero());
      contacts.normals.push_back(n);
      contacts.normal_forces.push_back(f * kContactForce * n);
      contacts.tangential_forces.push_back(Eigen::Vector3d::Zero());
      contacts.branch_vectors.push_back(kDiameter * n);
    }
    snapshot.domain_min = Eigen::Vector3d::Constant(-4 * kDiameter);
    snapshot.domain_max = Eigen::Vector3d::Constant(4 * kDiameter);
    return snapshot;
  };
  absl::StatusOr<CoarseGrainAccumulator> accumulator =
      CoarseGrainAccumulator::Create(grid, Options(false));
  ASSERT_TRUE(accumulator.ok()) << accumulator.status();
  ASSERT_TRUE(accumulator->Add(frame_with_forces(2.0, 1.0)).ok());
  ASSERT_TRUE(accumulator->Add(frame_with_forces(1.0, 2.0)).ok());
  absl::StatusOr<CoarseGrainedFields> fields = accumulator->Finish();
  ASSERT_TRUE(fields.ok()) << fields.status();
  const BoxFields& box = fields->at(0, 0);
  ASSERT_TRUE(box.misalignment.has_value() && box.misalignment_per_snapshot.has_value());
  EXPECT_NEAR(*box.misalignment, 0.0, 1e-12);
  EXPECT_NEAR(*box.misalignment_per_snapshot, 15.0 * kDegreesToRadians, 1e-12);
  // Every normal lies in the y-z flow plane, so the 3D axes do too and give the same angles.
  ASSERT_TRUE(box.misalignment_3d.has_value() && box.misalignment_3d_per_snapshot.has_value());
  EXPECT_NEAR(*box.misalignment_3d, 0.0, 1e-7);
  EXPECT_NEAR(*box.misalignment_3d_per_snapshot, 15.0 * kDegreesToRadians, 1e-7);
}

// Three boxes along z, each with a pair of beads moving at v_y = γ̇_0 z and three contacts at its
// centre: along x (|f| = 3F), along n_1 (2F) and along n_2 (F), n_1 ⊥ n_2 in the y-z plane with
// n_2 at 65° from y. σ = −Σ |f| d̄ n n / V is least compressive along n_2, so the major axis of s
// is n_2, while that of γ̇^d is at 45°: α = 20°. χ^c is isotropic (a_c = 0); χ^f has the
// deviator (1/6, 0, −1/6) in the (x, n_1, n_2) basis: a_f = (15/2) sqrt(3/2 · 2/36).
TEST(CoarseGrainTest, StressTurnedFromTheShearAxesGivesItsCodirectionalityAngle) {
  const double angle = 65.0 * kDegreesToRadians;
  const Eigen::Vector3d n_2(0.0, std::cos(angle), std::sin(angle));
  const Eigen::Vector3d n_1(0.0, -std::sin(angle), std::cos(angle));
  const Eigen::Vector3d directions[3] = {Eigen::Vector3d::UnitX(), n_1, n_2};
  const double magnitudes[3] = {3.0, 2.0, 1.0};
  Snapshot snapshot;
  for (int level = -1; level <= 1; ++level) {
    const double z = level * kDiameter;
    for (int side = 0; side < 2; ++side) {
      snapshot.particles.ids.push_back(2 * (level + 1) + side);
      snapshot.particles.positions.push_back(Eigen::Vector3d(0, (side - 0.5) * kDiameter, z));
      snapshot.particles.velocities.push_back(Eigen::Vector3d(0, kShearRate * z, 0));
      snapshot.particles.radii.push_back(0.5 * kDiameter);
      snapshot.particles.masses.push_back(1e-6);
    }
    for (int c = 0; c < 3; ++c) {
      ContactFrame& contacts = snapshot.contacts;
      contacts.first_ids.push_back(2 * (level + 1));
      contacts.second_ids.push_back(2 * (level + 1) + 1);
      contacts.wall_indices.push_back(-1);
      contacts.points.push_back(Eigen::Vector3d(0, 0, z));
      contacts.normals.push_back(directions[c]);
      contacts.normal_forces.push_back(magnitudes[c] * kContactForce * directions[c]);
      contacts.tangential_forces.push_back(Eigen::Vector3d::Zero());
      contacts.branch_vectors.push_back(-kDiameter * directions[c]);
    }
  }
  snapshot.domain_min = Eigen::Vector3d::Constant(-4 * kDiameter);
  snapshot.domain_max = Eigen::Vector3d::Constant(4 * kDiameter);
  CoarseGrainGrid grid;
  grid.x_values = {0.0};
  grid.z_values = {-kDiameter, 0.0, kDiameter};
  grid.box_size = Eigen::Vector3d(4, 4, 1) * kDiameter;
  const CoarseGrainedFields fields = CoarseGrain({snapshot}, grid, Options(false)).value();
  for (int iz = 0; iz < 3; ++iz) {
    const BoxFields& box = fields.at(0, iz);
    ASSERT_TRUE(box.codirectionality_misalignment.has_value()) << iz;
    EXPECT_NEAR(*box.codirectionality_misalignment, 20.0 * kDegreesToRadians, 1e-7) << iz;
    ASSERT_TRUE(box.contact_anisotropy.has_value() && box.force_anisotropy.has_value());
    EXPECT_NEAR(*box.contact_anisotropy, 0.0, 1e-12);
    EXPECT_NEAR(*box.force_anisotropy, 7.5 * std::sqrt(1.5 * 2.0 / 36.0), 1e-12);
  }
}

TEST(CoarseGrainTest, SimpleShearInARotatedFrameGivesBackItsRate) {
  Frame frame;
  frame.origin_W = Eigen::Vector3d(0.1, -0.2, 0.05);
  frame.rotation_WF =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, 0.2, -0.3).normalized()).toRotationMatrix();
  const Snapshot snapshot = ShearedLattice(frame);
  const CoarseGrainedFields fields =
      CoarseGrain({snapshot, snapshot}, LatticeGrid(frame), Options(false)).value();
  EXPECT_EQ(fields.snapshot_count, 2);
  ExpectAnalyticFields(fields);
  EXPECT_FALSE(fields.at(0, 0).volume_fraction.has_value());
  const std::vector<WidthAverage> speed = WidthAveraged(
      fields, [](const BoxFields& box) { return box.speed; });
  ASSERT_EQ(speed.size(), 6u);
  EXPECT_EQ(speed[2].count, 4);
  EXPECT_NEAR(*speed[2].mean, kShearRate * std::abs(speed[2].z - 4.0 * kDiameter),
              kRelative * kShearRate * kDiameter);
  EXPECT_NEAR(speed[2].spread, 0.0, 1e-9 * kShearRate * kDiameter);
}

// Axis-aligned version in the periodic domain: the radical Voronoi cells are cubes of edge d̄
// around spheres of diameter d̄, so φ = π/6 in every box.
TEST(CoarseGrainTest, VolumeFractionOfTouchingCubicLatticeIsPiOverSix) {
  const Frame frame;
  const CoarseGrainedFields fields =
      CoarseGrain({ShearedLattice(frame)}, LatticeGrid(frame), Options(true)).value();
  ExpectAnalyticFields(fields);
  for (const BoxFields& box : fields.boxes) {
    ASSERT_TRUE(box.volume_fraction.has_value());
    EXPECT_NEAR(*box.volume_fraction, kPi / 6.0, 1e-9);
  }
}

// A wall across the last column of boxes: with the particle space ending at x = 6.25 d̄, the
// boxes at x = 5.5 d̄ (extent [4.25, 6.75] d̄) count 2.0 of their 2.5 d̄ width, so with the same
// contacts their P and τ read 2.5/2 of the lattice's, μ the same and I by sqrt(2/2.5); the
// other columns are whole. A space periodic along x, or a frame with no axis along x, leaves
// every box whole (the analytic fields of the lattice).
TEST(CoarseGrainTest, BoxesReachingPastAWallTakeTheirVolumeInside) {
  const Frame frame;
  const Snapshot lattice = ShearedLattice(frame);
  CoarseGrainOptions options = Options(false);
  VoronoiContainer space;
  space.min = lattice.domain_min;
  space.max = lattice.domain_max;
  space.max.x() = 6.25 * kDiameter;
  space.periodic = {false, true, true};
  options.particle_space = space;
  const CoarseGrainedFields walled = CoarseGrain({lattice}, LatticeGrid(frame), options).value();
  const CoarseGrainedFields whole =
      CoarseGrain({lattice}, LatticeGrid(frame), Options(false)).value();
  ExpectAnalyticFields(whole);
  for (int iz = 0; iz < walled.grid.z_count(); ++iz) {
    for (int ix = 0; ix < walled.grid.x_count(); ++ix) {
      const BoxFields& box = walled.at(ix, iz);
      const BoxFields& reference = whole.at(ix, iz);
      const double inside = ix + 1 == walled.grid.x_count() ? 2.0 / 2.5 : 1.0;
      EXPECT_NEAR(box.volume, reference.volume * inside, 1e-12 * reference.volume) << ix;
      EXPECT_NEAR(*box.pressure, *reference.pressure / inside, kRelative * *box.pressure) << ix;
      EXPECT_NEAR(*box.shear_stress, *reference.shear_stress / inside,
                  kRelative * *box.pressure) << ix;
      EXPECT_NEAR(*box.friction_ratio, *reference.friction_ratio, kRelative) << ix;
      EXPECT_NEAR(*box.inertial_number, *reference.inertial_number * std::sqrt(inside),
                  kRelative * *box.inertial_number) << ix;
    }
  }

  space.periodic[0] = true;
  options.particle_space = space;
  ExpectAnalyticFields(CoarseGrain({lattice}, LatticeGrid(frame), options).value());

  Frame turned;
  turned.rotation_WF =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1.0, 1.0, 1.0).normalized()).toRotationMatrix();
  const Snapshot turned_lattice = ShearedLattice(turned);
  // A plane x_W = const through the centre of the last column's first box: it crosses that box,
  // but along no frame axis.
  const CoarseGrainGrid turned_grid = LatticeGrid(turned);
  space.periodic = {false, false, false};
  space.min = Eigen::Vector3d::Constant(-1.0);
  space.max = Eigen::Vector3d::Constant(1.0);
  space.max.x() = (turned.rotation_WF * Eigen::Vector3d(turned_grid.x_values.back(),
                                                        turned_grid.y_center,
                                                        turned_grid.z_values.front())).x();
  options.particle_space = space;
  ExpectAnalyticFields(CoarseGrain({turned_lattice}, turned_grid, options).value());
}

TEST(CoarseGrainTest, EmptyBoxesAreUndefinedAndBadInputFails) {
  const Frame frame;
  CoarseGrainGrid grid = LatticeGrid(frame);
  grid.z_values.push_back(1.0);  // far outside the lattice: no particles, no contacts
  const CoarseGrainedFields fields =
      CoarseGrain({ShearedLattice(frame)}, grid, Options(false)).value();
  const BoxFields& empty = fields.at(0, grid.z_count() - 1);
  EXPECT_FALSE(empty.velocity.has_value());
  EXPECT_FALSE(empty.pressure.has_value());
  EXPECT_FALSE(empty.misalignment.has_value());
  EXPECT_FALSE(empty.inertial_number.has_value());
  EXPECT_FALSE(CoarseGrain({}, grid, Options(false)).ok());
  CoarseGrainOptions no_density = Options(false);
  no_density.solid_density = 0.0;
  EXPECT_FALSE(CoarseGrain({ShearedLattice(frame)}, grid, no_density).ok());
  const CoarseGrainGrid drum = DrumCentreGrid(frame, kDiameter, -8 * kDiameter, 9 * kDiameter,
                                              100 * kDiameter)
                                   .value();
  EXPECT_EQ(drum.x_count(), 18);
  EXPECT_EQ(drum.z_count(), 101);
  EXPECT_NEAR(drum.box_size.y(), 20 * kDiameter, 1e-15);
}

}  // namespace
}  // namespace granular::analysis
