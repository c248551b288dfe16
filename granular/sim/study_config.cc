#include "granular/sim/study_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/sim/proto_vector.h"

namespace granular {
namespace {

class CollectingErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!text_.empty()) text_ += "; ";
    absl::StrAppend(&text_, "line ", line + 1, ":", column + 1, ": ", message);
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    AddError(line, column, message);
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// Largest GluedLayer.coverage the deposition reaches (see ValidateParticles).
constexpr double kMaxGluedCoverage = 0.5;

absl::Status Range(bool ok, const std::string& field, const std::string& range, double value,
                   const std::string& unit = "") {
  if (ok) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " must be ", range,
                                                 unit.empty() ? "" : " ", unit, ", got ", value));
}

// The steady stop needs a tilt that exists (gravity not along the axis) and at least two
// time-series samples in each half of its window.
absl::Status ValidateSteadyStop(const proto::Study& study, int i) {
  const proto::SteadyStop& steady = study.stages(i).until_steady();
  const std::string path = absl::StrCat("stages[", i, "].until_steady");
  const double interval = study.output().time_series_interval_s();
  RETURN_IF_ERROR(Range(interval > 0.0, "output.time_series_interval_s",
                        absl::StrCat("> 0 when ", path, " is set"), interval, "s"));
  RETURN_IF_ERROR(Range(steady.window_s() >= 4.0 * interval &&
                            steady.window_s() <= study.stages(i).duration_s(),
                        path + ".window_s",
                        absl::StrCat("in [4 output.time_series_interval_s, stages[", i,
                                     "].duration_s] = [", 4.0 * interval, ", ",
                                     study.stages(i).duration_s(), "]"),
                        steady.window_s(), "s"));
  RETURN_IF_ERROR(Range(steady.max_tilt_change_deg() > 0.0, path + ".max_tilt_change_deg", "> 0",
                        steady.max_tilt_change_deg(), "deg"));
  RETURN_IF_ERROR(Range(steady.max_kinetic_energy_relative_change() > 0.0,
                        path + ".max_kinetic_energy_relative_change", "> 0",
                        steady.max_kinetic_energy_relative_change()));
  const double axis_norm = Norm(steady.axis());
  RETURN_IF_ERROR(Range(axis_norm > 0.0, path + ".axis", "non-zero (|axis| > 0)", axis_norm));
  const Eigen::Vector3d gravity = ToEigen(study.gravity_m_per_s2());
  const Eigen::Vector3d unit_axis = ToEigen(steady.axis()) / axis_norm;
  const double normal = (gravity - gravity.dot(unit_axis) * unit_axis).norm();
  return Range(normal > 1e-9 * std::max(gravity.norm(), 1.0), "gravity_m_per_s2",
               absl::StrCat("not parallel to ", path, ".axis (component normal to the axis > 0)"),
               normal, "m/s^2");
}

// An unset clip (radius 0) is allowed; a set one needs a positive radius and a non-zero axis.
absl::Status ValidateCylinderClip(const proto::CylinderClip& clip, const std::string& path) {
  if (clip.radius_m() == 0.0) return absl::OkStatus();
  RETURN_IF_ERROR(Range(clip.radius_m() > 0.0, path + ".radius_m", "> 0 m", clip.radius_m()));
  const double axis_norm = Norm(clip.axis());
  return Range(axis_norm > 0.0, path + ".axis", "non-zero (|axis| > 0)", axis_norm);
}

absl::Status ValidatePair(const proto::PairCoefficients& pair, const std::string& path) {
  RETURN_IF_ERROR(Range(pair.sliding_friction() >= 0.0 && std::isfinite(pair.sliding_friction()),
                        path + ".sliding_friction", ">= 0", pair.sliding_friction()));
  RETURN_IF_ERROR(Range(pair.rolling_friction() >= 0.0 && std::isfinite(pair.rolling_friction()),
                        path + ".rolling_friction", ">= 0", pair.rolling_friction()));
  RETURN_IF_ERROR(Range(pair.restitution() > 0.0 && pair.restitution() <= 1.0,
                        path + ".restitution", "in (0, 1]", pair.restitution()));
  return absl::OkStatus();
}

absl::Status ValidateSizes(const proto::SizeDistribution& sizes, const std::string& path) {
  RETURN_IF_ERROR(Range(sizes.mean_diameter_m() > 0.0, path + ".mean_diameter_m", "> 0",
                        sizes.mean_diameter_m(), "m"));
  RETURN_IF_ERROR(Range(sizes.standard_deviation_m() >= 0.0, path + ".standard_deviation_m",
                        ">= 0", sizes.standard_deviation_m(), "m"));
  RETURN_IF_ERROR(Range(sizes.min_diameter_m() > 0.0 &&
                            sizes.min_diameter_m() <= sizes.mean_diameter_m(),
                        path + ".min_diameter_m", "in (0, mean_diameter_m]",
                        sizes.min_diameter_m(), "m"));
  RETURN_IF_ERROR(Range(sizes.max_diameter_m() >= sizes.mean_diameter_m(),
                        path + ".max_diameter_m", ">= mean_diameter_m", sizes.max_diameter_m(),
                        "m"));
  return absl::OkStatus();
}

// A motion's start: a time >= 0, or a stage that exists with no start time competing with it.
absl::Status ValidateMotionStart(const proto::Study& study, double start_time_s,
                                 const std::string& stage_name, const std::string& path) {
  RETURN_IF_ERROR(Range(start_time_s >= 0.0, path + ".start_time_s", ">= 0", start_time_s, "s"));
  if (stage_name.empty()) return absl::OkStatus();
  std::vector<std::string> names;
  for (const proto::Stage& stage : study.stages()) {
    if (stage.name() == stage_name) {
      if (start_time_s != 0.0) {
        return absl::InvalidArgumentError(absl::StrCat(
            path, ".start_time_s = ", start_time_s, " s with ", path, ".start_stage = '",
            stage_name, "': give one (start_time_s must stay 0 when start_stage is set)"));
      }
      return absl::OkStatus();
    }
    names.push_back(absl::StrCat("'", stage.name(), "'"));
  }
  return absl::InvalidArgumentError(absl::StrCat(path, ".start_stage = '", stage_name,
                                                 "' names no stage; allowed: ",
                                                 names.empty() ? "none (no stages)" :
                                                 absl::StrJoin(names, ", ")));
}

}  // namespace

namespace {

// Level-set shapes (proto/shapes.proto): names, sources, dimensions, grid and nodes.
absl::Status ValidateShapes(const proto::Study& study) {
  std::set<std::string> names;
  for (int k = 0; k < study.shapes_size(); ++k) {
    const proto::Shape& shape = study.shapes(k);
    const std::string path = absl::StrCat("shapes[", k, "]");
    if (shape.name().empty()) return absl::InvalidArgumentError(path + ".name must be set, got ''");
    if (!names.insert(shape.name()).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ".name '", shape.name(), "' is used by an earlier shape"));
    }
    int dimension = 3;
    switch (shape.source_case()) {
      case proto::Shape::kSphere:
        RETURN_IF_ERROR(Range(shape.sphere().radius_m() > 0.0, path + ".sphere.radius_m", "> 0",
                              shape.sphere().radius_m(), "m"));
        break;
      case proto::Shape::kDisk:
        dimension = 2;
        RETURN_IF_ERROR(Range(shape.disk().radius_m() > 0.0, path + ".disk.radius_m", "> 0",
                              shape.disk().radius_m(), "m"));
        break;
      case proto::Shape::kBox: {
        const proto::Vector3& half = shape.box().half_extents_m();
        RETURN_IF_ERROR(Range(std::min({half.x(), half.y(), half.z()}) > 0.0,
                              path + ".box.half_extents_m", "> 0 in every component",
                              std::min({half.x(), half.y(), half.z()}), "m"));
        break;
      }
      case proto::Shape::kRectangle:
        dimension = 2;
        RETURN_IF_ERROR(Range(std::min(shape.rectangle().half_x_m(), shape.rectangle().half_y_m()) >
                                  0.0,
                              path + ".rectangle.half_x_m/half_y_m", "> 0",
                              std::min(shape.rectangle().half_x_m(), shape.rectangle().half_y_m()),
                              "m"));
        break;
      case proto::Shape::kSuperellipsoid: {
        const proto::SuperellipsoidShape& se = shape.superellipsoid();
        const proto::Vector3& half = se.half_extents_m();
        RETURN_IF_ERROR(Range(std::min({half.x(), half.y(), half.z()}) > 0.0,
                              path + ".superellipsoid.half_extents_m", "> 0 in every component",
                              std::min({half.x(), half.y(), half.z()}), "m"));
        RETURN_IF_ERROR(Range(se.epsilon_e() >= 0.1 && se.epsilon_e() <= 1.0,
                              path + ".superellipsoid.epsilon_e", "in [0.1, 1]", se.epsilon_e()));
        RETURN_IF_ERROR(Range(se.epsilon_n() >= 0.1 && se.epsilon_n() <= 1.0,
                              path + ".superellipsoid.epsilon_n", "in [0.1, 1]", se.epsilon_n()));
        break;
      }
      case proto::Shape::kPolygon:
        dimension = 2;
        if (shape.polygon().xy_m_size() < 6 || shape.polygon().xy_m_size() % 2 != 0) {
          return absl::InvalidArgumentError(absl::StrCat(
              path, ".polygon.xy_m must hold x, y pairs of >= 3 vertices, got ",
              shape.polygon().xy_m_size(), " values"));
        }
        break;
      case proto::Shape::kFrame:
        if (shape.frame().kind() == proto::FrameShape::KIND_UNSET) {
          return absl::InvalidArgumentError(path + ".frame.kind must be OCTAHEDRAL or CUBICAL");
        }
        RETURN_IF_ERROR(Range(shape.frame().edge_length_m() > 0.0, path + ".frame.edge_length_m",
                              "> 0", shape.frame().edge_length_m(), "m"));
        RETURN_IF_ERROR(Range(shape.frame().bar_radius_m() > 0.0, path + ".frame.bar_radius_m",
                              "> 0", shape.frame().bar_radius_m(), "m"));
        break;
      case proto::Shape::kLibrary: {
        const std::string& entry = shape.library().entry();
        if (entry.rfind("sand_grain_", 0) == 0) {
          dimension = 2;
          RETURN_IF_ERROR(Range(shape.library().equivalent_diameter_m() > 0.0,
                                path + ".library.equivalent_diameter_m", "> 0",
                                shape.library().equivalent_diameter_m(), "m"));
        } else if (entry != "yade_superellipsoid") {
          return absl::InvalidArgumentError(absl::StrCat(
              path, ".library.entry must be 'yade_superellipsoid' or 'sand_grain_<0..10>', got '",
              entry, "'"));
        }
        break;
      }
      case proto::Shape::SOURCE_NOT_SET:
        return absl::InvalidArgumentError(path + " must set a source (sphere, disk, box, "
                                          "rectangle, superellipsoid, polygon, frame, library)");
    }
    if (dimension != study.dimension()) {
      return absl::InvalidArgumentError(absl::StrCat(path, " is a ", dimension,
                                                     "D shape in a ", study.dimension(),
                                                     "D study"));
    }
    const bool library_defaults =
        shape.has_library() && shape.library().entry() == "yade_superellipsoid";
    if (!library_defaults || shape.grid_spacing_m() != 0.0) {
      RETURN_IF_ERROR(Range(shape.grid_spacing_m() > 0.0, path + ".grid_spacing_m", "> 0",
                            shape.grid_spacing_m(), "m"));
    }
    const int min_nodes = dimension == 2 ? 3 : 4;
    if (!library_defaults || shape.surface_nodes() != 0) {
      RETURN_IF_ERROR(Range(shape.surface_nodes() >= min_nodes, path + ".surface_nodes",
                            absl::StrCat(">= ", min_nodes), shape.surface_nodes()));
    }
  }
  const proto::LevelSetContact& contact = study.level_set_contact();
  if (contact.rule() == proto::LevelSetContact::AREA_WEIGHTED) {
    RETURN_IF_ERROR(Range(contact.reference_area_m2() > 0.0,
                          "level_set_contact.reference_area_m2", "> 0 for AREA_WEIGHTED",
                          contact.reference_area_m2(), "m^2"));
  }
  RETURN_IF_ERROR(Range(contact.node_cache_margin_fraction() >= 0.0 &&
                            contact.node_cache_margin_fraction() <= 1.0,
                        "level_set_contact.node_cache_margin_fraction", "[0, 1] (0: default 0.05)",
                        contact.node_cache_margin_fraction()));
  return absl::OkStatus();
}

// A source naming a shape needs that shape and a lattice placement.
absl::Status ValidateSourceShape(const proto::Study& study, const proto::ParticleSource& source,
                                 const std::string& path) {
  if (source.shape().empty()) return absl::OkStatus();
  bool known = false;
  for (const proto::Shape& shape : study.shapes()) known = known || shape.name() == source.shape();
  if (!known) {
    return absl::InvalidArgumentError(absl::StrCat(path, ".shape names unknown shape '",
                                                   source.shape(), "' (see shapes[].name)"));
  }
  if (!source.has_lattice()) {
    return absl::UnimplementedError(absl::StrCat(
        path, ".shape = '", source.shape(),
        "': level-set particles can only be placed by a lattice source so far"));
  }
  return absl::OkStatus();
}

// Membranes (proto/boundary.proto): geometry, bonds, pressure schedule, and a box that lies
// inside the domain (a membrane must not cross a periodic boundary, dem_system.h).
absl::Status ValidateMembranes(const proto::Study& study,
                               const std::set<std::string>& material_names) {
  std::set<std::string> names;
  for (int i = 0; i < study.membranes_size(); ++i) {
    const proto::Membrane& membrane = study.membranes(i);
    const std::string path = absl::StrCat("membranes[", i, "]");
    if (study.dimension() != 3) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, " needs dimension 3 (membranes are surfaces of spheres), got dimension ",
          study.dimension()));
    }
    if (membrane.name().empty() || !names.insert(membrane.name()).second) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ".name must be a unique non-empty name, got '", membrane.name(), "'"));
    }
    if (!material_names.count(membrane.material())) {
      return absl::InvalidArgumentError(absl::StrCat(path, ".material names unknown material '",
                                                     membrane.material(), "'"));
    }
    if (!membrane.has_box()) {
      return absl::InvalidArgumentError(path + " must set box, got no geometry");
    }
    const proto::BoxMembrane& box = membrane.box();
    const proto::Vector3& size = box.inner_size_m();
    RETURN_IF_ERROR(Range(std::min({size.x(), size.y(), size.z()}) > 0.0,
                          path + ".box.inner_size_m", "> 0 in every component",
                          std::min({size.x(), size.y(), size.z()}), "m"));
    RETURN_IF_ERROR(Range(box.sphere_diameter_m() > 0.0, path + ".box.sphere_diameter_m", "> 0",
                          box.sphere_diameter_m(), "m"));
    RETURN_IF_ERROR(Range(box.max_spacing_in_diameters() >= 1.0,
                          path + ".box.max_spacing_in_diameters",
                          ">= 1 (bonded neighbours must not overlap at rest)",
                          box.max_spacing_in_diameters()));
    const double center[3] = {box.center_m().x(), box.center_m().y(), box.center_m().z()};
    const double half[3] = {0.5 * size.x() + box.sphere_diameter_m(),
                            0.5 * size.y() + box.sphere_diameter_m(),
                            0.5 * size.z() + box.sphere_diameter_m()};
    const double low[3] = {study.domain().min_m().x(), study.domain().min_m().y(),
                           study.domain().min_m().z()};
    const double high[3] = {study.domain().max_m().x(), study.domain().max_m().y(),
                            study.domain().max_m().z()};
    for (int axis = 0; axis < 3; ++axis) {
      const char* name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
      RETURN_IF_ERROR(Range(center[axis] - half[axis] >= low[axis] &&
                                center[axis] + half[axis] <= high[axis],
                            absl::StrCat(path, ".box.center_m.", name),
                            absl::StrCat("such that the membrane's spheres [centre ± (inner/2 + d)]"
                                         " lie in the domain [", low[axis], ", ", high[axis], "]"),
                            center[axis], "m"));
    }
    RETURN_IF_ERROR(Range(membrane.bond_normal_stiffness_n_per_m() > 0.0,
                          path + ".bond_normal_stiffness_n_per_m", "> 0",
                          membrane.bond_normal_stiffness_n_per_m(), "N/m"));
    RETURN_IF_ERROR(Range(membrane.bond_shear_to_normal_stiffness_ratio() >= 0.0,
                          path + ".bond_shear_to_normal_stiffness_ratio", ">= 0",
                          membrane.bond_shear_to_normal_stiffness_ratio()));
    RETURN_IF_ERROR(Range(membrane.bond_normal_damping_kg_per_s() >= 0.0,
                          path + ".bond_normal_damping_kg_per_s", ">= 0",
                          membrane.bond_normal_damping_kg_per_s(), "kg/s"));
    RETURN_IF_ERROR(Range(membrane.bond_shear_damping_kg_per_s() >= 0.0,
                          path + ".bond_shear_damping_kg_per_s", ">= 0",
                          membrane.bond_shear_damping_kg_per_s(), "kg/s"));
    const proto::PressureRamp& pressure = membrane.pressure();
    for (auto [field, value] : {std::pair{"start_pressure_pa", pressure.start_pressure_pa()},
                                std::pair{"end_pressure_pa", pressure.end_pressure_pa()}}) {
      RETURN_IF_ERROR(Range(value >= 0.0 && std::isfinite(value),
                            absl::StrCat(path, ".pressure.", field),
                            ">= 0 and finite (> 0 compresses the contents)", value, "Pa"));
    }
    RETURN_IF_ERROR(Range(pressure.ramp_start_time_s() >= 0.0,
                          path + ".pressure.ramp_start_time_s", ">= 0",
                          pressure.ramp_start_time_s(), "s"));
    RETURN_IF_ERROR(Range(pressure.ramp_duration_s() >= 0.0, path + ".pressure.ramp_duration_s",
                          ">= 0 (0 = a step)", pressure.ramp_duration_s(), "s"));
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<proto::Study> ParseStudy(const std::string& text, const std::string& source_name) {
  proto::Study study;
  google::protobuf::TextFormat::Parser parser;
  CollectingErrors errors;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, &study)) {
    return absl::InvalidArgumentError(absl::StrCat(source_name, ": ", errors.text()));
  }
  return study;
}

absl::StatusOr<std::string> ReadStudyText(const std::string& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot open study config '", path, "'"));
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

absl::StatusOr<proto::Study> LoadStudy(const std::string& path) {
  ASSIGN_OR_RETURN(const std::string text, ReadStudyText(path));
  return ParseStudy(text, path);
}

absl::Status ValidateStudy(const proto::Study& study) {
  if (!study.has_seed()) {
    return absl::InvalidArgumentError(
        "seed is required (any integer in [0, 2^64)), got: not set");
  }
  if (study.name().empty()) return absl::InvalidArgumentError("name must be set, got ''");
  RETURN_IF_ERROR(Range(study.dimension() == 2 || study.dimension() == 3, "dimension",
                        "2 or 3", study.dimension()));
  const proto::Domain& domain = study.domain();
  for (auto [axis, low, high] : {std::tuple{"x", domain.min_m().x(), domain.max_m().x()},
                                 std::tuple{"y", domain.min_m().y(), domain.max_m().y()},
                                 std::tuple{"z", domain.min_m().z(), domain.max_m().z()}}) {
    RETURN_IF_ERROR(Range(high > low, absl::StrCat("domain.max_m.", axis),
                          absl::StrCat("> domain.min_m.", axis, " = ", low), high, "m"));
  }

  if (study.materials_size() == 0) {
    return absl::InvalidArgumentError("materials must list at least one material, got none");
  }
  std::set<std::string> material_names;
  for (int i = 0; i < study.materials_size(); ++i) {
    const proto::Material& material = study.materials(i);
    const std::string path = absl::StrCat("materials[", i, "]");
    if (material.name().empty() || !material_names.insert(material.name()).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ".name must be a unique non-empty name, got '", material.name(), "'"));
    }
    RETURN_IF_ERROR(Range(material.density_kg_per_m3() > 0.0, path + ".density_kg_per_m3", "> 0",
                          material.density_kg_per_m3(), "kg/m^3"));
    RETURN_IF_ERROR(Range(material.youngs_modulus_pa() >= 0.0, path + ".youngs_modulus_pa",
                          ">= 0 (0 = not given)", material.youngs_modulus_pa(), "Pa"));
    RETURN_IF_ERROR(Range(material.poisson_ratio() > -1.0 && material.poisson_ratio() <= 0.5,
                          path + ".poisson_ratio", "in (-1, 0.5]", material.poisson_ratio()));
  }
  auto known_material = [&](const std::string& name, const std::string& path) -> absl::Status {
    if (material_names.count(name)) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrCat(path, " names unknown material '", name, "'"));
  };

  const proto::ContactLaw& contact = study.contact();
  switch (contact.law_case()) {
    case proto::ContactLaw::kHooke: {
      const proto::HookeContact& hooke = contact.hooke();
      if (hooke.normal_stiffness_case() == proto::HookeContact::kNormalStiffnessNPerM) {
        RETURN_IF_ERROR(Range(hooke.normal_stiffness_n_per_m() > 0.0,
                              "contact.hooke.normal_stiffness_n_per_m", "> 0",
                              hooke.normal_stiffness_n_per_m(), "N/m"));
      } else if (hooke.normal_stiffness_case() ==
                 proto::HookeContact::kNormalStiffnessInMeanWeightPerDiameter) {
        RETURN_IF_ERROR(Range(hooke.normal_stiffness_in_mean_weight_per_diameter() > 0.0,
                              "contact.hooke.normal_stiffness_in_mean_weight_per_diameter", "> 0",
                              hooke.normal_stiffness_in_mean_weight_per_diameter()));
      } else {
        return absl::InvalidArgumentError(
            "contact.hooke needs normal_stiffness_n_per_m or "
            "normal_stiffness_in_mean_weight_per_diameter, got neither");
      }
      RETURN_IF_ERROR(Range(hooke.tangential_to_normal_stiffness_ratio() >= 0.0,
                            "contact.hooke.tangential_to_normal_stiffness_ratio", ">= 0",
                            hooke.tangential_to_normal_stiffness_ratio()));
      if (hooke.normal_damping_case() == proto::HookeContact::kAbsoluteNormalDampingKgPerS) {
        RETURN_IF_ERROR(Range(hooke.absolute_normal_damping_kg_per_s() >= 0.0,
                              "contact.hooke.absolute_normal_damping_kg_per_s", ">= 0",
                              hooke.absolute_normal_damping_kg_per_s(), "kg/s"));
      }
      RETURN_IF_ERROR(Range(hooke.tangential_damping_kg_per_s() >= 0.0,
                            "contact.hooke.tangential_damping_kg_per_s", ">= 0",
                            hooke.tangential_damping_kg_per_s(), "kg/s"));
      break;
    }
    case proto::ContactLaw::kCylinder2D: {
      const proto::CylinderContact2D& law = contact.cylinder_2d();
      RETURN_IF_ERROR(Range(law.cylinder_length_m() > 0.0, "contact.cylinder_2d.cylinder_length_m",
                            "> 0", law.cylinder_length_m(), "m"));
      RETURN_IF_ERROR(Range(law.tangential_to_normal_stiffness_ratio() >= 0.0,
                            "contact.cylinder_2d.tangential_to_normal_stiffness_ratio", ">= 0",
                            law.tangential_to_normal_stiffness_ratio()));
      for (int i = 0; i < study.materials_size(); ++i) {
        RETURN_IF_ERROR(Range(study.materials(i).youngs_modulus_pa() > 0.0,
                              absl::StrCat("materials[", i, "].youngs_modulus_pa"),
                              "> 0 for contact.cylinder_2d", study.materials(i).youngs_modulus_pa(),
                              "Pa"));
      }
      if (study.dimension() != 2) {
        return absl::InvalidArgumentError(absl::StrCat(
            "contact.cylinder_2d needs dimension 2, got dimension ", study.dimension()));
      }
      break;
    }
    case proto::ContactLaw::LAW_NOT_SET:
      return absl::InvalidArgumentError("contact must set hooke or cylinder_2d, got neither");
  }
  RETURN_IF_ERROR(Range(contact.rolling().rolling_damping_ratio() >= 0.0,
                        "contact.rolling.rolling_damping_ratio", ">= 0",
                        contact.rolling().rolling_damping_ratio()));
  RETURN_IF_ERROR(ValidatePair(contact.default_pair(), "contact.default_pair"));
  // A pair listed twice would leave two readers of the config free to disagree on which listing
  // counts (an edit through one listing that the engine never sees), so a pair is listed once.
  std::map<std::pair<std::string, std::string>, int> listed_pairs;
  for (int i = 0; i < contact.pairs_size(); ++i) {
    const std::string path = absl::StrCat("contact.pairs[", i, "]");
    const proto::MaterialPair& pair = contact.pairs(i);
    RETURN_IF_ERROR(known_material(pair.first(), path + ".first"));
    RETURN_IF_ERROR(known_material(pair.second(), path + ".second"));
    RETURN_IF_ERROR(ValidatePair(pair.coefficients(), path + ".coefficients"));
    const auto [it, first_listing] =
        listed_pairs.emplace(std::minmax(pair.first(), pair.second()), i);
    if (!first_listing) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, " lists the pair (\"", pair.first(), "\", \"", pair.second(),
          "\") again, already contact.pairs[", it->second,
          "]; each material pair may be listed once, in either order"));
    }
  }

  std::set<std::string> wall_names;
  for (int i = 0; i < study.walls_size(); ++i) {
    const proto::Wall& wall = study.walls(i);
    const std::string path = absl::StrCat("walls[", i, "]");
    if (wall.name().empty() || !wall_names.insert(wall.name()).second) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ".name must be a unique non-empty name, got '", wall.name(), "'"));
    }
    RETURN_IF_ERROR(known_material(wall.material(), path + ".material"));
    switch (wall.geometry_case()) {
      case proto::Wall::kPlane:
        RETURN_IF_ERROR(Range(Norm(wall.plane().normal()) > 0.0, path + ".plane.normal",
                              "a non-zero vector, |n| > 0", Norm(wall.plane().normal())));
        break;
      case proto::Wall::kPlate:
        RETURN_IF_ERROR(Range(Norm(wall.plate().normal()) > 0.0, path + ".plate.normal",
                              "a non-zero vector, |n| > 0", Norm(wall.plate().normal())));
        RETURN_IF_ERROR(Range(wall.plate().half_length_m() > 0.0, path + ".plate.half_length_m",
                              "> 0", wall.plate().half_length_m(), "m"));
        RETURN_IF_ERROR(Range(wall.plate().half_width_m() > 0.0, path + ".plate.half_width_m",
                              "> 0", wall.plate().half_width_m(), "m"));
        for (int j = 0; wall.plate().two_sided() && j < study.particles_size(); ++j) {
          if (study.particles(j).shape().empty()) continue;
          return absl::InvalidArgumentError(absl::StrCat(
              path, ".plate.two_sided needs spheres or disks, got particles[", j, "].shape = '",
              study.particles(j).shape(),
              "' (a level-set body cannot penetrate a sheet of no thickness)"));
        }
        break;
      case proto::Wall::kCylinder:
        RETURN_IF_ERROR(Range(wall.cylinder().radius_m() > 0.0, path + ".cylinder.radius_m", "> 0",
                              wall.cylinder().radius_m(), "m"));
        RETURN_IF_ERROR(Range(Norm(wall.cylinder().axis()) > 0.0, path + ".cylinder.axis",
                              "a non-zero vector, |a| > 0", Norm(wall.cylinder().axis())));
        break;
      case proto::Wall::GEOMETRY_NOT_SET:
        return absl::InvalidArgumentError(
            absl::StrCat(path, " must set plane, plate or cylinder, got none"));
    }
    if (wall.has_rotation()) {
      RETURN_IF_ERROR(Range(Norm(wall.rotation().axis()) > 0.0, path + ".rotation.axis",
                            "a non-zero vector, |a| > 0", Norm(wall.rotation().axis())));
      RETURN_IF_ERROR(ValidateMotionStart(study, wall.rotation().start_time_s(),
                                          wall.rotation().start_stage(), path + ".rotation"));
    }
    if (wall.has_translation()) {
      RETURN_IF_ERROR(ValidateMotionStart(study, wall.translation().start_time_s(),
                                          wall.translation().start_stage(),
                                          path + ".translation"));
    }
    RETURN_IF_ERROR(Range(wall.remove_at_time_s() >= 0.0, path + ".remove_at_time_s",
                          ">= 0 (0 = never)", wall.remove_at_time_s(), "s"));
  }

  int free_sources = 0;
  for (int i = 0; i < study.particles_size(); ++i) {
    const proto::ParticleSource& source = study.particles(i);
    const std::string path = absl::StrCat("particles[", i, "]");
    RETURN_IF_ERROR(known_material(source.material(), path + ".material"));
    if (source.placement_case() != proto::ParticleSource::kDataFile) {
      RETURN_IF_ERROR(ValidateSizes(source.sizes(), path + ".sizes"));
    }
    switch (source.placement_case()) {
      case proto::ParticleSource::kLattice: {
        ++free_sources;
        const proto::LatticeFill& lattice = source.lattice();
        RETURN_IF_ERROR(Range(lattice.spacing_in_max_diameters() >= 1.0,
                              path + ".lattice.spacing_in_max_diameters", ">= 1",
                              lattice.spacing_in_max_diameters()));
        RETURN_IF_ERROR(Range(lattice.jitter_fraction() >= 0.0 && lattice.jitter_fraction() <= 1.0,
                              path + ".lattice.jitter_fraction", "in [0, 1]",
                              lattice.jitter_fraction()));
        RETURN_IF_ERROR(Range(lattice.max_count() >= 0, path + ".lattice.max_count", ">= 0",
                              lattice.max_count()));
        RETURN_IF_ERROR(ValidateCylinderClip(lattice.inside_cylinder(),
                                             path + ".lattice.inside_cylinder"));
        break;
      }
      case proto::ParticleSource::kDataFile:
        ++free_sources;
        if (source.data_file().path().empty()) {
          return absl::InvalidArgumentError(path + ".data_file.path must be set, got ''");
        }
        break;
      case proto::ParticleSource::kGluedLayer:
        if (!wall_names.count(source.glued_layer().wall())) {
          return absl::InvalidArgumentError(absl::StrCat(
              path, ".glued_layer.wall names unknown wall '", source.glued_layer().wall(), "'"));
        }
        // Random sequential deposition jams near 0.55 and, within the build's attempt bound,
        // stops at ~0.51 (placed 5,137 of 6,036 beads asked for at 0.6): beyond 0.5 a config
        // would silently get less than it asks for.
        RETURN_IF_ERROR(Range(source.glued_layer().coverage() > 0.0 &&
                                  source.glued_layer().coverage() <= kMaxGluedCoverage,
                              path + ".glued_layer.coverage",
                              absl::StrCat("in (0, ", kMaxGluedCoverage,
                                           "] (random sequential deposition jams beyond)"),
                              source.glued_layer().coverage()));
        RETURN_IF_ERROR(ValidateCylinderClip(source.glued_layer().inside_cylinder(),
                                             path + ".glued_layer.inside_cylinder"));
        break;
      case proto::ParticleSource::PLACEMENT_NOT_SET:
        return absl::InvalidArgumentError(
            absl::StrCat(path, " must set lattice, data_file or glued_layer, got none"));
    }
    RETURN_IF_ERROR(ValidateSourceShape(study, source, path));
  }
  if (free_sources == 0) {
    return absl::InvalidArgumentError("particles must include a lattice or data_file source");
  }

  const proto::Integrator& integrator = study.integrator();
  switch (integrator.time_step_case()) {
    case proto::Integrator::kTimeStepS:
      RETURN_IF_ERROR(Range(integrator.time_step_s() > 0.0, "integrator.time_step_s", "> 0",
                            integrator.time_step_s(), "s"));
      break;
    case proto::Integrator::kTimeStepFractionOfCollisionTime:
      RETURN_IF_ERROR(Range(integrator.time_step_fraction_of_collision_time() > 0.0 &&
                                integrator.time_step_fraction_of_collision_time() <= 0.2,
                            "integrator.time_step_fraction_of_collision_time",
                            "in (0, 0.2] (stability and accuracy bound)",
                            integrator.time_step_fraction_of_collision_time()));
      break;
    case proto::Integrator::TIME_STEP_NOT_SET:
      return absl::InvalidArgumentError(
          "integrator needs time_step_s or time_step_fraction_of_collision_time, got neither");
  }
  RETURN_IF_ERROR(Range(integrator.global_damping_per_s() >= 0.0, "integrator.global_damping_per_s",
                        ">= 0", integrator.global_damping_per_s(), "1/s"));
  RETURN_IF_ERROR(Range(integrator.neighbor_skin_m() >= 0.0, "integrator.neighbor_skin_m", ">= 0",
                        integrator.neighbor_skin_m(), "m"));
  RETURN_IF_ERROR(Range(integrator.threads() >= 0 && integrator.threads() <= 256,
                        "integrator.threads", "in [0, 256]", integrator.threads()));

  if (study.stages_size() == 0) {
    return absl::InvalidArgumentError("stages must list at least one stage, got none");
  }
  for (int i = 0; i < study.stages_size(); ++i) {
    RETURN_IF_ERROR(Range(study.stages(i).duration_s() > 0.0,
                          absl::StrCat("stages[", i, "].duration_s"), "> 0",
                          study.stages(i).duration_s(), "s"));
    RETURN_IF_ERROR(Range(study.stages(i).minimum_duration_s() >= 0.0 &&
                              study.stages(i).minimum_duration_s() <= study.stages(i).duration_s(),
                          absl::StrCat("stages[", i, "].minimum_duration_s"),
                          "in [0, duration_s]", study.stages(i).minimum_duration_s(), "s"));
    RETURN_IF_ERROR(Range(study.stages(i).stop_below_kinetic_energy_per_particle_j() >= 0.0,
                          absl::StrCat("stages[", i, "].stop_below_kinetic_energy_per_particle_j"),
                          ">= 0", study.stages(i).stop_below_kinetic_energy_per_particle_j(), "J"));
    if (study.stages(i).has_until_steady()) {
      RETURN_IF_ERROR(ValidateSteadyStop(study, i));
    }
  }
  if (!study.output().frames_start_stage().empty()) {
    bool found = false;
    for (const proto::Stage& stage : study.stages()) {
      found |= stage.name() == study.output().frames_start_stage();
    }
    if (!found) {
      return absl::InvalidArgumentError(
          absl::StrCat("output.frames_start_stage = '", study.output().frames_start_stage(),
                       "' names no stage (stages[].name)"));
    }
  }
  if (study.output().path().empty()) {
    return absl::InvalidArgumentError("output.path must be set, got ''");
  }
  RETURN_IF_ERROR(Range(study.output().frame_interval_s() >= 0.0, "output.frame_interval_s",
                        ">= 0", study.output().frame_interval_s(), "s"));
  RETURN_IF_ERROR(Range(study.output().frames_start_time_s() >= 0.0,
                        "output.frames_start_time_s", ">= 0", study.output().frames_start_time_s(),
                        "s"));
  RETURN_IF_ERROR(Range(study.output().checkpoint_interval_steps() >= 0,
                        "output.checkpoint_interval_steps", ">= 0",
                        study.output().checkpoint_interval_steps()));
  RETURN_IF_ERROR(Range(study.guards().max_overlap_fraction_of_radius() >= 0.0 &&
                            study.guards().max_overlap_fraction_of_radius() <= 1.0,
                        "guards.max_overlap_fraction_of_radius", "in [0, 1] (0 = default 0.2)",
                        study.guards().max_overlap_fraction_of_radius()));
  RETURN_IF_ERROR(ValidateMembranes(study, material_names));
  return ValidateShapes(study);
}

}  // namespace granular
