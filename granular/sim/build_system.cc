#include "granular/sim/build_system.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "absl/strings/str_cat.h"
#include "granular/boundary/membrane.h"
#include "granular/common/constants.h"
#include "granular/common/rng.h"
#include "granular/common/status_macros.h"
#include "granular/sim/proto_vector.h"
#include "granular/contact/hooke_contact.h"
#include "granular/sim/build_shapes.h"
#include "granular/sim/liggghts_data_file.h"
#include "granular/sim/study_config.h"

namespace granular {
namespace {

struct MassModel {
  int dimension;
  double disk_length;  // [m], 2D only
  double Mass(double density, double radius) const {
    return dimension == 3 ? density * 4.0 / 3.0 * kPi * radius * radius * radius
                          : density * kPi * radius * radius * disk_length;
  }
  // I = c m r^2: solid sphere 2/5, solid disk (cylinder about its axis) 1/2.
  double InertiaFactor() const { return dimension == 3 ? 0.4 : 0.5; }
};

// Spatial hash used by random sequential deposition to reject overlapping beads.
class OverlapGrid {
 public:
  explicit OverlapGrid(double cell) : cell_(cell) {}
  bool Overlaps(const Eigen::Vector3d& x, double r) const {
    const auto c = Cell(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(Key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (const auto& [y, s] : it->second)
            if ((x - y).squaredNorm() < (r + s) * (r + s)) return true;
        }
    return false;
  }
  void Insert(const Eigen::Vector3d& x, double r) {
    const auto c = Cell(x);
    cells_[Key(c[0], c[1], c[2])].emplace_back(x, r);
  }

 private:
  std::array<int64_t, 3> Cell(const Eigen::Vector3d& x) const {
    return {static_cast<int64_t>(std::floor(x.x() / cell_)),
            static_cast<int64_t>(std::floor(x.y() / cell_)),
            static_cast<int64_t>(std::floor(x.z() / cell_))};
  }
  static uint64_t Key(int64_t a, int64_t b, int64_t c) {
    return (static_cast<uint64_t>(a) * 73856093ULL) ^ (static_cast<uint64_t>(b) * 19349663ULL) ^
           (static_cast<uint64_t>(c) * 83492791ULL);
  }
  double cell_;
  std::unordered_map<uint64_t, std::vector<std::pair<Eigen::Vector3d, double>>> cells_;
};

// Distance test against a CylinderClip: true when a sphere of `radius` at `x` lies wholly inside
// (always true when the clip is unset, radius 0).
class CylinderInterior {
 public:
  explicit CylinderInterior(const proto::CylinderClip& clip)
      : active_(clip.radius_m() > 0.0),
        point_(ToEigen(clip.axis_point_m())),
        axis_(active_ ? ToEigen(clip.axis()).normalized() : Eigen::Vector3d::UnitZ()),
        radius_(clip.radius_m()) {}
  bool active() const { return active_; }
  bool Contains(const Eigen::Vector3d& x, double radius) const {
    if (!active_) return true;
    const Eigen::Vector3d offset = x - point_;
    const double axial = offset.dot(axis_);
    return (offset - axial * axis_).norm() + radius <= radius_;
  }

 private:
  bool active_;
  Eigen::Vector3d point_, axis_;
  double radius_;
};

double DrawDiameter(const proto::SizeDistribution& sizes, Rng& rng) {
  if (sizes.standard_deviation_m() == 0.0) return sizes.mean_diameter_m();
  return rng.TruncatedNormal(sizes.mean_diameter_m(), sizes.standard_deviation_m(),
                             sizes.min_diameter_m(), sizes.max_diameter_m());
}

absl::Status AddLattice(const proto::ParticleSource& source, int32_t material, double density,
                        const MassModel& masses, int dimension, Rng rng, int64_t& next_id,
                        Particles& particles) {
  const proto::LatticeFill& lattice = source.lattice();
  const double max_diameter = source.sizes().max_diameter_m();
  const double spacing = lattice.spacing_in_max_diameters() * max_diameter;
  const Eigen::Vector3d low = ToEigen(lattice.box_min_m());
  const Eigen::Vector3d high = ToEigen(lattice.box_max_m());
  int counts[3];
  for (int axis = 0; axis < 3; ++axis) {
    counts[axis] = static_cast<int>(std::floor((high[axis] - low[axis]) / spacing));
  }
  if (dimension == 2) counts[2] = 1;
  if (counts[0] < 1 || counts[1] < 1 || counts[2] < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        "particles lattice box (", high.x() - low.x(), " x ", high.y() - low.y(), " x ",
        high.z() - low.z(), " m) holds no lattice site at spacing ", spacing, " m"));
  }
  const CylinderInterior interior(lattice.inside_cylinder());
  int64_t placed = 0;
  for (int k = 0; k < counts[2]; ++k)
    for (int j = 0; j < counts[1]; ++j)
      for (int i = 0; i < counts[0]; ++i) {
        if (lattice.max_count() > 0 && placed >= lattice.max_count()) return absl::OkStatus();
        Eigen::Vector3d x = low + spacing * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (dimension == 2) x.z() = 0.0;
        // The whole jitter cell must fit, so the site test needs no random draw and the stream
        // of draws for the kept sites does not depend on the clip.
        if (!interior.Contains(x, 0.5 * spacing)) continue;
        const double diameter = DrawDiameter(source.sizes(), rng);
        const double play = 0.5 * (spacing - diameter) * lattice.jitter_fraction();
        x.x() += rng.Uniform(-play, play);
        x.y() += rng.Uniform(-play, play);
        x.z() = dimension == 2 ? 0.0 : x.z() + rng.Uniform(-play, play);
        const double radius = 0.5 * diameter;
        particles.Add(next_id++, x, radius, masses.Mass(density, radius), masses.InertiaFactor(),
                      material, Particles::kFree);
        ++placed;
      }
  return absl::OkStatus();
}

// Random sequential deposition of touching-the-wall beads on a plane, plate or drum mantle,
// within the domain box.
absl::Status AddGluedLayer(const proto::ParticleSource& source, const proto::Wall& wall,
                           int32_t wall_index, int32_t material, double density,
                           const MassModel& masses, const proto::Domain& domain, Rng rng,
                           int64_t& next_id, Particles& particles) {
  const Eigen::Vector3d low = ToEigen(domain.min_m());
  const Eigen::Vector3d high = ToEigen(domain.max_m());
  const double mean_radius = 0.5 * source.sizes().mean_diameter_m();
  // Sampler returns a point on the wall surface and the unit normal into the domain.
  std::function<std::pair<Eigen::Vector3d, Eigen::Vector3d>()> sample;
  double area = 0.0;
  if (wall.has_plane() || wall.has_plate()) {
    const Eigen::Vector3d normal =
        ToEigen(wall.has_plane() ? wall.plane().normal() : wall.plate().normal()).normalized();
    const Eigen::Vector3d origin =
        ToEigen(wall.has_plane() ? wall.plane().point_m() : wall.plate().center_m());
    Eigen::Vector3d u, v;
    double half_u, half_v;
    Eigen::Vector3d center = origin;
    if (wall.has_plate()) {
      const Eigen::Vector3d edge = ToEigen(wall.plate().edge_direction());
      u = (edge - edge.dot(normal) * normal).normalized();
      v = normal.cross(u);
      half_u = wall.plate().half_length_m();
      half_v = wall.plate().half_width_m();
    } else {
      // Axis-aligned planes: cover the domain's footprint.
      u = normal.unitOrthogonal();
      v = normal.cross(u);
      const Eigen::Vector3d mid = 0.5 * (low + high);
      center = mid - (mid - origin).dot(normal) * normal;
      const Eigen::Vector3d extent = high - low;
      half_u = 0.5 * std::abs(extent.dot(u.cwiseAbs()));
      half_v = 0.5 * std::abs(extent.dot(v.cwiseAbs()));
    }
    area = 4.0 * half_u * half_v;
    sample = [=, &rng]() {
      return std::make_pair(
          Eigen::Vector3d(center + rng.Uniform(-half_u, half_u) * u + rng.Uniform(-half_v, half_v) * v),
          normal);
    };
  } else if (wall.has_cylinder()) {
    const Eigen::Vector3d axis = ToEigen(wall.cylinder().axis()).normalized();
    const Eigen::Vector3d base = ToEigen(wall.cylinder().axis_point_m());
    const double radius = wall.cylinder().radius_m();
    const double a0 = std::min((low - base).dot(axis), (high - base).dot(axis));
    const double a1 = std::max((low - base).dot(axis), (high - base).dot(axis));
    const Eigen::Vector3d e1 = axis.unitOrthogonal();
    const Eigen::Vector3d e2 = axis.cross(e1);
    area = 2.0 * kPi * radius * (a1 - a0);
    sample = [=, &rng]() {
      const double angle = rng.Uniform(0.0, 2.0 * kPi);
      const Eigen::Vector3d outward = std::cos(angle) * e1 + std::sin(angle) * e2;
      return std::make_pair(Eigen::Vector3d(base + rng.Uniform(a0, a1) * axis + radius * outward),
                            Eigen::Vector3d(-outward));
    };
  }
  const CylinderInterior interior(source.glued_layer().inside_cylinder());
  if (interior.active()) {
    // Area inside the clip, estimated from a fixed number of surface samples drawn on their own
    // stream (so the deposition draws below do not depend on the estimate).
    constexpr int kAreaSamples = 20000;
    Rng area_rng = rng.Fork(0xA5EA);
    std::swap(rng, area_rng);
    int inside = 0;
    for (int k = 0; k < kAreaSamples; ++k) {
      const auto [surface_point, normal] = sample();
      if (interior.Contains(surface_point, 0.0)) ++inside;
    }
    std::swap(rng, area_rng);
    area *= static_cast<double>(inside) / kAreaSamples;
  }
  const int64_t target =
      static_cast<int64_t>(source.glued_layer().coverage() * area / (kPi * mean_radius * mean_radius));
  // Deposition slows near jamming; the attempt bound keeps set-up time predictable.
  const int64_t max_attempts = 50 * target + 1000;
  OverlapGrid grid(2.0 * source.sizes().max_diameter_m());
  int64_t placed = 0;
  for (int64_t attempt = 0; attempt < max_attempts && placed < target; ++attempt) {
    const double radius = 0.5 * DrawDiameter(source.sizes(), rng);
    const auto [surface_point, normal] = sample();
    const Eigen::Vector3d x = surface_point + radius * normal;
    if (!interior.Contains(x, 0.0)) continue;
    if (grid.Overlaps(x, radius)) continue;
    grid.Insert(x, radius);
    particles.Add(next_id++, x, radius, masses.Mass(density, radius), masses.InertiaFactor(),
                  material, wall_index);
    ++placed;
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<BuiltSystem> BuildSystem(const proto::Study& study, const std::string& base_dir,
                                        int threads_override) {
  RETURN_IF_ERROR(ValidateStudy(study));
  const int dimension = study.dimension();
  std::map<std::string, int32_t> material_index;
  for (int i = 0; i < study.materials_size(); ++i) material_index[study.materials(i).name()] = i;
  std::map<std::string, int32_t> wall_index;
  for (int i = 0; i < study.walls_size(); ++i) wall_index[study.walls(i).name()] = i;

  const Eigen::Vector3d gravity = ToEigen(study.gravity_m_per_s2());
  const proto::ContactLaw& law = study.contact();
  const double disk_length =
      law.has_cylinder_2d() ? law.cylinder_2d().cylinder_length_m() : 0.0;

  // Particles first: the mean size and mass set the stiffness scaling and the time step.
  std::vector<DataFile> data_files(study.particles_size());
  for (int s = 0; s < study.particles_size(); ++s) {
    if (!study.particles(s).has_data_file()) continue;
    std::string path = study.particles(s).data_file().path();
    if (!path.empty() && path[0] != '/') path = base_dir + "/" + path;
    ASSIGN_OR_RETURN(data_files[s], ReadLiggghtsDataFile(path));
  }
  double mean_diameter = 0.0;
  double reference_density = 0.0;
  for (int s = 0; s < study.particles_size() && mean_diameter == 0.0; ++s) {
    const proto::ParticleSource& source = study.particles(s);
    if (source.has_lattice()) {
      mean_diameter = source.sizes().mean_diameter_m();
      reference_density = study.materials(material_index[source.material()]).density_kg_per_m3();
    } else if (source.has_data_file() && !data_files[s].atoms.empty()) {
      double sum = 0.0;
      for (const DataFileAtom& atom : data_files[s].atoms) sum += atom.diameter;
      mean_diameter = sum / data_files[s].atoms.size();
      reference_density = data_files[s].atoms.front().density;
    }
  }
  if (mean_diameter == 0.0) {
    return absl::InvalidArgumentError("particles: no free particle to set the mean diameter");
  }
  const MassModel masses{dimension, law.has_cylinder_2d() ? disk_length : mean_diameter};
  const double mean_mass = masses.Mass(reference_density, 0.5 * mean_diameter);

  // Level-set shapes, built once and shared by every particle of a shape (build_shapes.h).
  ASSIGN_OR_RETURN(ShapeTable shapes, BuildShapeTable(study));
  const std::map<std::string, int32_t> shape_index = ShapeIndex(study);

  Particles particles;
  int64_t next_id = 1;
  const Rng root_rng(study.seed());
  for (int s = 0; s < study.particles_size(); ++s) {
    const proto::ParticleSource& source = study.particles(s);
    const int32_t material = material_index[source.material()];
    const double density = study.materials(material).density_kg_per_m3();
    const Rng& source_root = source.seed() != 0 ? Rng(source.seed()) : root_rng;
    Rng rng = source_root.Fork(static_cast<uint64_t>(s) + 1);
    switch (source.placement_case()) {
      case proto::ParticleSource::kLattice:
        if (!source.shape().empty()) {
          const int32_t k = shape_index.at(source.shape());
          RETURN_IF_ERROR(AddLevelSetLattice(source, absl::StrCat("particles[", s, "]"), k,
                                             (*shapes)[k], material, density,
                                             masses.disk_length, rng, next_id, particles));
          break;
        }
        RETURN_IF_ERROR(
            AddLattice(source, material, density, masses, dimension, rng, next_id, particles));
        break;
      case proto::ParticleSource::kGluedLayer: {
        const int32_t w = wall_index[source.glued_layer().wall()];
        RETURN_IF_ERROR(AddGluedLayer(source, study.walls(w), w, material, density, masses,
                                      study.domain(), rng, next_id, particles));
        break;
      }
      case proto::ParticleSource::kDataFile:
        for (const DataFileAtom& atom : data_files[s].atoms) {
          const double radius = 0.5 * atom.diameter;
          Eigen::Vector3d x = atom.position;
          if (dimension == 2) x.z() = 0.0;
          particles.Add(next_id++, x, radius, masses.Mass(atom.density, radius),
                        masses.InertiaFactor(), material, Particles::kFree);
          particles.velocity.back() = atom.velocity;
          particles.angular_velocity.back() = atom.angular_velocity;
          if (dimension == 2) {
            particles.velocity.back().z() = 0.0;
            particles.angular_velocity.back().x() = 0.0;
            particles.angular_velocity.back().y() = 0.0;
          }
        }
        break;
      case proto::ParticleSource::PLACEMENT_NOT_SET:
        break;
    }
  }

  // Membranes: their spheres join the particles (ids after the sources'), bonds and triangles
  // refer to them by id (granular/boundary/membrane.h).
  std::vector<Membrane> membranes;
  double max_bond_stiffness = 0.0;
  int stiffest_membrane = -1;
  double lightest_member = 0.0;
  for (int m = 0; m < study.membranes_size(); ++m) {
    const proto::Membrane& config = study.membranes(m);
    const proto::BoxMembrane& box = config.box();
    BoxMembraneSpec spec;
    spec.center = ToEigen(box.center_m());
    spec.inner_size = ToEigen(box.inner_size_m());
    spec.sphere_diameter = box.sphere_diameter_m();
    spec.max_spacing = box.max_spacing_in_diameters() * box.sphere_diameter_m();
    spec.normal_stiffness = config.bond_normal_stiffness_n_per_m();
    spec.shear_stiffness =
        config.bond_shear_to_normal_stiffness_ratio() * config.bond_normal_stiffness_n_per_m();
    spec.normal_damping = config.bond_normal_damping_kg_per_s();
    spec.shear_damping = config.bond_shear_damping_kg_per_s();
    spec.pressure.start_pressure = config.pressure().start_pressure_pa();
    spec.pressure.end_pressure = config.pressure().end_pressure_pa();
    spec.pressure.ramp_start_time = config.pressure().ramp_start_time_s();
    spec.pressure.ramp_duration = config.pressure().ramp_duration_s();
    absl::StatusOr<BoxMembrane> built_membrane = BuildBoxMembrane(spec, next_id);
    if (!built_membrane.ok()) {
      return absl::InvalidArgumentError(absl::StrCat("membranes[", m, "].box: ",
                                                     built_membrane.status().message()));
    }
    const int32_t material = material_index[config.material()];
    const double density = study.materials(material).density_kg_per_m3();
    const double radius = built_membrane->sphere_radius;
    for (const Eigen::Vector3d& x : built_membrane->positions) {
      particles.Add(next_id++, x, radius, masses.Mass(density, radius), masses.InertiaFactor(),
                    material, Particles::kFree);
    }
    built_membrane->membrane.name = config.name();
    membranes.push_back(std::move(built_membrane->membrane));
    const double member_mass = masses.Mass(density, radius);
    lightest_member = lightest_member > 0.0 ? std::min(lightest_member, member_mass) : member_mass;
    if (std::max(spec.normal_stiffness, spec.shear_stiffness) > max_bond_stiffness) {
      max_bond_stiffness = std::max(spec.normal_stiffness, spec.shear_stiffness);
      stiffest_membrane = m;
    }
  }

  // Pair table.
  const int material_count = study.materials_size();
  PairTable pairs(material_count);
  std::map<std::pair<int, int>, proto::PairCoefficients> explicit_pairs;
  for (const proto::MaterialPair& pair : law.pairs()) {
    const int a = material_index[pair.first()];
    const int b = material_index[pair.second()];
    explicit_pairs[{std::min(a, b), std::max(a, b)}] = pair.coefficients();
  }
  double hooke_stiffness = 0.0;
  if (law.has_hooke()) {
    if (law.hooke().has_normal_stiffness_n_per_m()) {
      hooke_stiffness = law.hooke().normal_stiffness_n_per_m();
    } else {
      const double g = gravity.norm();
      if (g <= 0.0) {
        return absl::InvalidArgumentError(
            "contact.hooke.normal_stiffness_in_mean_weight_per_diameter needs gravity, got "
            "|gravity_m_per_s2| = 0");
      }
      hooke_stiffness =
          law.hooke().normal_stiffness_in_mean_weight_per_diameter() * mean_mass * g / mean_diameter;
    }
  }
  double max_stiffness = 0.0;
  for (int a = 0; a < material_count; ++a) {
    for (int b = a; b < material_count; ++b) {
      const auto it = explicit_pairs.find({a, b});
      const proto::PairCoefficients& coefficients =
          it != explicit_pairs.end() ? it->second : law.default_pair();
      PairParameters params;
      if (law.has_hooke()) {
        params.normal_stiffness = hooke_stiffness;
        params.tangential_stiffness =
            law.hooke().tangential_to_normal_stiffness_ratio() * hooke_stiffness;
        params.absolute_normal_damping = law.hooke().has_absolute_normal_damping_kg_per_s()
                                             ? law.hooke().absolute_normal_damping_kg_per_s()
                                             : -1.0;
        params.tangential_damping = law.hooke().tangential_damping_kg_per_s();
      } else {
        // Thesis eq. 2.9-2.10: k_n = pi/4 E* L, 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
        const proto::Material& m1 = study.materials(a);
        const proto::Material& m2 = study.materials(b);
        const double inverse_modulus =
            (1.0 - m1.poisson_ratio() * m1.poisson_ratio()) / m1.youngs_modulus_pa() +
            (1.0 - m2.poisson_ratio() * m2.poisson_ratio()) / m2.youngs_modulus_pa();
        params.normal_stiffness = kPi / 4.0 / inverse_modulus * disk_length;
        params.tangential_stiffness =
            law.cylinder_2d().tangential_to_normal_stiffness_ratio() * params.normal_stiffness;
        params.absolute_normal_damping = law.cylinder_2d().damping_from_restitution() ? -1.0 : 0.0;
      }
      params.restitution = coefficients.restitution();
      params.sliding_friction = coefficients.sliding_friction();
      params.rolling_friction = coefficients.rolling_friction();
      params.rolling_damping_ratio = law.rolling().rolling_damping_ratio();
      switch (law.rolling().model()) {
        case proto::RollingResistance::EPSD2:
          params.rolling_model = RollingModel::kEpsd2;
          break;
        case proto::RollingResistance::CONSTANT_TORQUE:
          params.rolling_model = RollingModel::kConstantTorque;
          break;
        default:
          params.rolling_model = RollingModel::kNone;
      }
      pairs.Set(a, b, params);
      max_stiffness = std::max(max_stiffness, params.normal_stiffness);
    }
  }

  // Bonds join the stability bound like contact springs (same two-sphere oscillator).
  max_stiffness = std::max(max_stiffness, max_bond_stiffness);

  // Time step against the collision time (thesis: dt = t_c / 10).
  const PairParameters& reference_pair = pairs.Get(0, 0);
  auto gamma_for = [&](double effective_mass) {
    return reference_pair.absolute_normal_damping >= 0.0
               ? reference_pair.absolute_normal_damping
               : NormalDampingFromRestitution(reference_pair.restitution, effective_mass,
                                              reference_pair.normal_stiffness);
  };
  const double collision_time = DampedCollisionTime(0.5 * mean_mass, reference_pair.normal_stiffness,
                                                    gamma_for(0.5 * mean_mass));
  double lightest = mean_mass;
  for (int32_t i = 0; i < particles.size(); ++i)
    if (particles.is_free(i)) lightest = std::min(lightest, particles.mass[i]);
  const double shortest_collision = UndampedCollisionTime(0.5 * lightest, max_stiffness);
  double time_step = 0.0;
  const proto::Integrator& integrator = study.integrator();
  if (integrator.has_time_step_s()) {
    time_step = integrator.time_step_s();
    if (time_step > 0.2 * shortest_collision) {
      return absl::InvalidArgumentError(absl::StrCat(
          "integrator.time_step_s must be <= t_c/5 = ", 0.2 * shortest_collision,
          " s (t_c = ", shortest_collision,
          " s for the lightest pair at the stiffest k_n), got ", time_step, " s"));
    }
  } else {
    time_step = integrator.time_step_fraction_of_collision_time() * collision_time;
  }

  if (stiffest_membrane >= 0) {
    // A time step derived from the contacts' collision time knows nothing of the bonds.
    const double bond_time = UndampedCollisionTime(0.5 * lightest_member, max_bond_stiffness);
    if (time_step > 0.2 * bond_time) {
      return absl::InvalidArgumentError(absl::StrCat(
          "membranes[", stiffest_membrane, "].bond_normal_stiffness_n_per_m: the stiffest bond (",
          max_bond_stiffness, " N/m) between the lightest membrane spheres has t_c = ", bond_time,
          " s; the time step must be <= t_c/5 = ", 0.2 * bond_time, " s, got ", time_step,
          " s"));
    }
  }

  SystemSettings settings;
  settings.dimension = dimension;
  settings.gravity = gravity;
  if (dimension == 2) settings.gravity.z() = 0.0;
  settings.box.min = ToEigen(study.domain().min_m());
  settings.box.max = ToEigen(study.domain().max_m());
  settings.box.periodic[0] = study.domain().periodic_x();
  settings.box.periodic[1] = study.domain().periodic_y();
  settings.box.periodic[2] = study.domain().periodic_z();
  settings.time_step = time_step;
  settings.neighbor_skin =
      integrator.neighbor_skin_m() > 0.0 ? integrator.neighbor_skin_m() : 0.1 * mean_diameter;
  settings.scheme = integrator.scheme() == proto::Integrator::CENTERED_DAMPED
                        ? IntegratorScheme::kCenteredDamped
                        : IntegratorScheme::kVelocityVerlet;
  settings.global_damping = integrator.global_damping_per_s();
  settings.max_overlap_fraction = study.guards().max_overlap_fraction_of_radius() > 0.0
                                      ? study.guards().max_overlap_fraction_of_radius()
                                      : 0.2;
  settings.max_distance_outside_domain = study.guards().max_distance_outside_domain_m();
  settings.remove_particles_leaving_domain = study.guards().remove_particles_leaving_domain();
  settings.threads = threads_override > 0 ? threads_override : integrator.threads();
  settings.level_set_contact = LevelSetContactFromStudy(study);

  std::vector<WallEntry> walls;
  for (int w = 0; w < study.walls_size(); ++w) {
    const proto::Wall& spec = study.walls(w);
    WallEntry entry;
    entry.name = spec.name();
    entry.material = material_index[spec.material()];
    entry.rolling_friction = spec.rolling_friction();
    entry.remove_at_time = spec.remove_at_time_s();
    if (spec.has_plane()) {
      entry.geometry = Wall::Plane(ToEigen(spec.plane().point_m()), ToEigen(spec.plane().normal()));
    } else if (spec.has_plate()) {
      entry.geometry = Wall::Plate(ToEigen(spec.plate().center_m()), ToEigen(spec.plate().normal()),
                                   ToEigen(spec.plate().edge_direction()),
                                   spec.plate().half_length_m(), spec.plate().half_width_m(),
                                   spec.plate().two_sided());
    } else {
      entry.geometry = Wall::CylinderInside(ToEigen(spec.cylinder().axis_point_m()),
                                            ToEigen(spec.cylinder().axis()),
                                            spec.cylinder().radius_m());
    }
    if (spec.has_rotation()) {
      PrescribedRotationMotion motion;
      motion.center = ToEigen(spec.rotation().center_m());
      motion.axis = ToEigen(spec.rotation().axis()).normalized();
      motion.angular_speed = spec.rotation().angular_speed_deg_per_s() * kDegreesToRadians;
      // A motion that waits for a stage does not start until the runner starts it.
      motion.start_time = spec.rotation().start_stage().empty()
                              ? spec.rotation().start_time_s()
                              : std::numeric_limits<double>::infinity();
      entry.geometry.set_rotation(motion);
    }
    if (spec.has_translation()) {
      PrescribedTranslationMotion motion;
      motion.velocity = ToEigen(spec.translation().velocity_m_per_s());
      motion.start_time = spec.translation().start_stage().empty()
                              ? spec.translation().start_time_s()
                              : std::numeric_limits<double>::infinity();
      entry.geometry.set_translation(motion);
    }
    walls.push_back(entry);
  }

  BuiltSystem built;
  built.info.mean_diameter = mean_diameter;
  built.info.mean_mass = mean_mass;
  built.info.normal_stiffness = reference_pair.normal_stiffness;
  built.info.collision_time = collision_time;
  built.info.time_step = time_step;
  for (int32_t i = 0; i < particles.size(); ++i) {
    if (particles.is_free(i)) ++built.info.free_particles; else ++built.info.fixed_particles;
  }
  built.system = std::make_unique<DemSystem>(settings, std::move(particles), std::move(walls),
                                             std::move(pairs), std::move(shapes));
  if (!membranes.empty()) built.system->SetMembranes(std::move(membranes));
  return built;
}

}  // namespace granular
