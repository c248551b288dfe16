#include "granular/integrate/rigid_body.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"

namespace granular {
namespace {

// A particle-sized asymmetric top: an LS grain of ~1 mm has I ~ 1e-13 kg m²; the values only
// set the time scale, the checks are relative.
const Eigen::Vector3d kMoments(1.0e-13, 2.0e-13, 3.0e-13);  // I1 < I2 < I3 [kg m²]

RotationalState StartFromVelocity(const Eigen::Vector3d& omega_B) {
  RotationalState state;
  state.orientation_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  state.angular_momentum_W = AngularMomentumFromVelocity(
      state.orientation_WB, kMoments, state.orientation_WB * omega_B);
  return state;
}

// NO_SQUISH is symplectic: the energy error is bounded, O((|ω|Δt)²) with no secular drift. At
// |ω|Δt ≈ 1e-3 the bound is ~1e-7 relative, inside the 1e-6 the engine needs over 1e4 steps.
// L_W is conserved by construction (each sub-rotation turns q and L_B against each other), so
// its tolerance is rounding over 1e4 steps.
TEST(RigidBodyTest, FreeAsymmetricTopConservesEnergyAndAngularMomentum) {
  const Eigen::Vector3d omega_B(30.0, -20.0, 10.0);  // [rad/s], far from any separatrix
  RotationalState state = StartFromVelocity(omega_B);
  const double dt = 1e-3 / omega_B.norm();
  const double energy0 = RotationalKineticEnergy(state, kMoments);
  const Eigen::Vector3d momentum0 = state.angular_momentum_W;
  constexpr double kEnergyTolerance = 1e-6;
  constexpr double kMomentumTolerance = 1e-12;
  double max_energy_error = 0.0;
  Eigen::Vector3d omega_B_start = omega_B;
  double max_omega_change = 0.0;
  for (int step = 0; step < 10000; ++step) {
    FreeRotorStep(kMoments, dt, &state);
    max_energy_error = std::max(
        max_energy_error, std::abs(RotationalKineticEnergy(state, kMoments) - energy0) / energy0);
    const Eigen::Vector3d omega_now_B =
        state.orientation_WB.conjugate() * AngularVelocityWorld(state, kMoments);
    max_omega_change = std::max(max_omega_change, (omega_now_B - omega_B_start).norm());
  }
  std::printf("max relative energy error %.2e over 1e4 steps\n", max_energy_error);
  EXPECT_LT(max_energy_error, kEnergyTolerance);
  EXPECT_LT((state.angular_momentum_W - momentum0).norm() / momentum0.norm(), kMomentumTolerance);
  EXPECT_NEAR(state.orientation_WB.norm(), 1.0, 1e-14);
  // The body-frame angular velocity really moved (10 rad of rotation, Euler's equations at
  // work), so the conservation checks are not vacuous.
  EXPECT_GT(max_omega_change, 0.1 * omega_B.norm());
}

// Symmetric top (I1 = I2): in the body frame ω precesses about axis 3 at
// Ω = ω3 (I3 − I1) / I1 (Euler's equations); the phase error of a second-order scheme after
// time t is O(Ω t (Ω Δt)²), well below 1e-4 rad here.
TEST(RigidBodyTest, SymmetricTopPrecessesAtEulerRate) {
  const Eigen::Vector3d moments(2.0e-13, 2.0e-13, 3.0e-13);
  const Eigen::Vector3d omega_B(5.0, 0.0, 20.0);
  RotationalState state;
  state.angular_momentum_W = AngularMomentumFromVelocity(state.orientation_WB, moments, omega_B);
  const double rate = omega_B.z() * (moments.z() - moments.x()) / moments.x();  // [rad/s]
  const double dt = 1e-4;
  const int steps = 10000;
  for (int step = 0; step < steps; ++step) FreeRotorStep(moments, dt, &state);
  const Eigen::Vector3d omega_now_B =
      state.orientation_WB.conjugate() * AngularVelocityWorld(state, moments);
  // Euler: dω1/dt = −Ω ω2, dω2/dt = Ω ω1, so the transverse part turns by +Ω t.
  const double expected_phase = rate * dt * steps;
  const double phase = std::atan2(omega_now_B.y(), omega_now_B.x());
  constexpr double kPhaseTolerance = 1e-4;  // [rad]
  EXPECT_NEAR(std::remainder(phase - expected_phase, 2.0 * M_PI), 0.0, kPhaseTolerance);
  // ω3 is constant in the exact flow; the scheme keeps it to its bounded O((ΩΔt)²) error.
  EXPECT_NEAR(omega_now_B.z(), omega_B.z(), 1e-6 * omega_B.z());
}

// Spin about axis `axis` with a 1e-3 perturbation on the others; returns the minimum over the
// run of the body-frame momentum component along `axis`, relative to |L|.
double MinimumAxisAlignment(int axis) {
  Eigen::Vector3d omega_B = Eigen::Vector3d::Constant(1e-3);
  omega_B[axis] = 1.0;
  RotationalState state = StartFromVelocity(omega_B);
  const double magnitude = state.angular_momentum_W.norm();
  double minimum = 1.0;
  // Growth rate about the intermediate axis: λ = ω sqrt((I2−I1)(I3−I2)/(I1 I3)) ≈ 0.58 /s, so
  // the 1e-3 perturbation flips the body after ~ln(1e3)/λ ≈ 12 s; 50 s shows several flips.
  const double dt = 5e-3;
  for (int step = 0; step < 10000; ++step) {
    FreeRotorStep(kMoments, dt, &state);
    const Eigen::Vector3d momentum_B = state.orientation_WB.conjugate() * state.angular_momentum_W;
    minimum = std::min(minimum, momentum_B[axis] / magnitude);
  }
  return minimum;
}

TEST(RigidBodyTest, IntermediateAxisRotationFlips) {
  // The Dzhanibekov effect: the body turns over, so L_B along axis 2 reverses.
  EXPECT_LT(MinimumAxisAlignment(1), -0.9);
}

TEST(RigidBodyTest, MinorAndMajorAxisRotationsAreStable) {
  // Perturbations stay O(1e-3): the alignment never drops below 1 − O(1e-5).
  EXPECT_GT(MinimumAxisAlignment(0), 0.999);
  EXPECT_GT(MinimumAxisAlignment(2), 0.999);
}

TEST(RigidBodyTest, TorqueKicksChangeMomentumLinearly) {
  RotationalState state;
  const Eigen::Vector3d torque(1e-9, -2e-9, 0.5e-9);  // [N m]
  for (int step = 0; step < 100; ++step) {
    ApplyTorqueImpulse(torque, 0.5e-3, &state);
    FreeRotorStep(kMoments, 1e-3, &state);
    ApplyTorqueImpulse(torque, 0.5e-3, &state);
  }
  // dL/dt = T exactly in the world frame, whatever the rotation did.
  EXPECT_LT((state.angular_momentum_W - 0.1 * torque).norm(), 1e-12 * torque.norm());
}

// Eq. 2.14: under a constant torque with damping ξ the half-step velocity relaxes to the
// terminal value T/(I ξ) (the fixed point of the update is exact, not just O(Δt)).
TEST(RigidBodyTest, PlanarDampedRotationReachesTerminalVelocity) {
  const double inertia = 1e-12, torque = 1e-9, damping = 1e4, dt = 1e-6;
  PlanarRotationalState state;
  for (int step = 0; step < 20000; ++step) {
    AdvancePlanarRotation(inertia, torque, damping, dt, &state);
  }
  // 20000 steps of 1e-6 s are ξ t = 200 relaxation times: converged to rounding.
  const double terminal = torque / (inertia * damping);  // 100 rad/s
  EXPECT_NEAR(state.angular_velocity_half_step, terminal, 1e-12 * terminal);
}

// Undamped eq. 2.14/2.16 is leapfrog: from ω^{-1/2} = 0, α^n = (T/I) Δt² n(n+1)/2 exactly.
TEST(RigidBodyTest, PlanarUndampedRotationIsLeapfrog) {
  const double inertia = 2.0, torque = 3.0, dt = 0.01;
  PlanarRotationalState state;
  const int steps = 100;
  for (int step = 0; step < steps; ++step) {
    AdvancePlanarRotation(inertia, torque, 0.0, dt, &state);
  }
  EXPECT_NEAR(state.angle, torque / inertia * dt * dt * steps * (steps + 1) / 2.0, 1e-12);
}

TEST(RigidBodyTest, SinCosMatchesLibmToAnUlp) {
  for (double x = -0.03; x <= 0.03; x += 1.37e-5) {
    for (const double scale : {1.0, 1e-3, 1e-7}) {
      double s, c;
      SinCos(x * scale, &s, &c);
      EXPECT_LE(std::abs(s - std::sin(x * scale)), std::abs(std::sin(x * scale)) * 2.3e-16) << x;
      EXPECT_LE(std::abs(c - std::cos(x * scale)), 2.3e-16) << x;
    }
  }
  double s, c;
  SinCos(0.0, &s, &c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

}  // namespace
}  // namespace granular
