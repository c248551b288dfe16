#include "granular/boundary/membrane.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace granular {

double PressureSchedule::PressureAt(double time) const {
  if (time < ramp_start_time) return start_pressure;
  if (ramp_duration <= 0.0 || time >= ramp_start_time + ramp_duration) return end_pressure;
  const double fraction = (time - ramp_start_time) / ramp_duration;
  return start_pressure + fraction * (end_pressure - start_pressure);
}

void AddBondLoads(const MembraneKinematics& kinematics, double dt, Membrane* membrane,
                  MembraneLoads* loads) {
  const std::vector<Eigen::Vector3d>& x = kinematics.position;
  const std::vector<Eigen::Vector3d>& v = kinematics.velocity;
  const std::vector<Eigen::Vector3d>& omega = kinematics.angular_velocity;
  std::vector<Eigen::Vector3d>& shear = membrane->shear_displacements;
  if (shear.size() != membrane->bonds.size()) {
    shear.assign(membrane->bonds.size(), Eigen::Vector3d::Zero());
  }
  for (size_t b = 0; b < membrane->bonds.size(); ++b) {
    const MembraneBond& bond = membrane->bonds[b];
    const int32_t i = bond.first;
    const int32_t j = bond.second;
    const Eigen::Vector3d separation = x[j] - x[i];
    const double length = separation.norm();
    const Eigen::Vector3d normal = separation / length;
    const double half = 0.5 * length;
    // Material velocities at the midpoint: spin terms make a rigid rotation load nothing.
    const Eigen::Vector3d relative_velocity =
        (v[j] - half * omega[j].cross(normal)) - (v[i] + half * omega[i].cross(normal));
    const double normal_velocity = relative_velocity.dot(normal);
    const Eigen::Vector3d tangential_velocity = relative_velocity - normal_velocity * normal;
    Eigen::Vector3d& spring = shear[b];
    const double spring_length = spring.norm();
    if (spring_length > 0.0) {
      // Turn the stored spring with the bond (projection onto the new tangent plane, magnitude
      // kept) so a bond that turns does not shed or gain shear load.
      const Eigen::Vector3d projected = spring - spring.dot(normal) * normal;
      const double projected_length = projected.norm();
      spring = projected_length > 0.0 ? Eigen::Vector3d(projected * (spring_length / projected_length))
                                      : Eigen::Vector3d::Zero();
    }
    spring += dt * tangential_velocity;
    const Eigen::Vector3d shear_force =
        bond.shear_stiffness * spring + bond.shear_damping * tangential_velocity;
    const Eigen::Vector3d force_on_first =
        (bond.normal_stiffness * (length - bond.rest_length) +
         bond.normal_damping * normal_velocity) * normal + shear_force;
    loads->force[i] += force_on_first;
    loads->force[j] -= force_on_first;
    // Both members get the same torque: F acts on i at +ℓ/2 n, −F on j at −ℓ/2 n.
    const Eigen::Vector3d torque = (half * normal).cross(shear_force);
    loads->torque[i] += torque;
    loads->torque[j] += torque;
  }
}

void AddPressureLoads(const std::vector<MembraneTriangle>& triangles,
                      const std::vector<Eigen::Vector3d>& position, double pressure,
                      MembraneLoads* loads) {
  if (pressure == 0.0) return;
  // −P A / 3 per vertex with A = ½ (x_b − x_a) × (x_c − x_a): the 1/6 folds both factors.
  const double scale = -pressure / 6.0;
  for (const MembraneTriangle& t : triangles) {
    const Eigen::Vector3d& a = position[t[0]];
    const Eigen::Vector3d vertex_force = scale * (position[t[1]] - a).cross(position[t[2]] - a);
    loads->force[t[0]] += vertex_force;
    loads->force[t[1]] += vertex_force;
    loads->force[t[2]] += vertex_force;
  }
}

void ComputeMembraneLoads(const MembraneKinematics& kinematics, double pressure, double dt,
                          Membrane* membrane, MembraneLoads* loads) {
  const size_t count = membrane->member_ids.size();
  loads->force.assign(count, Eigen::Vector3d::Zero());
  loads->torque.assign(count, Eigen::Vector3d::Zero());
  AddBondLoads(kinematics, dt, membrane, loads);
  AddPressureLoads(membrane->triangles, kinematics.position, pressure, loads);
}

double EnclosedVolume(const std::vector<MembraneTriangle>& triangles,
                      const std::vector<Eigen::Vector3d>& position) {
  double six_volume = 0.0;
  for (const MembraneTriangle& t : triangles) {
    six_volume += position[t[0]].dot(position[t[1]].cross(position[t[2]]));
  }
  return six_volume / 6.0;
}

absl::StatusOr<BoxMembrane> BuildBoxMembrane(const BoxMembraneSpec& spec, int64_t first_id) {
  const double diameter = spec.sphere_diameter;
  if (!(diameter > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("box membrane sphere diameter must be > 0 m, got ", diameter));
  }
  if (!(spec.max_spacing >= diameter)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "box membrane spacing must be >= the sphere diameter ", diameter,
        " m (bonded neighbours must not overlap at rest), got ", spec.max_spacing, " m"));
  }
  const Eigen::Vector3d centre_box = spec.inner_size + Eigen::Vector3d::Constant(diameter);
  int cells[3];
  BoxMembrane result;
  for (int axis = 0; axis < 3; ++axis) {
    if (!(spec.inner_size[axis] > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("box membrane inner size along axis ", axis,
                                                     " must be > 0 m, got ",
                                                     spec.inner_size[axis]));
    }
    // The slack makes a side that is a whole number of max spacings (6 mm at 1.2 mm) give that
    // number of cells, not one more from the quotient's round-off.
    constexpr double kWholeCellSlack = 1e-9;
    cells[axis] =
        static_cast<int>(std::ceil(centre_box[axis] / spec.max_spacing - kWholeCellSlack));
    result.spacing[axis] = centre_box[axis] / cells[axis];
    if (cells[axis] < 2 || result.spacing[axis] < diameter) {
      return absl::InvalidArgumentError(absl::StrCat(
          "box membrane along axis ", axis, ": inner size ", spec.inner_size[axis],
          " m plus the sphere diameter must split into >= 2 cells of spacing in [d, max spacing] = [",
          diameter, ", ", spec.max_spacing, "] m, got ", cells[axis], " cells of ",
          result.spacing[axis], " m (raise the max spacing or the size)"));
    }
  }
  const Eigen::Vector3d corner = spec.center - 0.5 * centre_box;
  const int nx = cells[0] + 1, ny = cells[1] + 1, nz = cells[2] + 1;
  auto flat = [&](int i, int j, int k) { return (static_cast<size_t>(k) * ny + j) * nx + i; };
  std::vector<int32_t> member(static_cast<size_t>(nx) * ny * nz, -1);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const bool surface = i == 0 || i == nx - 1 || j == 0 || j == ny - 1 || k == 0 ||
                             k == nz - 1;
        if (!surface) continue;
        member[flat(i, j, k)] = static_cast<int32_t>(result.positions.size());
        result.positions.push_back(corner + Eigen::Vector3d(i * result.spacing.x(),
                                                            j * result.spacing.y(),
                                                            k * result.spacing.z()));
      }
    }
  }
  result.sphere_radius = 0.5 * diameter;
  Membrane& membrane = result.membrane;
  membrane.pressure = spec.pressure;
  for (size_t m = 0; m < result.positions.size(); ++m) {
    membrane.member_ids.push_back(first_id + static_cast<int64_t>(m));
  }
  // Bonds: +1 lattice neighbours that are also on the surface. With >= 2 cells per axis two such
  // neighbours always share a face, so no bond cuts through the inside.
  const int extent[3] = {nx, ny, nz};
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const int32_t a = member[flat(i, j, k)];
        if (a < 0) continue;
        for (int axis = 0; axis < 3; ++axis) {
          int index[3] = {i, j, k};
          if (++index[axis] >= extent[axis]) continue;
          const int32_t b = member[flat(index[0], index[1], index[2])];
          if (b < 0) continue;
          MembraneBond bond;
          bond.first = a;
          bond.second = b;
          bond.rest_length = (result.positions[b] - result.positions[a]).norm();
          bond.normal_stiffness = spec.normal_stiffness;
          bond.shear_stiffness = spec.shear_stiffness;
          bond.normal_damping = spec.normal_damping;
          bond.shear_damping = spec.shear_damping;
          membrane.bonds.push_back(bond);
        }
      }
    }
  }
  // Two triangles per face cell. Face axis a with in-face axes (b, c) = (a+1, a+2) mod 3, so
  // e_b × e_c = e_a: (00, 10, 11) is counter-clockwise seen from +e_a, reversed on the −e_a face.
  for (int axis = 0; axis < 3; ++axis) {
    const int b_axis = (axis + 1) % 3;
    const int c_axis = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const int level = side == 0 ? 0 : extent[axis] - 1;
      for (int u = 0; u + 1 < extent[b_axis]; ++u) {
        for (int w = 0; w + 1 < extent[c_axis]; ++w) {
          auto at = [&](int du, int dw) {
            int index[3];
            index[axis] = level;
            index[b_axis] = u + du;
            index[c_axis] = w + dw;
            return member[flat(index[0], index[1], index[2])];
          };
          const int32_t p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          if (side == 1) {
            membrane.triangles.push_back({p00, p10, p11});
            membrane.triangles.push_back({p00, p11, p01});
          } else {
            membrane.triangles.push_back({p00, p11, p10});
            membrane.triangles.push_back({p00, p01, p11});
          }
        }
      }
    }
  }
  membrane.shear_displacements.assign(membrane.bonds.size(), Eigen::Vector3d::Zero());
  return result;
}

}  // namespace granular
