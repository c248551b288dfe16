// A sphere launched sliding (v = v0, omega = 0) on a frictional plane under gravity: Coulomb
// friction mu m g decelerates the centre and spins the sphere up until the contact point stops
// slipping, then it rolls (thesis §2.2 friction law; a classic rigid-body result).
//
// Analytic: while sliding, m dv/dt = -mu m g and I domega/dt = mu m g R with I = 2/5 m R^2, so
// the slip speed v - omega R falls at (1 + m R^2/I) mu g = 7/2 mu g and vanishes at
//   t_roll = 2 v0 / (7 mu g),   where v = v0 - mu g t_roll = 5/7 v0.
// The same 5/7 follows from conservation of angular momentum about the contact point (friction
// and the normal force act there; gravity passes through it): m v0 R = m v R + I v / R.
// The engine's lever is R - delta (delta = m g / k_n = 1e-4 R here), which moves 5/7 by 1e-5.
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

using dem_test::SphereMass;

// Brief's tolerance, 1 % relative. Discretisation: dt = t_c/50 is 1/900 of t_roll, and the
// slip crossing is interpolated within a step, so time and speed are resolved to ~1e-4; the
// remaining error is the tangential spring's stick transient (amplitude mu g /omega_t ~ 1e-3
// of v, damped by gamma_t).
constexpr double kRelativeTolerance = 1e-2;

TEST(SlidingToRollingTest, StartsRollingAtFiveSeventhsAfterAnalyticTime) {
  const double radius = 1.0e-3, density = 2500.0, stiffness = 1000.0, mu = 0.5, g = 9.81;
  const double v0 = 0.1;
  const double mass = SphereMass(radius, density);
  const double t_c = dem_test::AnalyticCollisionTime(
      mass, stiffness, dem_test::AnalyticDamping(0.5, mass, stiffness));
  const double dt = t_c / 50.0;

  PairParameters params = dem_test::RestitutionContact(stiffness, 0.5);
  params.tangential_stiffness = 2.0 / 7.0 * stiffness;
  params.sliding_friction = mu;
  // Half-critical damping of the stick oscillation: the contact point moves with effective mass
  // 1/(1/m + R^2/I) = 2m/7 on the tangential spring.
  params.tangential_damping = std::sqrt(params.tangential_stiffness * 2.0 / 7.0 * mass);

  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.05);
  settings.gravity = Eigen::Vector3d(0, 0, -g);
  settings.time_step = dt;
  settings.neighbor_skin = 0.5 * radius;
  settings.threads = 1;
  // Start at the static overlap m g / k_n so the normal force is m g from the first step.
  const double static_overlap = mass * g / stiffness;
  Particles particles;
  particles.Add(1, Eigen::Vector3d(0, 0, radius - static_overlap), radius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(v0, 0, 0);
  std::vector<WallEntry> walls = {
      dem_test::PlaneWall("floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1)};
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(2, params));
  system.Initialize();

  const double t_roll = 2.0 * v0 / (7.0 * mu * g);
  const double v_roll = 5.0 / 7.0 * v0;
  auto slip = [&]() {
    const Particles& p = system.particles();
    const double lever = radius - (radius - p.position[0].z());
    return p.velocity[0].x() - lever * p.angular_velocity[0].y();
  };
  double previous_slip = slip(), previous_v = v0, previous_t = 0.0;
  double measured_t = -1.0, measured_v = -1.0;
  const int64_t steps = static_cast<int64_t>(3.0 * t_roll / dt);
  for (int64_t s = 0; s < steps; ++s) {
    ASSERT_TRUE(system.Step().ok());
    const double current_slip = slip();
    const double current_v = system.particles().velocity[0].x();
    if (measured_t < 0.0 && current_slip <= 0.0) {
      // Linear interpolation of the zero crossing within the step.
      const double f = previous_slip / (previous_slip - current_slip);
      measured_t = previous_t + f * (system.time() - previous_t);
      measured_v = previous_v + f * (current_v - previous_v);
    }
    previous_slip = current_slip;
    previous_v = current_v;
    previous_t = system.time();
    // Halfway through the sliding phase the centre has lost mu g t.
    if (s == static_cast<int64_t>(0.5 * t_roll / dt)) {
      EXPECT_NEAR(current_v / (v0 - mu * g * system.time()), 1.0, kRelativeTolerance);
    }
  }
  ASSERT_GT(measured_t, 0.0) << "the sphere never stopped slipping";
  const double final_v = system.particles().velocity[0].x();
  std::printf("t_roll measured %.6e s vs analytic %.6e s; v at t_roll %.6f vs 5/7 v0 %.6f; "
              "v at 3 t_roll %.6f, slip %.2e m/s\n",
              measured_t, t_roll, measured_v, v_roll, final_v, slip());
  EXPECT_NEAR(measured_t / t_roll, 1.0, kRelativeTolerance);
  EXPECT_NEAR(measured_v / v_roll, 1.0, kRelativeTolerance);
  // Rolling without slip on a flat plane keeps 5/7 v0 (no rolling resistance here).
  EXPECT_NEAR(final_v / v_roll, 1.0, kRelativeTolerance);
  EXPECT_LT(std::abs(slip()), kRelativeTolerance * v_roll);
}

}  // namespace
}  // namespace granular
