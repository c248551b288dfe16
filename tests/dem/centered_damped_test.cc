// Centred-difference integrator with global viscous damping (thesis eq. 2.11-2.16):
//   v^{n+1/2} = [(1 - xi dt/2) v^{n-1/2} + dt f/m] / (1 + xi dt/2),   x^{n+1} = x^n + dt v^{n+1/2}
// (and the same for omega with T/I).
// Free particle (f = 0): v_n = v0 q^n with q = (1 - xi dt/2)/(1 + xi dt/2), exactly -- the
// only error is rounding, about n/2 ulp after n multiplications (1e-14 for n = 200), so the
// check is 1e-12 relative. Constant force f = m g: the fixed point v* = (dt g/(1 + xi dt/2)) /
// (1 - q) = g/xi, the terminal velocity of m dv/dt = m g - xi m v.
#include <cmath>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr double kRoundingTolerance = 1e-12;  // relative, n/2 ulp after n = 200 steps

DemSystem MakeFreeParticle(const Eigen::Vector3d& gravity, double xi, double dt,
                           const Eigen::Vector3d& v0, const Eigen::Vector3d& omega0) {
  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.01);  // the dense cell grid scales with volume
  settings.gravity = gravity;
  settings.time_step = dt;
  settings.neighbor_skin = 1e-4;
  settings.scheme = IntegratorScheme::kCenteredDamped;
  settings.global_damping = xi;
  settings.threads = 1;
  Particles particles;
  const double radius = 1e-3;
  particles.Add(7, Eigen::Vector3d::Zero(), radius, dem_test::SphereMass(radius, 961.0),
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = v0;
  particles.angular_velocity[0] = omega0;
  DemSystem system(settings, particles, {}, PairTable(1));
  system.Initialize();
  return system;
}

TEST(CenteredDampedTest, FreeParticleDecaysGeometrically) {
  const double xi = 1.0e4;  // [1/s], the thesis's order of magnitude (xi ~ 1e4, §2.3)
  const double dt = 1.0e-5;
  const Eigen::Vector3d v0(0.3, -0.2, 0.1), omega0(5.0, 0.0, -2.0);
  DemSystem system = MakeFreeParticle(Eigen::Vector3d::Zero(), xi, dt, v0, omega0);
  const double q = (1.0 - xi * dt / 2.0) / (1.0 + xi * dt / 2.0);
  for (int n = 1; n <= 200; ++n) {
    ASSERT_TRUE(system.Step().ok());
    const double factor = std::pow(q, n);
    const Particles& p = system.particles();
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(p.velocity[0][axis], v0[axis] * factor,
                  kRoundingTolerance * std::abs(v0[axis] * factor))
          << "step " << n << " axis " << axis;
      EXPECT_NEAR(p.angular_velocity[0][axis], omega0[axis] * factor,
                  kRoundingTolerance * std::abs(omega0[axis] * factor))
          << "step " << n << " axis " << axis;
    }
  }
  // Positions follow x^{n} = dt sum_{k=1..n} v^{k-1/2} = dt v0 q (1 - q^n)/(1 - q).
  const double n = 200.0;
  const Eigen::Vector3d expected_x = dt * v0 * q * (1.0 - std::pow(q, n)) / (1.0 - q);
  EXPECT_LT((system.particles().position[0] - expected_x).norm(), 1e-12 * expected_x.norm());
}

TEST(CenteredDampedTest, ConstantForceReachesTerminalVelocity) {
  const double xi = 1.0e3, dt = 1.0e-5, g = 9.81;
  DemSystem system =
      MakeFreeParticle(Eigen::Vector3d(0, 0, -g), xi, dt, Eigen::Vector3d::Zero(),
                       Eigen::Vector3d::Zero());
  // The distance to v* shrinks by q per step; after 2e4 steps q^n ~ 1e-87.
  dem_test::RunSteps(system, 20000);
  EXPECT_NEAR(system.particles().velocity[0].z(), -g / xi, 1e-12 * g / xi);
}

}  // namespace
}  // namespace granular
