#include "studies/appA_mesh_dependency/mesh_dependency.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "granular/boundary/wall.h"
#include "granular/common/constants.h"
#include "granular/common/status_macros.h"
#include "granular/contact/level_set_contact.h"
#include "granular/contact/pair_parameters.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"

namespace granular {
namespace {

constexpr int64_t kBottomId = 1;
constexpr int64_t kTopId = 2;

absl::Status Positive(double value, const std::string& field, const std::string& unit) {
  if (value > 0.0 && std::isfinite(value)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " must be > 0 ", unit, ", got ", value));
}

double DiskMass(const proto::MeshDependencyStudy& study) {
  return study.density_kg_per_m3() * kPi * study.disk_radius_m() * study.disk_radius_m() *
         study.thickness_m();
}

int MaxNodes(const proto::MeshDependencyStudy& study) {
  int nodes = 0;
  for (int n : study.surface_nodes()) nodes = std::max(nodes, n);
  return nodes;
}

// One Δt for every case, so DEM and LS runs differ only in the contact geometry.
double TimeStep(const proto::MeshDependencyStudy& study) {
  const double stiffness =
      MeshDependencyNormalStiffness(study) * std::max(1.0, MaxNodes(study) / 4.0);
  return kPi * std::sqrt(DiskMass(study) / stiffness) / study.steps_per_contact_time();
}

struct Setup {
  std::unique_ptr<DemSystem> system;
  const LevelSetShape* shape = nullptr;  // LS cases
};

absl::StatusOr<Setup> Build(const proto::MeshDependencyStudy& study,
                            const MeshDependencyCase& run_case, bool top_wall,
                            const Eigen::Vector3d& gravity) {
  const double radius = study.disk_radius_m();
  const double mass = DiskMass(study);
  const double k_n = MeshDependencyNormalStiffness(study);
  SystemSettings settings;
  settings.dimension = 2;
  settings.gravity = gravity;
  settings.box.min = Eigen::Vector3d(-3.0 * radius, -radius, -radius);
  settings.box.max = Eigen::Vector3d(3.0 * radius, 6.0 * radius, radius);
  settings.time_step = TimeStep(study);
  settings.neighbor_skin = 0.1 * radius;
  settings.scheme = IntegratorScheme::kCenteredDamped;
  settings.global_damping = study.global_damping_per_s();
  settings.threads = 1;
  if (run_case.rule == "sum") {
    settings.level_set_contact.options.rule = LevelSetContactRule::kSumOverNodes;
  } else if (run_case.rule == "area") {
    settings.level_set_contact.options.rule = LevelSetContactRule::kAreaWeighted;
    settings.level_set_contact.reference_area =
        2.0 * kPi * radius / study.area_reference_nodes();
  } else {
    settings.level_set_contact.options.rule = LevelSetContactRule::kMaxPenetration;
  }

  PairParameters params;
  params.normal_stiffness = k_n;
  params.tangential_stiffness = study.tangential_stiffness_ratio() * k_n;
  params.sliding_friction = study.sliding_friction();
  params.absolute_normal_damping = -1.0;  // from restitution
  params.restitution = study.restitution();
  PairTable pairs(1);
  pairs.Set(0, 0, params);

  std::vector<WallEntry> walls(1);
  walls[0].name = "bottom";
  walls[0].geometry = Wall::Plane(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
  if (top_wall) {
    WallEntry top;
    top.name = "top";
    top.geometry = Wall::Plane(Eigen::Vector3d(0.0, 4.0 * radius, 0.0), -Eigen::Vector3d::UnitY());
    PrescribedTranslationMotion motion;
    motion.velocity = Eigen::Vector3d(0.0, -study.wall_speed_m_per_s(), 0.0);
    top.geometry.set_translation(motion);
    walls.push_back(top);
  }

  // Stacked and touching at Δ = 0 (DEM exactly; LS up to the node offset R (1 − cos θ)).
  const Eigen::Vector3d bottom(0.0, radius, 0.0), top_x(0.0, 3.0 * radius, 0.0);
  Particles particles;
  Setup setup;
  ShapeTable table;
  if (run_case.rule == "dem") {
    constexpr double kDiskInertiaFactor = 0.5;
    particles.Add(kBottomId, bottom, radius, mass, kDiskInertiaFactor, 0, Particles::kFree);
    particles.Add(kTopId, top_x, radius, mass, kDiskInertiaFactor, 0, Particles::kFree);
  } else {
    LevelSetShapeOptions options;
    options.grid_spacing = study.grid_spacing_in_radii() * radius;
    options.num_surface_nodes = run_case.nodes;
    ASSIGN_OR_RETURN(ShapeSource source, Disk(radius));
    ASSIGN_OR_RETURN(LevelSetShape shape, BuildLevelSetShape(source, options));
    table = std::make_shared<const std::vector<LevelSetShape>>(
        std::vector<LevelSetShape>{std::move(shape)});
    // The DEM disk's mass and inertia, so only the contact geometry differs.
    const Eigen::Vector3d moments = Eigen::Vector3d::Constant(0.5 * mass * radius * radius);
    const double angle = study.node_angle_offset_rad();
    particles.AddLevelSetBody(kBottomId, bottom,
                              Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())),
                              0, (*table)[0].bounding_radius, mass, moments, 0, Particles::kFree);
    particles.AddLevelSetBody(
        kTopId, top_x,
        Eigen::Quaterniond(Eigen::AngleAxisd(-2.0 * angle, Eigen::Vector3d::UnitZ())), 0,
        (*table)[0].bounding_radius, mass, moments, 0, Particles::kFree);
  }
  setup.system = std::make_unique<DemSystem>(settings, std::move(particles), std::move(walls),
                                             std::move(pairs), table);
  setup.system->Initialize();
  if (table != nullptr) setup.shape = &(*setup.system->shapes())[0];
  return setup;
}

MeshDependencyState Measure(const Setup& setup, double radius, double wall_displacement) {
  MeshDependencyState state;
  state.wall_displacement = wall_displacement;
  const DemSystem& system = *setup.system;
  const Snapshot snapshot = system.MakeSnapshot(true);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  for (size_t c = 0; c < snapshot.contacts.size(); ++c) {
    if (snapshot.contacts.wall_indices[c] != -1) continue;
    const double sign = snapshot.contacts.first_ids[c] == kTopId ? 1.0 : -1.0;  // on the top disk
    force += sign * (snapshot.contacts.normal_forces[c] + snapshot.contacts.tangential_forces[c]);
  }
  state.force = force.norm();
  const Particles& p = system.particles();
  int bottom = 0, top = 1;
  if (p.id[0] != kBottomId) std::swap(bottom, top);
  state.centre_penetration = 2.0 * radius - (p.position[top] - p.position[bottom]).norm();
  if (setup.shape != nullptr) {
    Pose pose_top, pose_bottom;
    pose_top.position_W = p.position[top];
    pose_top.orientation_WB = p.orientation[top];
    pose_bottom.position_W = p.position[bottom];
    pose_bottom.orientation_WB = p.orientation[bottom];
    LevelSetContactOptions options;
    options.rule = LevelSetContactRule::kSumOverNodes;  // every penetrating node, both ways
    std::vector<LevelSetContactPoint> points;
    DetectLevelSetContact(*setup.shape, pose_top, *setup.shape, pose_bottom, options, &points);
    state.penetrating_nodes = static_cast<int>(points.size());
    for (const LevelSetContactPoint& point : points) {
      state.node_sum_penetration += point.overlap;
      state.max_node_penetration = std::max(state.max_node_penetration, point.overlap);
    }
  }
  return state;
}

std::string CsvRow(const MeshDependencyCase& run_case, double load,
                   const MeshDependencyState& s) {
  return absl::StrFormat("%s,%s,%d,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%d\n", run_case.label(),
                         run_case.rule, run_case.nodes, load, s.wall_displacement, s.force,
                         s.centre_penetration, s.node_sum_penetration, s.max_node_penetration,
                         s.penetrating_nodes);
}

constexpr char kCsvHeader[] =
    "case,rule,nodes,load_N,wall_displacement_m,force_N,centre_penetration_m,"
    "node_sum_penetration_m,max_node_penetration_m,penetrating_nodes\n";

}  // namespace

std::string MeshDependencyCase::label() const {
  return rule == "dem" ? "dem" : absl::StrCat(rule, "_n", nodes);
}

double MeshDependencyNormalStiffness(const proto::MeshDependencyStudy& study) {
  const double nu = study.poisson_ratio();
  const double e_star = study.youngs_modulus_pa() / (2.0 * (1.0 - nu * nu));
  return 0.25 * kPi * e_star * study.thickness_m();
}

absl::Status ValidateMeshDependency(const proto::MeshDependencyStudy& study) {
  RETURN_IF_ERROR(Positive(study.disk_radius_m(), "disk_radius_m", "m"));
  RETURN_IF_ERROR(Positive(study.thickness_m(), "thickness_m", "m"));
  RETURN_IF_ERROR(Positive(study.density_kg_per_m3(), "density_kg_per_m3", "kg/m³"));
  RETURN_IF_ERROR(Positive(study.youngs_modulus_pa(), "youngs_modulus_pa", "Pa"));
  if (!(study.poisson_ratio() >= 0.0 && study.poisson_ratio() < 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("poisson_ratio must be in [0, 1), got ", study.poisson_ratio()));
  }
  if (!(study.restitution() > 0.0 && study.restitution() <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("restitution must be in (0, 1], got ", study.restitution()));
  }
  for (int k = 0; k < study.surface_nodes_size(); ++k) {
    if (study.surface_nodes(k) < 3) {
      return absl::InvalidArgumentError(absl::StrCat("surface_nodes[", k, "] must be >= 3, got ",
                                                     study.surface_nodes(k)));
    }
  }
  if (study.area_reference_nodes() < 3) {
    return absl::InvalidArgumentError(absl::StrCat("area_reference_nodes must be >= 3, got ",
                                                   study.area_reference_nodes()));
  }
  RETURN_IF_ERROR(Positive(study.grid_spacing_in_radii(), "grid_spacing_in_radii", ""));
  RETURN_IF_ERROR(Positive(study.wall_speed_m_per_s(), "wall_speed_m_per_s", "m/s"));
  RETURN_IF_ERROR(
      Positive(study.final_wall_displacement_m(), "final_wall_displacement_m", "m"));
  if (!(study.probe_wall_displacement_m() > 0.0 &&
        study.probe_wall_displacement_m() <= study.final_wall_displacement_m())) {
    return absl::InvalidArgumentError(absl::StrCat(
        "probe_wall_displacement_m must be in (0, final_wall_displacement_m], got ",
        study.probe_wall_displacement_m()));
  }
  if (study.curve_samples() < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("curve_samples must be >= 1, got ", study.curve_samples()));
  }
  for (int k = 0; k < study.loads_n_size(); ++k) {
    RETURN_IF_ERROR(Positive(study.loads_n(k), absl::StrCat("loads_n[", k, "]"), "N"));
  }
  RETURN_IF_ERROR(Positive(study.settle_time_s(), "settle_time_s", "s"));
  RETURN_IF_ERROR(Positive(study.global_damping_per_s(), "global_damping_per_s", "1/s"));
  RETURN_IF_ERROR(Positive(study.steps_per_contact_time(), "steps_per_contact_time", ""));
  return absl::OkStatus();
}

absl::StatusOr<DisplacementRun> RunDisplacementControl(const proto::MeshDependencyStudy& study,
                                                       const MeshDependencyCase& run_case) {
  ASSIGN_OR_RETURN(Setup setup, Build(study, run_case, true, Eigen::Vector3d::Zero()));
  const double dt = setup.system->settings().time_step;
  const double v = study.wall_speed_m_per_s();
  const auto step_at = [&](double displacement) {
    return static_cast<int64_t>(std::llround(displacement / (v * dt)));
  };
  const int64_t probe_step = step_at(study.probe_wall_displacement_m());
  const int64_t final_step = step_at(study.final_wall_displacement_m());
  DisplacementRun run;
  int next_sample = 0;
  for (int64_t step = 0; step <= final_step; ++step) {
    if (step > 0) RETURN_IF_ERROR(setup.system->Step());
    const int64_t sample_step =
        step_at(study.final_wall_displacement_m() * next_sample / study.curve_samples());
    if (step == sample_step && next_sample <= study.curve_samples()) {
      run.curve.push_back(Measure(setup, study.disk_radius_m(), v * setup.system->time()));
      ++next_sample;
    }
    if (step == probe_step) {
      run.probe = Measure(setup, study.disk_radius_m(), v * setup.system->time());
    }
  }
  return run;
}

absl::StatusOr<MeshDependencyState> RunForceControl(const proto::MeshDependencyStudy& study,
                                                    const MeshDependencyCase& run_case,
                                                    double load) {
  const Eigen::Vector3d gravity(0.0, -load / DiskMass(study), 0.0);
  ASSIGN_OR_RETURN(Setup setup, Build(study, run_case, false, gravity));
  const int64_t steps = static_cast<int64_t>(
      std::ceil(study.settle_time_s() / setup.system->settings().time_step));
  for (int64_t step = 0; step < steps; ++step) RETURN_IF_ERROR(setup.system->Step());
  return Measure(setup, study.disk_radius_m(), 0.0);
}

absl::StatusOr<MeshDependencyResults> RunMeshDependencyStudy(
    const proto::MeshDependencyStudy& study, bool quiet) {
  RETURN_IF_ERROR(ValidateMeshDependency(study));
  std::vector<MeshDependencyCase> cases = {{"dem", 0}};
  for (const char* rule : {"sum", "max", "area"}) {
    for (int nodes : study.surface_nodes()) cases.push_back({rule, nodes});
  }
  const double k_n = MeshDependencyNormalStiffness(study);
  MeshDependencyResults results;
  results.scalars["normal_stiffness_N_per_m"] = k_n;
  std::string displacement_csv = kCsvHeader, force_csv = kCsvHeader;
  double dem_probe_force = 0.0;
  std::vector<double> dem_centre(study.loads_n_size(), 0.0);
  for (const MeshDependencyCase& run_case : cases) {
    ASSIGN_OR_RETURN(DisplacementRun run, RunDisplacementControl(study, run_case));
    for (const MeshDependencyState& row : run.curve) displacement_csv += CsvRow(run_case, 0.0, row);
    const std::string label = run_case.label();
    if (run_case.rule == "dem") {
      dem_probe_force = run.probe.force;
      // Three equal springs in series: F = k_n Δ / 3 (header).
      results.scalars["disp_dem_force_over_series_springs"] =
          run.probe.force / (k_n * run.probe.wall_displacement / 3.0);
    }
    results.scalars[absl::StrCat("disp_force_at_probe_N_", label)] = run.probe.force;
    results.scalars[absl::StrCat("disp_force_over_dem_", label)] =
        run.probe.force / dem_probe_force;
    if (run_case.rule != "dem") {
      results.scalars[absl::StrCat("disp_penetrating_nodes_", label)] =
          run.probe.penetrating_nodes;
    }
    if (!quiet) {
      std::fprintf(stderr, "  displacement %-9s Δ = %.4g mm: |F| = %.5g N (%.4f × DEM), P = %d\n",
                   label.c_str(), 1e3 * run.probe.wall_displacement, run.probe.force,
                   run.probe.force / dem_probe_force, run.probe.penetrating_nodes);
    }
    for (int k = 0; k < study.loads_n_size(); ++k) {
      const double load = study.loads_n(k);
      ASSIGN_OR_RETURN(MeshDependencyState state, RunForceControl(study, run_case, load));
      force_csv += CsvRow(run_case, load, state);
      if (run_case.rule == "dem") dem_centre[k] = state.centre_penetration;
      if (k + 1 != study.loads_n_size()) continue;
      // Observables at the largest load.
      results.scalars[absl::StrCat("force_force_over_load_", label)] = state.force / load;
      results.scalars[absl::StrCat("force_centre_penetration_over_dem_", label)] =
          state.centre_penetration / dem_centre[k];
      if (run_case.rule == "dem") {
        results.scalars["force_dem_centre_penetration_over_load_per_k"] =
            state.centre_penetration / (load / k_n);
      } else {
        // The rule's own penetration measure against F / k_n: Σ d_z (sum), d_max (max).
        results.scalars[absl::StrCat("force_node_sum_penetration_over_load_per_k_", label)] =
            state.node_sum_penetration / (load / k_n);
        results.scalars[absl::StrCat("force_max_node_penetration_over_load_per_k_", label)] =
            state.max_node_penetration / (load / k_n);
      }
      if (!quiet) {
        std::fprintf(stderr,
                     "  force        %-9s F0 = %.4g N: |F| = %.6g N, d_c = %.4g mm (%.4f × DEM), "
                     "Σd_z k/F = %.4f, d_max k/F = %.4f, P = %d\n",
                     label.c_str(), load, state.force, 1e3 * state.centre_penetration,
                     state.centre_penetration / dem_centre[k],
                     state.node_sum_penetration * k_n / load,
                     state.max_node_penetration * k_n / load, state.penetrating_nodes);
      }
    }
  }
  results.text_files["displacement_control.csv"] = displacement_csv;
  results.text_files["force_control.csv"] = force_csv;
  return results;
}

}  // namespace granular
