#include "granular/contact/hooke_contact.h"

#include <cmath>

#include "gtest/gtest.h"

namespace granular {
namespace {

// Damped linear oscillator: x(t) ~ exp(-gamma t / 2m*) sin(omega_d t); the velocity ratio
// across one half period is exp(-gamma t_c / 2m*), which must equal e. Pure algebra, so only
// rounding error (1e-12 relative) is allowed.
TEST(HookeContactTest, DampingFromRestitutionReturnsExactlyE) {
  const double effective_mass = 0.5 * 1.825e-6;  // half a 1.125 mm glass bead [kg]
  const double stiffness = 3185.435;             // [N/m], shared/anchors/settle
  for (double restitution : {0.1, 0.5, 0.82, 0.99}) {
    const double gamma = NormalDampingFromRestitution(restitution, effective_mass, stiffness);
    const double t_c = DampedCollisionTime(effective_mass, stiffness, gamma);
    EXPECT_NEAR(std::exp(-gamma * t_c / (2.0 * effective_mass)), restitution, 1e-12);
  }
  EXPECT_EQ(NormalDampingFromRestitution(1.0, effective_mass, stiffness), 0.0);
}

// The anchor workload quotes gamma_n = 6.80063e-3 kg/s from e = 0.82, m* = m̄/2 with m̄ the mass
// of a d = 1.125 mm bead at 2450 kg/m^3, and dt = t_c/10 = 5.32999e-6 s. Quoted to 6 digits.
TEST(HookeContactTest, ReproducesAnchorWorkloadCoefficients) {
  const double diameter = 1.125e-3;
  const double mean_mass = 2450.0 * 3.14159265358979 / 6.0 * diameter * diameter * diameter;
  const double gamma = NormalDampingFromRestitution(0.82, 0.5 * mean_mass, 3185.435);
  EXPECT_NEAR(gamma, 6.80063e-3, 1e-8);
  EXPECT_NEAR(DampedCollisionTime(0.5 * mean_mass, 3185.435, gamma) / 10.0, 5.32999e-6, 1e-11);
}

TEST(HookeContactTest, StaticSpringAndCoulombCap) {
  PairParameters params;
  params.normal_stiffness = 1000.0;
  params.tangential_stiffness = 400.0;
  params.absolute_normal_damping = 0.0;
  params.sliding_friction = 0.5;
  ContactGeometry geometry{Eigen::Vector3d::UnitZ(), 1e-5, Eigen::Vector3d(1e-3, 0, 0), 1e-6};
  ContactHistory history;
  const double dt = 1e-3;
  // First step: spring = v dt = 1e-6 m, f_t = -k_t 1e-6 = -4e-4 N, below cap 0.5 * 1e-2.
  ContactForce force = HookeContactForce(params, geometry, dt, history);
  EXPECT_DOUBLE_EQ(force.normal_force.z(), 1e-2);
  EXPECT_NEAR(force.tangential_force.x(), -4e-4, 1e-15);
  // Keep sliding: after enough steps the force saturates at mu f_n and stays there.
  for (int step = 0; step < 100; ++step) force = HookeContactForce(params, geometry, dt, history);
  EXPECT_NEAR(force.tangential_force.norm(), 0.5 * 1e-2, 1e-15);
  EXPECT_NEAR(history.tangential_displacement.norm() * params.tangential_stiffness, 0.5e-2,
              1e-15);
}

TEST(HookeContactTest, SpringRotatesWithContactFrameKeepingLength) {
  PairParameters params;
  params.normal_stiffness = 1000.0;
  params.tangential_stiffness = 400.0;
  params.absolute_normal_damping = 0.0;
  params.sliding_friction = 10.0;
  ContactHistory history;
  history.tangential_displacement = Eigen::Vector3d(1e-6, 0, 0);
  const Eigen::Vector3d tilted_normal = Eigen::Vector3d(0.1, 0, 1).normalized();
  ContactGeometry geometry{tilted_normal, 1e-5, Eigen::Vector3d::Zero(), 1e-6};
  HookeContactForce(params, geometry, 1e-3, history);
  EXPECT_NEAR(history.tangential_displacement.dot(tilted_normal), 0.0, 1e-20);
  EXPECT_NEAR(history.tangential_displacement.norm(), 1e-6, 1e-18);
}

}  // namespace
}  // namespace granular
