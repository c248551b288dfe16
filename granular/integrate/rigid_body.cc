#include "granular/integrate/rigid_body.h"

#include <cmath>

#include "granular/common/check.h"

namespace granular {

void SinCos(double x, double* sine, double* cosine) {
  if (std::abs(x) < 1e-2) {
    const double x2 = x * x;
    *sine = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * (1.0 - x2 / 72.0))));
    *cosine = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
    return;
  }
  *sine = std::sin(x);
  *cosine = std::cos(x);
}

namespace {

void CheckMoments(const Eigen::Vector3d& principal_moments) {
  GRANULAR_CHECK(principal_moments.minCoeff() > 0.0,
                 "rigid body: principal moments of inertia must be > 0");
}

// Exact flow of T_k = L_k²/(2 I_k) for time tau: rotate the body about its axis k by
// θ = tau L_k / I_k (q ← q ⊗ R_k(θ)); the body-frame momentum turns the opposite way.
template <int k>
void RotateAboutBodyAxis(double moment, double tau, Eigen::Quaterniond* q,
                         Eigen::Vector3d* momentum_B) {
  // In-plane axes i, j follow k cyclically. One sine and cosine of θ/2 serve the quaternion
  // product q ⊗ (c, s e_k), written out, and, by the double-angle formulas, the rotation of L_B
  // by −θ about e_k.
  constexpr int i = (k + 1) % 3, j = (k + 2) % 3;
  const double half_theta = 0.5 * tau * (*momentum_B)[k] / moment;
  double s, c;
  SinCos(half_theta, &s, &c);
  const double w = q->w();
  const Eigen::Vector3d v = q->vec();
  q->w() = c * w - s * v[k];
  q->vec()[i] = c * v[i] + s * v[j];
  q->vec()[j] = c * v[j] - s * v[i];
  q->vec()[k] = c * v[k] + s * w;
  const double cos_theta = c * c - s * s;
  const double sin_theta = 2.0 * s * c;
  const double l_i = (*momentum_B)[i], l_j = (*momentum_B)[j];
  (*momentum_B)[i] = cos_theta * l_i + sin_theta * l_j;
  (*momentum_B)[j] = cos_theta * l_j - sin_theta * l_i;
}

}  // namespace

Eigen::Vector3d AngularVelocityWorld(const RotationalState& state,
                                     const Eigen::Vector3d& principal_moments) {
  CheckMoments(principal_moments);
  const Eigen::Matrix3d r = state.orientation_WB.toRotationMatrix();
  return r * (r.transpose() * state.angular_momentum_W).cwiseQuotient(principal_moments);
}

Eigen::Vector3d AngularMomentumFromVelocity(const Eigen::Quaterniond& orientation_WB,
                                            const Eigen::Vector3d& principal_moments,
                                            const Eigen::Vector3d& angular_velocity_W) {
  CheckMoments(principal_moments);
  const Eigen::Matrix3d r = orientation_WB.toRotationMatrix();
  return r * (r.transpose() * angular_velocity_W).cwiseProduct(principal_moments);
}

double RotationalKineticEnergy(const RotationalState& state,
                               const Eigen::Vector3d& principal_moments) {
  CheckMoments(principal_moments);
  const Eigen::Vector3d momentum_B =
      state.orientation_WB.conjugate() * state.angular_momentum_W;
  return 0.5 * momentum_B.cwiseAbs2().cwiseQuotient(principal_moments).sum();
}

void FreeRotorStep(const Eigen::Vector3d& principal_moments, double dt, RotationalState* state) {
  CheckMoments(principal_moments);
  Eigen::Quaterniond q = state->orientation_WB;
  Eigen::Vector3d momentum_B = q.conjugate() * state->angular_momentum_W;
  const double half = 0.5 * dt;
  RotateAboutBodyAxis<2>(principal_moments[2], half, &q, &momentum_B);
  RotateAboutBodyAxis<1>(principal_moments[1], half, &q, &momentum_B);
  RotateAboutBodyAxis<0>(principal_moments[0], dt, &q, &momentum_B);
  RotateAboutBodyAxis<1>(principal_moments[1], half, &q, &momentum_B);
  RotateAboutBodyAxis<2>(principal_moments[2], half, &q, &momentum_B);
  q.normalize();
  GRANULAR_CHECK(q.coeffs().allFinite(), "FreeRotorStep: orientation is not finite");
  state->orientation_WB = q;
  // L_W is invariant under the free flow; keeping it (rather than R(q) L_B) avoids rounding drift.
}

void ApplyTorqueImpulse(const Eigen::Vector3d& torque_W, double dt, RotationalState* state) {
  state->angular_momentum_W += dt * torque_W;
}

void AdvancePlanarRotation(double moment_of_inertia, double torque, double damping_rate,
                           double dt, PlanarRotationalState* state) {
  GRANULAR_CHECK(moment_of_inertia > 0.0, "AdvancePlanarRotation: inertia must be > 0");
  GRANULAR_CHECK(damping_rate >= 0.0, "AdvancePlanarRotation: damping must be >= 0");
  const double c = 0.5 * damping_rate * dt;
  state->angular_velocity_half_step =
      ((1.0 - c) * state->angular_velocity_half_step + dt * torque / moment_of_inertia) /
      (1.0 + c);
  state->angle += dt * state->angular_velocity_half_step;
}

}  // namespace granular
