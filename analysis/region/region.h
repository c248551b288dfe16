// region.h -- analysis frames (origin + rotation, optionally rotating), oriented boxes, and the
// selections of a Snapshot's particles and contacts that lie in them. SI units.
//
// The drum analyses of thesis §3.3 use a frame at the drum centre with y along the local free
// surface (downstream) and z perpendicular to it; the caller builds that frame. Quantities
// "in frame F" carry the suffix _F, world quantities _W (CONVENTIONS.md §4).
#ifndef ANALYSIS_REGION_REGION_H_
#define ANALYSIS_REGION_REGION_H_

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

// A Cartesian analysis frame F. `rotation_WF` has the frame's unit axes (expressed in world
// coordinates) as its columns, so p_W = origin_W + rotation_WF * p_F.
//
// `angular_velocity_W` [rad/s] is the frame's own rotation rate (e.g. the drum's, for the
// "frame rotating with the drum" of §3.3 and Appendix C.2). Velocities reported in the frame
// are relative to it: v_F = R^T (v_W - ω × (p_W - origin_W)). Leave it zero for a frame that is
// only rotated, not rotating.
struct Frame {
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_WF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d angular_velocity_W = Eigen::Vector3d::Zero();

  Eigen::Vector3d PositionInFrame(const Eigen::Vector3d& position_W) const {
    return rotation_WF.transpose() * (position_W - origin_W);
  }
  // A free vector (force, normal, branch vector) in frame coordinates.
  Eigen::Vector3d VectorInFrame(const Eigen::Vector3d& vector_W) const {
    return rotation_WF.transpose() * vector_W;
  }
  Eigen::Vector3d VelocityInFrame(const Eigen::Vector3d& position_W,
                                  const Eigen::Vector3d& velocity_W) const {
    return rotation_WF.transpose() *
           (velocity_W - angular_velocity_W.cross(position_W - origin_W));
  }
  // A second-order tensor T_W in frame coordinates: R^T T_W R.
  Eigen::Matrix3d TensorInFrame(const Eigen::Matrix3d& tensor_W) const {
    return rotation_WF.transpose() * tensor_W * rotation_WF;
  }
};

// OK if `rotation_WF` is a proper rotation (orthonormal, det +1) to 1e-9.
absl::Status ValidateFrame(const Frame& frame);

// A frame whose axes are the columns (x_axis_W, y_axis_W, z_axis_W); the axes are
// re-orthonormalised (Gram-Schmidt in the order z, y, x) so nearly-orthogonal input is accepted.
// Fails if the axes are degenerate or left-handed.
absl::StatusOr<Frame> FrameFromAxes(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& x_axis_W,
                                    const Eigen::Vector3d& y_axis_W, const Eigen::Vector3d& z_axis_W);

// A box aligned with the axes of `frame`: centre and edge lengths [m] in frame coordinates.
// In 2D snapshots the z extent is ignored (the region is the x-y rectangle).
struct Region {
  Frame frame;
  Eigen::Vector3d center_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d size_F = Eigen::Vector3d::Zero();

  // Half-open in no direction: a point on a face counts as inside.
  bool Contains(const Eigen::Vector3d& position_W, int dimension = 3) const;
  // Volume [m^3] (dimension 3) or area [m^2] (dimension 2) of the box.
  double Measure(int dimension) const;
};

// OK if the frame is valid, every used edge length is > 0 and `dimension` is 2 or 3.
absl::Status ValidateRegion(const Region& region, int dimension);

// The world-frame box with corners `min_W` and `max_W`.
Region WorldBoxRegion(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W);

// The snapshot's whole domain box (world frame). Fails if the domain box is empty.
absl::StatusOr<Region> DomainRegion(const Snapshot& snapshot);

// Particle id -> index into snapshot.particles.
std::unordered_map<int64_t, int> ParticleIndexById(const ParticleFrame& particles);

struct ContactFilter {
  // Contacts with a wall (second_id == -1).
  bool include_wall_contacts = true;
  // Contacts where either particle is fixed (bumpy-wall particles).
  bool include_fixed_particle_contacts = true;
};

// Indices of contacts whose contact point lies in `region` and that pass `filter`. Fixed-particle
// filtering needs ids that resolve in snapshot.particles; unresolved ids fail with NotFound.
absl::StatusOr<std::vector<int>> ContactsInRegion(const Snapshot& snapshot, const Region& region,
                                                  const ContactFilter& filter = {});

// Indices of particles whose centroid lies in `region` (fixed particles excluded unless asked).
std::vector<int> ParticlesInRegion(const Snapshot& snapshot, const Region& region,
                                   bool include_fixed = false);

// Total contact force on `first` of contact `index`: normal + tangential [N].
inline Eigen::Vector3d ContactForce(const ContactFrame& contacts, int index) {
  return contacts.normal_forces[index] + contacts.tangential_forces[index];
}

// OK if every per-particle / per-contact array has the same length as the ids.
absl::Status ValidateSnapshotArrays(const Snapshot& snapshot);

}  // namespace granular::analysis

#endif  // ANALYSIS_REGION_REGION_H_
