#include "analysis/region/region.h"

#include <cmath>
#include <string>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"

namespace granular::analysis {
namespace {

// Orthonormality tolerance for user-supplied rotations: far above round-off of a product of a
// few rotations (~1e-15), far below any real misalignment.
constexpr double kRotationTolerance = 1e-9;

bool IsFixedParticle(const ParticleFrame& particles, int index) {
  return !particles.is_fixed.empty() && particles.is_fixed[index] != 0;
}

}  // namespace

absl::Status ValidateFrame(const Frame& frame) {
  const Eigen::Matrix3d& r = frame.rotation_WF;
  const double orthonormality_error = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (!(orthonormality_error <= kRotationTolerance)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "frame.rotation_WF must be orthonormal; |R^T R - I| = ", orthonormality_error));
  }
  if (r.determinant() < 0.0) {
    return absl::InvalidArgumentError("frame.rotation_WF must be a proper rotation (det +1)");
  }
  return absl::OkStatus();
}

absl::StatusOr<Frame> FrameFromAxes(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& x_axis_W,
                                    const Eigen::Vector3d& y_axis_W,
                                    const Eigen::Vector3d& z_axis_W) {
  if (z_axis_W.norm() == 0.0 || y_axis_W.norm() == 0.0 || x_axis_W.norm() == 0.0) {
    return absl::InvalidArgumentError("FrameFromAxes: axes must be non-zero");
  }
  const Eigen::Vector3d z = z_axis_W.normalized();
  Eigen::Vector3d y = y_axis_W - y_axis_W.dot(z) * z;
  if (y.norm() <= kRotationTolerance * y_axis_W.norm()) {
    return absl::InvalidArgumentError("FrameFromAxes: y axis is parallel to z axis");
  }
  y.normalize();
  const Eigen::Vector3d x = y.cross(z);
  if (x.dot(x_axis_W) <= 0.0) {
    return absl::InvalidArgumentError(
        "FrameFromAxes: axes are left-handed (x must be along y × z)");
  }
  Frame frame;
  frame.origin_W = origin_W;
  frame.rotation_WF.col(0) = x;
  frame.rotation_WF.col(1) = y;
  frame.rotation_WF.col(2) = z;
  return frame;
}

bool Region::Contains(const Eigen::Vector3d& position_W, int dimension) const {
  const Eigen::Vector3d offset = frame.PositionInFrame(position_W) - center_F;
  const int axes = dimension == 2 ? 2 : 3;
  for (int axis = 0; axis < axes; ++axis) {
    if (std::abs(offset[axis]) > 0.5 * size_F[axis]) return false;
  }
  return true;
}

double Region::Measure(int dimension) const {
  return dimension == 2 ? size_F.x() * size_F.y() : size_F.prod();
}

absl::Status ValidateRegion(const Region& region, int dimension) {
  if (dimension != 2 && dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("dimension must be 2 or 3, got ", dimension));
  }
  const absl::Status frame_status = ValidateFrame(region.frame);
  if (!frame_status.ok()) return frame_status;
  for (int axis = 0; axis < dimension; ++axis) {
    if (!(region.size_F[axis] > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("region.size_F[", axis,
                                                     "] must be > 0 m, got ", region.size_F[axis]));
    }
  }
  return absl::OkStatus();
}

Region WorldBoxRegion(const Eigen::Vector3d& min_W, const Eigen::Vector3d& max_W) {
  Region region;
  region.center_F = 0.5 * (min_W + max_W);
  region.size_F = max_W - min_W;
  return region;
}

absl::StatusOr<Region> DomainRegion(const Snapshot& snapshot) {
  const Region region = WorldBoxRegion(snapshot.domain_min, snapshot.domain_max);
  const absl::Status status = ValidateRegion(region, snapshot.dimension);
  if (!status.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("snapshot domain box is empty: ", status.message()));
  }
  return region;
}

std::unordered_map<int64_t, int> ParticleIndexById(const ParticleFrame& particles) {
  std::unordered_map<int64_t, int> index_by_id;
  index_by_id.reserve(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    index_by_id.emplace(particles.ids[i], static_cast<int>(i));
  }
  return index_by_id;
}

absl::StatusOr<std::vector<int>> ContactsInRegion(const Snapshot& snapshot, const Region& region,
                                                  const ContactFilter& filter) {
  const ContactFrame& contacts = snapshot.contacts;
  std::unordered_map<int64_t, int> index_by_id;
  if (!filter.include_fixed_particle_contacts) {
    index_by_id = ParticleIndexById(snapshot.particles);
  }
  std::vector<int> selected;
  for (size_t c = 0; c < contacts.size(); ++c) {
    const bool is_wall = contacts.second_ids[c] < 0;
    if (is_wall && !filter.include_wall_contacts) continue;
    if (!region.Contains(contacts.points[c], snapshot.dimension)) continue;
    if (!filter.include_fixed_particle_contacts) {
      bool touches_fixed = false;
      for (const int64_t id : {contacts.first_ids[c], contacts.second_ids[c]}) {
        if (id < 0) continue;
        const auto it = index_by_id.find(id);
        if (it == index_by_id.end()) {
          return absl::NotFoundError(
              absl::StrCat("contact ", c, " refers to particle id ", id, " not in the snapshot"));
        }
        touches_fixed = touches_fixed || IsFixedParticle(snapshot.particles, it->second);
      }
      if (touches_fixed) continue;
    }
    selected.push_back(static_cast<int>(c));
  }
  return selected;
}

std::vector<int> ParticlesInRegion(const Snapshot& snapshot, const Region& region,
                                   bool include_fixed) {
  std::vector<int> selected;
  const ParticleFrame& particles = snapshot.particles;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!include_fixed && IsFixedParticle(particles, static_cast<int>(i))) continue;
    if (region.Contains(particles.positions[i], snapshot.dimension)) {
      selected.push_back(static_cast<int>(i));
    }
  }
  return selected;
}

absl::Status ValidateSnapshotArrays(const Snapshot& snapshot) {
  const ParticleFrame& p = snapshot.particles;
  const size_t n = p.ids.size();
  auto check = [](const char* name, size_t size, size_t expected, bool may_be_empty) {
    if (size == expected || (may_be_empty && size == 0)) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrCat("snapshot.", name, " has ", size, " entries, expected ", expected));
  };
  for (const absl::Status& s :
       {check("particles.positions", p.positions.size(), n, false),
        check("particles.velocities", p.velocities.size(), n, false),
        check("particles.radii", p.radii.size(), n, false),
        check("particles.masses", p.masses.size(), n, true),
        check("particles.is_fixed", p.is_fixed.size(), n, true)}) {
    if (!s.ok()) return s;
  }
  const ContactFrame& c = snapshot.contacts;
  const size_t m = c.first_ids.size();
  for (const absl::Status& s :
       {check("contacts.second_ids", c.second_ids.size(), m, false),
        check("contacts.points", c.points.size(), m, false),
        check("contacts.normals", c.normals.size(), m, false),
        check("contacts.normal_forces", c.normal_forces.size(), m, false),
        check("contacts.tangential_forces", c.tangential_forces.size(), m, false),
        check("contacts.branch_vectors", c.branch_vectors.size(), m, false)}) {
    if (!s.ok()) return s;
  }
  if (snapshot.dimension != 2 && snapshot.dimension != 3) {
    return absl::InvalidArgumentError(
        absl::StrCat("snapshot.dimension must be 2 or 3, got ", snapshot.dimension));
  }
  return absl::OkStatus();
}

}  // namespace granular::analysis
