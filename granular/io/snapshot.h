// snapshot.h -- one frame of a simulation as post-processors see it: particles and contacts.
//
// This is the contract between the engines (which fill it), granular/io (which writes and reads
// it as HDF5) and analysis/ (pure functions of it). It carries no engine internals. SI units.
// 2D runs (disks) store z = 0 and rotation about z only; `dimension` says which.
#ifndef GRANULAR_IO_SNAPSHOT_H_
#define GRANULAR_IO_SNAPSHOT_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"

namespace granular {

struct ParticleFrame {
  std::vector<int64_t> ids;                         // stable particle ids
  std::vector<Eigen::Vector3d> positions;           // centroid, world frame [m]
  std::vector<Eigen::Quaterniond> orientations;     // body -> world rotation
  std::vector<Eigen::Vector3d> velocities;          // [m/s]
  std::vector<Eigen::Vector3d> angular_velocities;  // world frame [rad/s]
  std::vector<double> radii;                        // bounding/sphere radius [m]
  std::vector<double> masses;                       // [kg]
  std::vector<int32_t> shape_ids;                   // -1 for spheres/disks, else LS shape index
  std::vector<int32_t> material_ids;
  // Fixed (wall) particles are part of the frame so bumpy walls can be drawn and their
  // contacts counted; analyses usually exclude them.
  std::vector<uint8_t> is_fixed;

  size_t size() const { return ids.size(); }
};

// One contact: forces act on `first` (by `second`); the reaction acts on `second`.
// `second_id` is -1 for a wall (then `wall_index` says which one).
struct ContactFrame {
  std::vector<int64_t> first_ids;
  std::vector<int64_t> second_ids;
  std::vector<int32_t> wall_indices;        // -1 for particle-particle contacts
  std::vector<Eigen::Vector3d> points;      // contact point, world frame [m]
  std::vector<Eigen::Vector3d> normals;     // unit, from second towards first
  std::vector<Eigen::Vector3d> normal_forces;      // on first [N]
  std::vector<Eigen::Vector3d> tangential_forces;  // on first [N]
  // Branch vector from the centroid of `first` to the centroid of `second` (periodic images
  // resolved) [m]; for wall contacts, from the centroid to the contact point.
  std::vector<Eigen::Vector3d> branch_vectors;

  size_t size() const { return first_ids.size(); }
};

struct Snapshot {
  int dimension = 3;   // 2 or 3
  int64_t step = 0;
  double time = 0.0;   // [s]
  // Axis-aligned domain box [m]; periodic flags per axis.
  Eigen::Vector3d domain_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d domain_max = Eigen::Vector3d::Zero();
  bool periodic[3] = {false, false, false};
  ParticleFrame particles;
  ContactFrame contacts;
};

// Which step and time a frame holds: enough to choose frames without reading them.
struct FrameStamp {
  int64_t step = 0;
  double time = 0.0;  // [s]
};

}  // namespace granular

#endif  // GRANULAR_IO_SNAPSHOT_H_
