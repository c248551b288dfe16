// A free asymmetric LS top in the engine (no contacts, no gravity): the NO_SQUISH rotor
// (rigid_body.h) inside the engine's kick-drift-kick passes must conserve the kinetic energy and
// the angular momentum, and reproduce the intermediate-axis (Dzhanibekov) flip.
//
// Body: an LS box with half-extents 3 x 2 x 1 mm, so I1 < I2 < I3 are well separated
// (I ∝ b² + c², a² + c², a² + b² = 5 : 10 : 13). Expected values:
//   * energy: NO_SQUISH is symplectic, error bounded at O((|ω| Δt)²) with no drift; at
//     |ω| Δt = 1e-3 the bound is ~1e-7, inside the required 1e-6 over 1e4 steps;
//   * L_W: every sub-rotation conserves it exactly, so only rounding (~1e-14 relative) remains;
//   * flip: spin about the intermediate axis with a 1e-3 perturbation grows at
//     λ = ω sqrt((I2 − I1)(I3 − I2) / (I1 I3)) ≈ 0.48 ω, so the body turns over (its intermediate
//     axis reverses against L) after ~ln(1e3)/λ ≈ 15/ω.
#include <cmath>
#include <cstdio>

#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kDensity = 2500.0;  // [kg/m³]
constexpr double kSpin = 10.0;       // |ω| [rad/s]

struct Top {
  ShapeTable table;
  std::unique_ptr<DemSystem> system;
};

Top MakeTop(const Eigen::Vector3d& omega_B, IntegratorScheme scheme) {
  Top top;
  top.table = lsdem_test::MakeTable(
      {lsdem_test::MakeShape(Box(Eigen::Vector3d(3e-3, 2e-3, 1e-3)), 0.25e-3, 50)});
  SystemSettings settings;
  settings.dimension = 3;
  settings.box = dem_test::OpenBox(0.05);
  settings.time_step = 1e-3 / kSpin;  // |ω| Δt = 1e-3
  settings.neighbor_skin = 1e-3;
  settings.scheme = scheme;
  settings.threads = 1;
  Particles particles;
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.8, 0.1, 0.5, -0.3).normalized();
  lsdem_test::AddBody(*top.table, 0, 1, Eigen::Vector3d::Zero(), q, kDensity, &particles);
  particles.angular_velocity[0] = q * omega_B;
  top.system = std::make_unique<DemSystem>(
      settings, std::move(particles), std::vector<WallEntry>{},
      dem_test::UniformPairTable(1, dem_test::RestitutionContact(1.0, 0.5)), top.table);
  top.system->Initialize();
  return top;
}

TEST(LevelSetFreeRotorTest, ConservesEnergyAndAngularMomentum) {
  for (IntegratorScheme scheme :
       {IntegratorScheme::kVelocityVerlet, IntegratorScheme::kCenteredDamped}) {
    // A generic spin (all three body components), |ω| = kSpin.
    Top top = MakeTop(kSpin * Eigen::Vector3d(0.6, 0.48, 0.64), scheme);
    DemSystem& system = *top.system;
    const double energy0 = system.KineticEnergy();
    const Eigen::Vector3d momentum0 = system.AngularMomentum();
    double max_energy_error = 0.0;
    double max_momentum_error = 0.0;
    for (int step = 0; step < 10000; ++step) {
      ASSERT_TRUE(system.Step().ok());
      max_energy_error =
          std::max(max_energy_error, std::abs(system.KineticEnergy() - energy0) / energy0);
      max_momentum_error = std::max(
          max_momentum_error, (system.AngularMomentum() - momentum0).norm() / momentum0.norm());
    }
    std::printf("scheme %d: max relative energy error %.2e, angular momentum error %.2e\n",
                static_cast<int>(scheme), max_energy_error, max_momentum_error);
    EXPECT_LT(max_energy_error, 1e-6);
    EXPECT_LT(max_momentum_error, 1e-12);  // rounding only (header)
    EXPECT_NEAR(system.particles().orientation[0].norm(), 1.0, 1e-14);
  }
}

TEST(LevelSetFreeRotorTest, IntermediateAxisFlips) {
  // Spin about body axis 2 (intermediate) with a 1e-3 perturbation.
  Top top = MakeTop(kSpin * Eigen::Vector3d(1e-3, 1.0, 1e-3), IntegratorScheme::kVelocityVerlet);
  DemSystem& system = *top.system;
  const Eigen::Vector3d direction = system.AngularMomentum().normalized();
  // 40/ω ≈ 2.7 e-folding times past the expected flip at 15/ω (header).
  const int steps = static_cast<int>(40.0 / (kSpin * system.settings().time_step));
  double min_alignment = 1.0;
  for (int step = 0; step < steps; ++step) {
    ASSERT_TRUE(system.Step().ok());
    const Eigen::Vector3d axis_W = system.particles().orientation[0] * Eigen::Vector3d::UnitY();
    min_alignment = std::min(min_alignment, axis_W.dot(direction));
  }
  std::printf("min alignment of the intermediate axis with L: %.4f\n", min_alignment);
  EXPECT_LT(min_alignment, -0.99);  // turned over
  // The same spin about the major axis is stable: the axis stays within ~1e-3 rad.
  Top stable = MakeTop(kSpin * Eigen::Vector3d(1e-3, 1e-3, 1.0), IntegratorScheme::kVelocityVerlet);
  const Eigen::Vector3d stable_direction = stable.system->AngularMomentum().normalized();
  double stable_alignment = 1.0;
  for (int step = 0; step < steps; ++step) {
    ASSERT_TRUE(stable.system->Step().ok());
    const Eigen::Vector3d axis_W =
        stable.system->particles().orientation[0] * Eigen::Vector3d::UnitZ();
    stable_alignment = std::min(stable_alignment, axis_W.dot(stable_direction));
  }
  EXPECT_GT(stable_alignment, 0.999);
}

}  // namespace
}  // namespace granular
