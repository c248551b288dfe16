// Rolling resistance (EPSD2 and CONSTANT_TORQUE, see rolling_resistance.h) of a sphere rolling
// without slip on a plane under gravity.
//
// Analytic deceleration. Let v be the centre speed (+x), omega the rolling rate (v = omega R,
// the no-slip constraint, held by static friction f acting on the sphere at the contact point
// along +x), and M = mu_r R* |F_n| the resisting torque, with R* = R for a wall and
// F_n = m g on a horizontal plane. Newton-Euler:
//   m dv/dt = f,              I domega/dt = -f R - M      (friction below the centre, +x,
//                                                          turns the sphere backwards).
// With dv/dt = R domega/dt: I a / R = -m a R - M, so
//   a = -M / (R (m + I/R^2)) = -mu_r R m g / (R (m + I/R^2)) = -mu_r g / (1 + 2/5)
//     = -(5/7) mu_r g.
// The needed friction |f| = m |a| = 5/7 mu_r m g stays far below mu m g, so it rolls.
// In EPSD2 the spring torque reaches the cap mu_r R |F_n| after k_r^-1 cap/omega ~ 1 step and
// stays plastic while the sphere rolls, so both models give the same a.
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

using dem_test::SphereMass;

constexpr double kRadius = 1.0e-3, kDensity = 2500.0, kStiffness = 1000.0, kG = 9.81;
constexpr double kV0 = 0.1;          // [m/s]
constexpr double kRollingFriction = 0.05;
constexpr double kDuration = 0.1;    // [s], v drops by 35 %
constexpr double kTransient = 0.01;  // [s], skipped: tangential/normal springs settle
// "Within a few %": the lever R - delta vs R (1e-4), the stick-spring transient (damped with
// gamma_t, ~1e-3 of v at the start of the fit window) and the O(dt) Verlet error: 2 %.
constexpr double kDecelerationTolerance = 2e-2;  // relative
// mu_r = 0: nothing dissipates during rolling without slip; the tangential dashpot only sees
// the stick oscillation, so the speed is kept to far better than 1e-3 relative.
constexpr double kFreeRollingTolerance = 1e-3;   // relative speed loss

struct RollingRun {
  double deceleration;  // fitted from v(kTransient) and v(kDuration) [m/s^2]
  double final_speed;
};

RollingRun RollSphere(RollingModel model, double rolling_friction) {
  const double mass = SphereMass(kRadius, kDensity);
  const double t_c = dem_test::AnalyticCollisionTime(
      mass, kStiffness, dem_test::AnalyticDamping(0.5, mass, kStiffness));
  const double dt = t_c / 50.0;
  PairParameters params = dem_test::RestitutionContact(kStiffness, 0.5);
  params.tangential_stiffness = 2.0 / 7.0 * kStiffness;
  params.sliding_friction = 0.5;
  params.tangential_damping = std::sqrt(params.tangential_stiffness * 2.0 / 7.0 * mass);
  params.rolling_model = model;
  params.rolling_friction = rolling_friction;

  SystemSettings settings;
  // The sphere rolls about 8 mm. (The cell grid is dense: keep the box small.)
  settings.box = dem_test::OpenBox(0.02);
  settings.gravity = Eigen::Vector3d(0, 0, -kG);
  settings.time_step = dt;
  settings.neighbor_skin = 0.5 * kRadius;
  settings.threads = 1;
  const double static_overlap = mass * kG / kStiffness;
  Particles particles;
  particles.Add(1, Eigen::Vector3d(0, 0, kRadius - static_overlap), kRadius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(kV0, 0, 0);
  // Rolling along +x on a floor with normal +z: contact-point velocity v - (R - delta) omega_y.
  particles.angular_velocity[0] = Eigen::Vector3d(0, kV0 / (kRadius - static_overlap), 0);
  std::vector<WallEntry> walls = {dem_test::PlaneWall("floor", Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::UnitZ(), 1,
                                                      /*rolling_friction=*/true)};
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(2, params));
  system.Initialize();
  const int64_t transient_steps = static_cast<int64_t>(std::round(kTransient / dt));
  const int64_t total_steps = static_cast<int64_t>(std::round(kDuration / dt));
  double t1 = 0.0, v1 = 0.0;
  for (int64_t s = 1; s <= total_steps; ++s) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    if (!status.ok()) break;
    if (s == transient_steps) {
      t1 = system.time();
      v1 = system.particles().velocity[0].x();
    }
  }
  const double v2 = system.particles().velocity[0].x();
  return {(v2 - v1) / (system.time() - t1), v2};
}

TEST(RollingResistanceTest, Epsd2PlasticRegimeDeceleratesAtFiveSeventhsMuRG) {
  const double expected = -5.0 / 7.0 * kRollingFriction * kG;
  const RollingRun run = RollSphere(RollingModel::kEpsd2, kRollingFriction);
  std::printf("EPSD2: a measured %.6f m/s^2 vs analytic %.6f m/s^2\n", run.deceleration,
              expected);
  EXPECT_NEAR(run.deceleration / expected, 1.0, kDecelerationTolerance);
}

TEST(RollingResistanceTest, ConstantTorqueDeceleratesAtFiveSeventhsMuRG) {
  const double expected = -5.0 / 7.0 * kRollingFriction * kG;
  const RollingRun run = RollSphere(RollingModel::kConstantTorque, kRollingFriction);
  std::printf("CONSTANT_TORQUE: a measured %.6f m/s^2 vs analytic %.6f m/s^2\n",
              run.deceleration, expected);
  EXPECT_NEAR(run.deceleration / expected, 1.0, kDecelerationTolerance);
}

TEST(RollingResistanceTest, WithoutRollingFrictionKeepsRolling) {
  for (RollingModel model : {RollingModel::kEpsd2, RollingModel::kConstantTorque}) {
    const RollingRun run = RollSphere(model, 0.0);
    std::printf("mu_r = 0: relative speed loss %.3e over %.2f s\n",
                (kV0 - run.final_speed) / kV0, kDuration);
    EXPECT_LT(std::abs(kV0 - run.final_speed) / kV0, kFreeRollingTolerance);
  }
}

}  // namespace
}  // namespace granular
