// membrane.h -- flexible membranes of bonded spheres under a follower pressure (thesis ch. 4,
// §4 "a rectangular-shaped membrane modeled by spheres connected through normal and shear
// springs. We first impose isotropic pressure to the membrane"). SI units, world frame.
//
// Model.
//   * Members are ordinary free spheres of the DEM system (granular/sim/particles.h), named by
//     particle id, so they touch grains, LS bodies and walls through the existing sphere,
//     LS-sphere and sphere-wall contact paths, unchanged. This file only adds the membrane's own
//     forces: bonds and pressure.
//   * A bond (i, j) is a normal spring-dashpot along the current bond direction
//     n = (x_j − x_i)/ℓ plus a shear spring-dashpot in the plane normal to n:
//       F_i = [k_n (ℓ − ℓ0) + γ_n v_n] n + k_s Δs + γ_s v_t,   F_j = −F_i,
//     acting at the bond midpoint, so each member also gets the torque (ℓ/2) n × (k_s Δs + γ_s v_t).
//     v = (v_j + ω_j × (−ℓ/2 n)) − (v_i + ω_i × (ℓ/2 n)) is the relative velocity of the two
//     spheres' material at the midpoint, v_n = v · n, v_t = v − v_n n. The shear spring is
//     incremental, as the contact law's tangential spring (hooke_contact.h): each evaluation
//     first turns the stored Δs into the new plane normal to n (projection, magnitude kept), then
//     adds v_t Δt. Including the spin terms makes the bond objective: a rigid rotation of the pair
//     with its spheres (ω_i = ω_j = Ω) gives v = 0, so it loads no spring. Why incremental:
//     it needs no per-bond reference frame, and it is what the thesis' DEM uses for tangential
//     springs. Δs is per-bond state, kept in DemSystem and in checkpoints. No bending or twisting
//     springs: the thesis names only normal and shear springs, and a textile membrane has next to
//     no bending stiffness.
//   * Pressure is a follower load recomputed at every evaluation from the deformed surface: each
//     triangle (a, b, c), counter-clockwise seen from outside, has area vector
//     A = ½ (x_b − x_a) × (x_c − x_a) (= area × outward unit normal) and puts −P A / 3 on each of
//     its three vertices, so P > 0 pushes the membrane inward, compressing its contents
//     (vacuum confinement, thesis Fig. 4.2a). On a closed triangulation Σ A = 0 and
//     Σ centroid × A = 0 exactly (divergence theorem on a piecewise flat surface), so the load has
//     no net force or torque; its work is −P dV with V the enclosed volume (EnclosedVolume).
//     The surface runs through the sphere centres: the contents feel P (L + d)² / L² on a face of
//     inner side L under spheres of diameter d (the membrane's midsurface carries the load).
//   * Bonded neighbours are kept out of the contact law by spacing, not by exclusion lists: the
//     box builder refuses a lattice spacing below the sphere diameter, so at rest bonded
//     neighbours do not touch; they touch only once a bond is compressed by more than
//     (spacing − d), and then the contact's spring acts in parallel with the bond. Why: the
//     contact kernels and the neighbour list stay untouched. Choose spacing > d (e.g. 1.1 d)
//     when in-plane compression is expected; the gap spacing − d must stay below the smallest
//     feature of the contents or grains leak through.
//
// Determinism: bonds and triangles are evaluated serially in their stored order and summed
// into per-member accumulators in that order, independent of any thread count.
#ifndef GRANULAR_BOUNDARY_MEMBRANE_H_
#define GRANULAR_BOUNDARY_MEMBRANE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"

namespace granular {

struct MembraneBond {
  int32_t first = 0;   // member index
  int32_t second = 0;  // member index
  double rest_length = 0.0;      // ℓ0 [m]
  double normal_stiffness = 0.0;  // k_n [N/m]
  double shear_stiffness = 0.0;   // k_s [N/m]
  double normal_damping = 0.0;    // γ_n [kg/s]
  double shear_damping = 0.0;     // γ_s [kg/s]
};

// Member indices, counter-clockwise seen from outside (outward area vector by the right hand).
using MembraneTriangle = std::array<int32_t, 3>;

// P(t): `start` until `ramp_start_time`, linear to `end` over `ramp_duration`, then `end`.
struct PressureSchedule {
  double start_pressure = 0.0;   // [Pa]
  double end_pressure = 0.0;     // [Pa]
  double ramp_start_time = 0.0;  // [s]
  double ramp_duration = 0.0;    // [s]; 0 = a step at ramp_start_time

  double PressureAt(double time) const;  // [Pa]
};

struct Membrane {
  std::string name;
  std::vector<int64_t> member_ids;  // particle ids; member k is member_ids[k]
  std::vector<MembraneBond> bonds;
  std::vector<MembraneTriangle> triangles;
  PressureSchedule pressure;
  // State: the shear spring Δs [m] of each bond, displacement of `second` relative to `first`.
  std::vector<Eigen::Vector3d> shear_displacements;
};

// Member kinematics in member order, world frame.
struct MembraneKinematics {
  std::vector<Eigen::Vector3d> position;          // [m]
  std::vector<Eigen::Vector3d> velocity;          // [m/s]
  std::vector<Eigen::Vector3d> angular_velocity;  // [rad/s]
};

// Loads on the members, in member order.
struct MembraneLoads {
  std::vector<Eigen::Vector3d> force;   // [N]
  std::vector<Eigen::Vector3d> torque;  // about the member's centre [N m]
};

// Bond forces (advancing `membrane->shear_displacements` by `dt` [s]; sized to the bonds on
// first use) and the pressure load at `pressure` [Pa]; `loads` is overwritten.
void ComputeMembraneLoads(const MembraneKinematics& kinematics, double pressure, double dt,
                          Membrane* membrane, MembraneLoads* loads);

// Bond forces only, added to `loads` (which must be sized to the members).
void AddBondLoads(const MembraneKinematics& kinematics, double dt, Membrane* membrane,
                  MembraneLoads* loads);
// Pressure forces only, added to `loads->force`.
void AddPressureLoads(const std::vector<MembraneTriangle>& triangles,
                      const std::vector<Eigen::Vector3d>& position, double pressure,
                      MembraneLoads* loads);

// Volume enclosed by a closed, outward-oriented triangulation, Σ x_a · (x_b × x_c) / 6 [m³].
double EnclosedVolume(const std::vector<MembraneTriangle>& triangles,
                      const std::vector<Eigen::Vector3d>& position);

// A closed rectangular box membrane (the thesis' envelope around the two granular sheets).
struct BoxMembraneSpec {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();      // [m]
  Eigen::Vector3d inner_size = Eigen::Vector3d::Zero();  // box the contents fill [m]
  double sphere_diameter = 0.0;                          // d [m]
  // Largest centre-to-centre spacing along an edge [m]; >= d (see the header comment).
  double max_spacing = 0.0;
  double normal_stiffness = 0.0;  // k_n [N/m]
  double shear_stiffness = 0.0;   // k_s [N/m]
  double normal_damping = 0.0;    // [kg/s]
  double shear_damping = 0.0;     // [kg/s]
  PressureSchedule pressure;
};

struct BoxMembrane {
  std::vector<Eigen::Vector3d> positions;  // member k's centre [m]
  double sphere_radius = 0.0;              // [m]
  Eigen::Vector3d spacing = Eigen::Vector3d::Zero();  // lattice spacing per axis [m]
  Membrane membrane;                       // member_ids = first_id, first_id + 1, ...
};

// Sphere centres on the surface of the box of side inner_size + d (so each sphere touches the
// inner box from outside), on a lattice of n_a = ceil((inner_size_a + d) / max_spacing) >= 2
// cells per axis (spacing (inner_size_a + d) / n_a, which must lie in [d, max_spacing]: with
// max_spacing close to d the rounding can leave no such spacing); bonds between lattice
// neighbours on the surface (rest length = initial distance); two triangles per surface cell,
// outward. Error naming the quantity when an axis gets fewer than 2 cells or the spacing would
// fall below d.
absl::StatusOr<BoxMembrane> BuildBoxMembrane(const BoxMembraneSpec& spec, int64_t first_id);

}  // namespace granular

#endif  // GRANULAR_BOUNDARY_MEMBRANE_H_
