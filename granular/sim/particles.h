// particles.h -- particle state in structure-of-arrays form. SI units, world frame.
//
// Free particles integrate Newton-Euler; fixed particles (glued wall beads) have zero inverse
// mass and follow their wall's prescribed motion from a reference position.
#ifndef GRANULAR_SIM_PARTICLES_H_
#define GRANULAR_SIM_PARTICLES_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"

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

  static constexpr int32_t kFree = -1;
  static constexpr int32_t kStaticGroup = -2;

  int32_t size() const { return static_cast<int32_t>(id.size()); }
  bool is_free(int32_t i) const { return motion_group[i] == kFree; }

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
  }

 private:
  template <typename T>
  static void PermuteArray(const std::vector<int32_t>& order, std::vector<T>& values) {
    std::vector<T> permuted(values.size());
    for (size_t k = 0; k < order.size(); ++k) permuted[k] = values[order[k]];
    values.swap(permuted);
  }
};

}  // namespace granular

#endif  // GRANULAR_SIM_PARTICLES_H_
