// rigid_body.h -- rotational equations of motion of a rigid particle (thesis eq. 2.1, 2.12,
// 2.14, 2.16) in its principal body frame. SI units.
//
// 3D: orientation is a unit quaternion q (body -> world) and the state carries the world-frame
// angular momentum L_W; the body-frame inertia is diagonal, I_B = diag(I1, I2, I3), because every
// LS shape is resampled in its principal frame (granular/geometry/level_set_shape.h).
// The torque-free part is advanced by the NO_SQUISH splitting of Miller, Eleftheriou, Pattnaik,
// Ndirango, Newns & Martyna (J. Chem. Phys. 116, 8649, 2002): the free-rotor Hamiltonian
//   T = L1²/(2 I1) + L2²/(2 I2) + L3²/(2 I3)      (L_k body components)
// is split into its three terms, each of which is an exact rotation about one body axis by
// θ_k = τ L_k / I_k, composed symmetrically as R3(Δt/2) R2(Δt/2) R1(Δt) R2(Δt/2) R3(Δt/2).
// The map is symplectic and time reversible, so the energy error stays bounded at O(Δt²) with no
// drift, L_W is conserved exactly (each sub-rotation turns q and L_B against each other), and
// the intermediate-axis (Dzhanibekov) instability is reproduced. Torques enter as kicks
// L_W += T_W Δt/2 before and after the free step (a velocity-Verlet/leapfrog pattern):
//   ApplyTorqueImpulse(T(t), Δt/2); FreeRotorStep(Δt); ...forces...; ApplyTorqueImpulse(T(t+Δt), Δt/2)
#ifndef GRANULAR_INTEGRATE_RIGID_BODY_H_
#define GRANULAR_INTEGRATE_RIGID_BODY_H_

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace granular {

struct RotationalState {
  Eigen::Quaterniond orientation_WB = Eigen::Quaterniond::Identity();  // body -> world, unit
  Eigen::Vector3d angular_momentum_W = Eigen::Vector3d::Zero();         // [kg m²/s]
};

// `principal_moments` (I1, I2, I3) [kg m²] must be > 0 (CHECK) in every function below.

// ω_W = R diag(1/I) Rᵀ L_W [rad/s].
Eigen::Vector3d AngularVelocityWorld(const RotationalState& state,
                                     const Eigen::Vector3d& principal_moments);
// L_W = R diag(I) Rᵀ ω_W, for setting initial conditions from an angular velocity.
Eigen::Vector3d AngularMomentumFromVelocity(const Eigen::Quaterniond& orientation_WB,
                                            const Eigen::Vector3d& principal_moments,
                                            const Eigen::Vector3d& angular_velocity_W);
// T = ½ Σ L_k² / I_k [J].
double RotationalKineticEnergy(const RotationalState& state,
                               const Eigen::Vector3d& principal_moments);

// sin x and cos x, each within an ulp of libm's. A time step turns a body by a tiny angle,
// where the Taylor series to x⁹ / x⁸ is exact to rounding (the first omitted terms, x¹¹/11! and
// x¹⁰/10!, are below 3e-27 for |x| < 1e-2, far under half an ulp of either result) and several
// times cheaper than libm; larger angles go to libm.
void SinCos(double x, double* sine, double* cosine);

// Torque-free NO_SQUISH step of length dt [s] (see the header comment). Renormalises q.
void FreeRotorStep(const Eigen::Vector3d& principal_moments, double dt, RotationalState* state);

// L_W += torque_W dt (a kick; dt is usually half a step).
void ApplyTorqueImpulse(const Eigen::Vector3d& torque_W, double dt, RotationalState* state);

// 2D: rotation about z with the centred-difference, globally damped update of eq. 2.14, 2.16:
//   ω^{n+1/2} = [(1 − ξΔt/2) ω^{n−1/2} + Δt T / I] / (1 + ξΔt/2),   α^{n+1} = α^n + Δt ω^{n+1/2}
struct PlanarRotationalState {
  double angle = 0.0;                       // α^n [rad]
  double angular_velocity_half_step = 0.0;  // ω^{n−1/2} on entry, ω^{n+1/2} on return [rad/s]
};
// `moment_of_inertia` [kg m²] > 0, `damping_rate` ξ [1/s] >= 0 (CHECK).
void AdvancePlanarRotation(double moment_of_inertia, double torque, double damping_rate,
                           double dt, PlanarRotationalState* state);

}  // namespace granular

#endif  // GRANULAR_INTEGRATE_RIGID_BODY_H_
