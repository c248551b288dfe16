// particles.h -- particle state in structure-of-arrays form. SI units, world frame.
//
// Free particles integrate Newton-Euler; fixed particles (glued wall beads) have zero inverse
// mass and follow their wall's prescribed motion from a reference position.
//
// Spheres/disks have shape == kSphere and use the scalar `inverse_inertia`. Level-set (LS-DEM)
// bodies carry the index of their LevelSetShape in the system's shared shape table (the grid and
// surface nodes live there, once per shape, so per-particle memory does not depend on the grid),
// an orientation q (body -> world, body axes principal), the body-frame principal inverse
// inertia, and in 3D the world-frame angular momentum L_W that the NO_SQUISH rotor advances
// (granular/integrate/rigid_body.h); `angular_velocity` is kept equal to R diag(1/I) Rᵀ L_W.
// 2D LS bodies rotate about z with the scalar `inverse_inertia` = 1 / I_zz, like disks.
// `radius` of an LS body is its bounding radius (broad phase and guards).
#ifndef GRANULAR_SIM_PARTICLES_H_
#define GRANULAR_SIM_PARTICLES_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace granular {

struct Particles {
  std::vector<int64_t> id;
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Vector3d> velocity;
  std::vector<Eigen::Vector3d> angular_velocity;
  std::vector<Eigen::Vector3d> force;
  std::vector<Eigen::Vector3d> torque;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inverse_mass;     // 0 for fixed particles
  std::vector<double> inverse_inertia;  // sphere/disk: 1 / (c m r^2); 0 for fixed
  std::vector<int32_t> material;
  // -1 for free particles; otherwise the wall whose prescribed motion a fixed particle follows
  // (or kStaticGroup for fixed particles that never move).
  std::vector<int32_t> motion_group;
  std::vector<Eigen::Vector3d> reference_position;  // fixed particles: position at time 0
  std::vector<int32_t> shape;                       // kSphere or an index into the shape table
  std::vector<Eigen::Quaterniond> orientation;      // body -> world (identity for spheres)
  std::vector<Eigen::Vector3d> inverse_principal_inertia;  // LS bodies: 1 / I_k [1/(kg m²)]
  std::vector<Eigen::Vector3d> angular_momentum;    // 3D LS bodies: L_W [kg m²/s]

  static constexpr int32_t kFree = -1;
  static constexpr int32_t kStaticGroup = -2;
  static constexpr int32_t kSphere = -1;

  int32_t size() const { return static_cast<int32_t>(id.size()); }
  bool is_free(int32_t i) const { return motion_group[i] == kFree; }
  bool is_level_set(int32_t i) const { return shape[i] != kSphere; }

  void Add(int64_t particle_id, const Eigen::Vector3d& x, double r, double m,
           double inertia_factor, int32_t material_index, int32_t group) {
    id.push_back(particle_id);
    position.push_back(x);
    velocity.push_back(Eigen::Vector3d::Zero());
    angular_velocity.push_back(Eigen::Vector3d::Zero());
    force.push_back(Eigen::Vector3d::Zero());
    torque.push_back(Eigen::Vector3d::Zero());
    radius.push_back(r);
    mass.push_back(m);
    const bool free = group == kFree;
    inverse_mass.push_back(free ? 1.0 / m : 0.0);
    inverse_inertia.push_back(free ? 1.0 / (inertia_factor * m * r * r) : 0.0);
    material.push_back(material_index);
    motion_group.push_back(group);
    reference_position.push_back(x);
    shape.push_back(kSphere);
    orientation.push_back(Eigen::Quaterniond::Identity());
    inverse_principal_inertia.push_back(Eigen::Vector3d::Constant(inverse_inertia.back()));
    angular_momentum.push_back(Eigen::Vector3d::Zero());
  }

  // A level-set body: `bounding_radius` [m] from its LevelSetShape, `principal_moments`
  // (I1, I2, I3) [kg m²] > 0 in its body frame. 2D bodies rotate about z (I3 = I_zz).
  void AddLevelSetBody(int64_t particle_id, const Eigen::Vector3d& x,
                       const Eigen::Quaterniond& orientation_WB, int32_t shape_index,
                       double bounding_radius, double m, const Eigen::Vector3d& principal_moments,
                       int32_t material_index, int32_t group) {
    Add(particle_id, x, bounding_radius, m, 1.0, material_index, group);
    const bool free = group == kFree;
    shape.back() = shape_index;
    orientation.back() = orientation_WB.normalized();
    inverse_principal_inertia.back() =
        free ? Eigen::Vector3d(principal_moments.cwiseInverse()) : Eigen::Vector3d::Zero();
    inverse_inertia.back() = free ? 1.0 / principal_moments.z() : 0.0;
  }

  // Applies a permutation: new index k holds old index order[k].
  void Permute(const std::vector<int32_t>& order) {
    PermuteArray(order, id);
    PermuteArray(order, position);
    PermuteArray(order, velocity);
    PermuteArray(order, angular_velocity);
    PermuteArray(order, force);
    PermuteArray(order, torque);
    PermuteArray(order, radius);
    PermuteArray(order, mass);
    PermuteArray(order, inverse_mass);
    PermuteArray(order, inverse_inertia);
    PermuteArray(order, material);
    PermuteArray(order, motion_group);
    PermuteArray(order, reference_position);
    PermuteArray(order, shape);
    PermuteArray(order, orientation);
    PermuteArray(order, inverse_principal_inertia);
    PermuteArray(order, angular_momentum);
  }

 private:
  template <typename T>
  static void PermuteArray(const std::vector<int32_t>& order, std::vector<T>& values) {
    std::vector<T> permuted(order.size());
    for (size_t k = 0; k < order.size(); ++k) permuted[k] = values[order[k]];
    values.swap(permuted);
  }
};

}  // namespace granular

#endif  // GRANULAR_SIM_PARTICLES_H_
