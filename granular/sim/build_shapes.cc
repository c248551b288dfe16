#include "granular/sim/build_shapes.h"

#include <cmath>
#include <memory>
#include <vector>

#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"
#include "granular/common/status_macros.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_library.h"
#include "granular/geometry/shape_sources.h"
#include "granular/sim/proto_vector.h"

namespace granular {
namespace {

absl::StatusOr<ShapeSource> SourceOf(const proto::Shape& shape) {
  switch (shape.source_case()) {
    case proto::Shape::kSphere:
      return Sphere(shape.sphere().radius_m());
    case proto::Shape::kDisk:
      return Disk(shape.disk().radius_m());
    case proto::Shape::kBox:
      return Box(ToEigen(shape.box().half_extents_m()));
    case proto::Shape::kRectangle:
      return Rectangle(Eigen::Vector2d(shape.rectangle().half_x_m(), shape.rectangle().half_y_m()));
    case proto::Shape::kSuperellipsoid:
      return Superellipsoid(ToEigen(shape.superellipsoid().half_extents_m()),
                            shape.superellipsoid().epsilon_e(), shape.superellipsoid().epsilon_n());
    case proto::Shape::kPolygon: {
      std::vector<Eigen::Vector2d> outline;
      for (int v = 0; v + 1 < shape.polygon().xy_m_size(); v += 2) {
        outline.emplace_back(shape.polygon().xy_m(v), shape.polygon().xy_m(v + 1));
      }
      return Polygon(outline);
    }
    case proto::Shape::kFrame: {
      FrameParameters parameters;
      parameters.edge_length = shape.frame().edge_length_m();
      parameters.bar_radius = shape.frame().bar_radius_m();
      return shape.frame().kind() == proto::FrameShape::OCTAHEDRAL ? OctahedralFrame(parameters)
                                                                    : CubicalFrame(parameters);
    }
    case proto::Shape::kLibrary: {
      const std::string& entry = shape.library().entry();
      if (entry == "yade_superellipsoid") return YadeSuperellipsoidSource();
      const std::string index_text = entry.substr(std::string("sand_grain_").size());
      const int index = index_text.empty() ? -1 : std::atoi(index_text.c_str());
      if (index < 0 || index >= kNumSandGrains) {
        return absl::InvalidArgumentError(
            absl::StrCat("library.entry '", entry, "' has no grain index in 0..10"));
      }
      ASSIGN_OR_RETURN(std::vector<ShapeSource> grains,
                       SandGrainSources(shape.library().seed(),
                                        shape.library().equivalent_diameter_m()));
      return grains[index];
    }
    case proto::Shape::SOURCE_NOT_SET:
      break;
  }
  return absl::InvalidArgumentError("no source set");
}

}  // namespace

absl::StatusOr<ShapeTable> BuildShapeTable(const proto::Study& study) {
  auto shapes = std::make_shared<std::vector<LevelSetShape>>();
  for (int k = 0; k < study.shapes_size(); ++k) {
    const proto::Shape& spec = study.shapes(k);
    const std::string path = absl::StrCat("shapes[", k, "] ('", spec.name(), "')");
    absl::StatusOr<ShapeSource> source = SourceOf(spec);
    if (!source.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", source.status().message()));
    }
    LevelSetShapeOptions options;
    if (spec.has_library() && spec.library().entry() == "yade_superellipsoid") {
      options = YadeSuperellipsoidOptions();
    }
    if (spec.grid_spacing_m() > 0.0) options.grid_spacing = spec.grid_spacing_m();
    if (spec.surface_nodes() > 0) options.num_surface_nodes = spec.surface_nodes();
    absl::StatusOr<LevelSetShape> shape = BuildLevelSetShape(*source, options);
    if (!shape.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(path, ": ", shape.status().message()));
    }
    shape->name = spec.name();
    shapes->push_back(*std::move(shape));
  }
  return ShapeTable(std::move(shapes));
}

std::map<std::string, int32_t> ShapeIndex(const proto::Study& study) {
  std::map<std::string, int32_t> index;
  for (int k = 0; k < study.shapes_size(); ++k) index[study.shapes(k).name()] = k;
  return index;
}

LevelSetContactSettings LevelSetContactFromStudy(const proto::Study& study) {
  LevelSetContactSettings settings;
  switch (study.level_set_contact().rule()) {
    case proto::LevelSetContact::SUM_OVER_NODES:
      settings.options.rule = LevelSetContactRule::kSumOverNodes;
      break;
    case proto::LevelSetContact::AREA_WEIGHTED:
      settings.options.rule = LevelSetContactRule::kAreaWeighted;
      break;
    default:
      settings.options.rule = LevelSetContactRule::kMaxPenetration;
  }
  settings.options.both_directions = !study.level_set_contact().one_direction();
  if (study.level_set_contact().disable_node_cache()) {
    settings.options.node_cache_margin_fraction = 0.0;
  } else if (study.level_set_contact().node_cache_margin_fraction() > 0.0) {
    settings.options.node_cache_margin_fraction =
        study.level_set_contact().node_cache_margin_fraction();
  }
  settings.reference_area = study.level_set_contact().reference_area_m2();
  return settings;
}

absl::Status AddLevelSetLattice(const proto::ParticleSource& source, const std::string& path,
                                int32_t shape_index, const LevelSetShape& shape,
                                int32_t material, double density, double thickness, Rng rng,
                                int64_t& next_id, Particles& particles) {
  const proto::LatticeFill& lattice = source.lattice();
  const double spacing = lattice.spacing_in_max_diameters() * source.sizes().max_diameter_m();
  if (spacing < 2.0 * shape.bounding_radius) {
    return absl::InvalidArgumentError(absl::StrCat(
        path, ".lattice: spacing spacing_in_max_diameters x sizes.max_diameter_m = ", spacing,
        " m must be >= 2 x the bounding radius of shape '", shape.name, "' = ",
        2.0 * shape.bounding_radius, " m"));
  }
  const int dimension = shape.dimension;
  const Eigen::Vector3d low = ToEigen(lattice.box_min_m());
  const Eigen::Vector3d high = ToEigen(lattice.box_max_m());
  int counts[3];
  for (int axis = 0; axis < 3; ++axis) {
    counts[axis] = static_cast<int>(std::floor((high[axis] - low[axis]) / spacing));
  }
  if (dimension == 2) counts[2] = 1;
  if (counts[0] < 1 || counts[1] < 1 || counts[2] < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ".lattice box holds no lattice site at spacing ", spacing, " m"));
  }
  const double scale = density * (dimension == 2 ? thickness : 1.0);
  const double mass = scale * shape.mass_properties.volume;
  const Eigen::Vector3d moments = scale * shape.mass_properties.principal_moments_per_density;
  const double play = 0.5 * (spacing - 2.0 * shape.bounding_radius) * lattice.jitter_fraction();
  int64_t placed = 0;
  for (int k = 0; k < counts[2]; ++k)
    for (int j = 0; j < counts[1]; ++j)
      for (int i = 0; i < counts[0]; ++i) {
        if (lattice.max_count() > 0 && placed >= lattice.max_count()) return absl::OkStatus();
        Eigen::Vector3d x = low + spacing * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        x.x() += rng.Uniform(-play, play);
        x.y() += rng.Uniform(-play, play);
        x.z() = dimension == 2 ? 0.0 : x.z() + rng.Uniform(-play, play);
        Eigen::Quaterniond q;
        if (dimension == 2) {
          q = Eigen::AngleAxisd(rng.Uniform(0.0, 2.0 * kPi), Eigen::Vector3d::UnitZ());
        } else {
          // Uniform on SO(3) (Shoemake's method).
          const double u1 = rng.Uniform(), u2 = rng.Uniform(0.0, 2.0 * kPi),
                       u3 = rng.Uniform(0.0, 2.0 * kPi);
          q = Eigen::Quaterniond(std::sqrt(u1) * std::cos(u3), std::sqrt(1.0 - u1) * std::sin(u2),
                                 std::sqrt(1.0 - u1) * std::cos(u2), std::sqrt(u1) * std::sin(u3));
        }
        particles.AddLevelSetBody(next_id++, x, q, shape_index, shape.bounding_radius, mass,
                                  moments, material, Particles::kFree);
        ++placed;
      }
  return absl::OkStatus();
}

}  // namespace granular
