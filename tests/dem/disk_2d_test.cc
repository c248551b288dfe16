// 2D (SystemSettings.dimension = 2): disks of length L, contact stiffness from the thesis's
// cylinder-cylinder Hertz line contact (eq. 2.9-2.10):
//   F = k_n delta,   k_n = pi/4 E* L,   1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2,
// with the 3D-printed particles of Table 2.2: E = 0.0635 GPa, nu = 0.5, rho = 961 kg/m^3, and
// L = 0.02 m. Disk mass m = rho pi r^2 L, inertia 1/2 m r^2.
// At rest (no relative velocity) the dashpot and the tangential spring contribute nothing, so
// the pair force is k_n delta exactly up to the rounding of delta = r1 + r2 - |x1 - x2|
// (eps (r1 + r2)/delta ~ 5e-14 relative): checked to 1e-12.
// In 2D all out-of-plane motion must be exactly zero, even with an out-of-plane gravity
// component: forces z and torques x, y are zeroed, so z, v_z, omega_x, omega_y stay 0.0 bitwise.
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "granular/common/rng.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr double kYoungsModulus = 0.0635e9;  // [Pa], Table 2.2, 3D-printed
constexpr double kPoisson = 0.5;             // Table 2.2
constexpr double kDensity = 961.0;           // [kg/m^3], Table 2.2
constexpr double kDiskLength = 0.02;         // L [m]
constexpr double kForceRelativeTolerance = 1e-12;  // rounding of delta, see above

double DiskMass(double radius) { return kDensity * dem_test::kPiValue * radius * radius * kDiskLength; }

double ThesisStiffness() {
  const double inverse_effective_modulus =
      (1.0 - kPoisson * kPoisson) / kYoungsModulus + (1.0 - kPoisson * kPoisson) / kYoungsModulus;
  return dem_test::kPiValue / 4.0 * (1.0 / inverse_effective_modulus) * kDiskLength;
}

PairParameters ThesisContact() {
  PairParameters params = dem_test::RestitutionContact(ThesisStiffness(), 0.5);
  params.tangential_stiffness = 0.9 * params.normal_stiffness;  // beta = 0.9 (thesis §2.3)
  params.sliding_friction = 0.5;                                 // Table 2.3
  return params;
}

SystemSettings PlanarSettings() {
  SystemSettings settings;
  settings.dimension = 2;
  settings.box = dem_test::OpenBox(0.12);
  const double m = DiskMass(0.008);
  settings.time_step = dem_test::kPiValue * std::sqrt(0.5 * m / ThesisStiffness()) / 50.0;
  settings.neighbor_skin = 1e-3;
  settings.threads = 1;
  return settings;
}

TEST(Disk2dTest, PairForceIsThesisStiffnessTimesOverlap) {
  const double k_n = ThesisStiffness();
  // E* = E / (2 (1 - nu^2)) = 42.33 MPa, k_n = pi/4 E* L = 6.650e5 N/m.
  EXPECT_NEAR(k_n, 6.6497e5, 1e1);
  const double r1 = 0.010, r2 = 0.008, overlap = 1.0e-4;
  const Eigen::Vector3d direction(0.6, 0.8, 0.0);  // unit, from disk 1 to disk 2
  const Eigen::Vector3d x1(0.01, 0.02, 0.0);
  const Eigen::Vector3d x2 = x1 + (r1 + r2 - overlap) * direction;
  Particles particles;
  particles.Add(1, x1, r1, DiskMass(r1), dem_test::kDiskInertiaFactor, 0, Particles::kFree);
  particles.Add(2, x2, r2, DiskMass(r2), dem_test::kDiskInertiaFactor, 0, Particles::kFree);
  DemSystem system(PlanarSettings(), particles, {}, dem_test::UniformPairTable(1, ThesisContact()));
  system.Initialize();  // forces of the initial (held) configuration
  const Snapshot snapshot = system.MakeSnapshot(true);
  ASSERT_EQ(snapshot.contacts.size(), 1u);
  // The force acts on `first`, pushing it away from `second`.
  const Eigen::Vector3d away_from_second =
      snapshot.contacts.first_ids[0] == 1 ? Eigen::Vector3d(-direction) : direction;
  const Eigen::Vector3d expected = k_n * overlap * away_from_second;
  const Eigen::Vector3d& measured = snapshot.contacts.normal_forces[0];
  std::printf("2D pair force %.9e N vs k_n delta %.9e N\n", measured.norm(), k_n * overlap);
  EXPECT_LE((measured - expected).norm(), kForceRelativeTolerance * expected.norm());
  EXPECT_EQ(snapshot.contacts.tangential_forces[0].norm(), 0.0);
  // The same force is what the engine integrates: |F| = m |a| for each disk.
  const Particles& p = system.particles();
  for (int32_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(p.force[i].norm(), k_n * overlap, kForceRelativeTolerance * k_n * overlap);
  }
}

TEST(Disk2dTest, OutOfPlaneMotionStaysExactlyZero) {
  SystemSettings settings = PlanarSettings();
  settings.gravity = Eigen::Vector3d(0.0, -9.81, 3.0);  // deliberate out-of-plane component
  Rng rng(7);
  Particles particles;
  for (int n = 0; n < 12; ++n) {
    const double r = rng.Uniform(0.008, 0.010);
    // 20.5 mm lattice, diameters <= 20 mm: gaps of 0.5-4.5 mm, closed within ~1000 steps.
    particles.Add(n, Eigen::Vector3d(-0.03 + 0.0205 * (n % 4), 0.0105 + 0.0205 * (n / 4), 0.0), r,
                  DiskMass(r), dem_test::kDiskInertiaFactor, 0, Particles::kFree);
    particles.velocity.back() = Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), 0);
    particles.angular_velocity.back() = Eigen::Vector3d(0, 0, rng.Uniform(-20.0, 20.0));
  }
  PairParameters params = ThesisContact();
  params.rolling_model = RollingModel::kEpsd2;
  params.rolling_friction = 0.05;
  std::vector<WallEntry> walls = {
      dem_test::PlaneWall("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 1, true)};
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(2, params));
  system.Initialize();
  int64_t contact_steps = 0, floor_steps = 0;
  for (int s = 0; s < 4000; ++s) {
    const absl::Status status = system.Step();
    ASSERT_TRUE(status.ok()) << status.ToString();
    contact_steps += system.ContactCount();
    floor_steps += system.WallForce(0).squaredNorm() > 0.0 ? 1 : 0;
    const Particles& p = system.particles();
    for (int32_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p.position[i].z(), 0.0) << "step " << s << " id " << p.id[i];
      ASSERT_EQ(p.velocity[i].z(), 0.0) << "step " << s << " id " << p.id[i];
      ASSERT_EQ(p.angular_velocity[i].x(), 0.0) << "step " << s << " id " << p.id[i];
      ASSERT_EQ(p.angular_velocity[i].y(), 0.0) << "step " << s << " id " << p.id[i];
    }
  }
  EXPECT_GT(contact_steps, 0) << "no disk-disk contacts: the test exercised nothing";
  EXPECT_GT(floor_steps, 0) << "nothing reached the floor";
}

}  // namespace
}  // namespace granular
