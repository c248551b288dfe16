// test_run.h -- small, fully populated snapshots and metadata for the granular/io tests.
#ifndef GRANULAR_IO_INTERNAL_TEST_RUN_H_
#define GRANULAR_IO_INTERNAL_TEST_RUN_H_

#include <cstdint>
#include <cstring>
#include <string>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"

namespace granular::io_internal {

inline RunMetadata TestMetadata(int dimension = 3) {
  RunMetadata metadata;
  metadata.study_name = "io_test";
  metadata.config_text = "seed: 42\noutput { path: \"run.h5\" write_contacts: true }\n";
  metadata.seed = 0xFEDCBA9876543210ull;  // above 2^63: checks the unsigned round trip
  metadata.project_version = "0.1.0-test";
  metadata.dimension = dimension;
  metadata.extra = {{"host", "ci"}, {"empty", ""}, {"command_line", "study --ci & more"}};
  return metadata;
}

// `particles` particles and `contacts` contacts (contact 0 against wall 2, the rest between
// particles), with values that differ per frame (`salt`) and doubles that a lossy round trip
// would alter: -0.0, a subnormal, 0.1, 1/3.
inline Snapshot TestSnapshot(int salt, int particles = 3, int contacts = 2) {
  Snapshot s;
  s.dimension = 3;
  s.step = 1000 * salt + 7;
  s.time = 1e-6 * s.step;
  s.domain_min = Eigen::Vector3d(-0.0, -0.01, 0.0);
  s.domain_max = Eigen::Vector3d(0.1, 0.2, 1.0 / 3.0);
  s.periodic[0] = true;
  s.periodic[2] = true;
  ParticleFrame& p = s.particles;
  for (int i = 0; i < particles; ++i) {
    const double x = 0.1 * i + salt;
    p.ids.push_back(100 + i);
    p.positions.emplace_back(x, 1.0 / (3.0 + i), -0.0);
    const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
    p.orientations.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * i + salt, axis)));
    p.velocities.emplace_back(4.9e-324, -1.5 * i, 2.0);
    p.angular_velocities.emplace_back(0.0, 0.0, 10.0 * i + salt);
    p.radii.push_back(1e-3 * (1 + i));
    p.masses.push_back(1e-6 * (1 + i) / 3.0);
    p.shape_ids.push_back(i % 2 == 0 ? -1 : i);
    p.material_ids.push_back(i % 3);
    p.is_fixed.push_back(i == 0 ? 1 : 0);
  }
  ContactFrame& c = s.contacts;
  for (int k = 0; k < contacts; ++k) {
    const bool wall = k == 0;
    c.first_ids.push_back(100 + k);
    c.second_ids.push_back(wall ? -1 : 100 + k + 1);
    c.wall_indices.push_back(wall ? 2 : -1);
    c.points.emplace_back(0.05 * k, 0.1, salt);
    c.normals.emplace_back(0.0, 1.0, 0.0);
    c.normal_forces.emplace_back(0.0, 1e-5 * (k + 1), 0.0);
    c.tangential_forces.emplace_back(3e-7, 0.0, -2e-7 * salt);
    c.branch_vectors.emplace_back(-1e-3, 2e-3 * k, 0.0);
  }
  return s;
}

// Bit equality, so -0.0 != 0.0 and a changed last bit shows.
inline bool BitEqual(double a, double b) {
  uint64_t bits_a = 0;
  uint64_t bits_b = 0;
  std::memcpy(&bits_a, &a, sizeof a);
  std::memcpy(&bits_b, &b, sizeof b);
  return bits_a == bits_b;
}

inline bool BitEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return BitEqual(a.x(), b.x()) && BitEqual(a.y(), b.y()) && BitEqual(a.z(), b.z());
}

inline bool BitEqual(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return BitEqual(a.w(), b.w()) && BitEqual(a.x(), b.x()) && BitEqual(a.y(), b.y()) &&
         BitEqual(a.z(), b.z());
}

}  // namespace granular::io_internal

#endif  // GRANULAR_IO_INTERNAL_TEST_RUN_H_
