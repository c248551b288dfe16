#include "studies/ch3_rotating_drum/drum_observables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "analysis/coarse_grain/coarse_grain.h"
#include "analysis/fit/model_fits.h"
#include "analysis/layers/layers.h"
#include "analysis/region/region.h"
#include "analysis/repose/drum_surface.h"
#include "analysis/table/table.h"
#include "granular/common/constants.h"
#include "granular/common/status_macros.h"
#include "granular/sim/proto_vector.h"
#include "granular/sim/stationary_walls.h"

namespace granular {
namespace {

using analysis::BoxFields;
using analysis::DepthProfile;
using analysis::WidthAverage;

absl::StatusOr<double> Parameter(const proto::Study& study, const std::string& key) {
  const auto it = study.analysis_parameters().find(key);
  if (it == study.analysis_parameters().end()) {
    return absl::InvalidArgumentError(
        absl::StrCat("analysis_parameters[\"", key, "\"] is required by the drum analysis"));
  }
  return it->second;
}

double Mean(const std::vector<double>& v, size_t begin, size_t end) {
  double sum = 0.0;
  for (size_t k = begin; k < end; ++k) sum += v[k];
  return end > begin ? sum / static_cast<double>(end - begin) : 0.0;
}

double StandardDeviation(const std::vector<double>& v) {
  const double mean = Mean(v, 0, v.size());
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return v.size() > 1 ? std::sqrt(sum / static_cast<double>(v.size() - 1)) : 0.0;
}

DepthProfile ProfileOf(const std::vector<WidthAverage>& rows, bool positive_only) {
  DepthProfile profile;
  for (const WidthAverage& row : rows) {
    if (!row.mean.has_value()) continue;
    if (positive_only && !(*row.mean > 0.0)) continue;
    profile.depth.push_back(row.z);
    profile.value.push_back(*row.mean);
  }
  return profile;
}

// Mean of a width-averaged profile over z_begin <= z <= z_end, stored as scalars[key] when any
// depth in the range has a value.
void AddDepthRangeMean(const std::vector<WidthAverage>& profile, double z_begin, double z_end,
                       const std::string& key, std::map<std::string, double>* scalars) {
  double sum = 0.0;
  int count = 0;
  for (const WidthAverage& w : profile) {
    if (!w.mean.has_value() || w.z < z_begin || w.z > z_end) continue;
    sum += *w.mean;
    ++count;
  }
  if (count > 0) (*scalars)[key] = sum / count;
}

}  // namespace

void AddCreepLayerMeans(const std::vector<WidthAverage>& friction_ratio,
                        const std::vector<WidthAverage>& volume_fraction, double z_th, double d,
                        std::map<std::string, double>* scalars) {
  // A fixed depth below z_th rather than down to z_3, which lies above z_th in the narrow drum.
  // z_th often falls on a grid row (the |v| fit's breakpoints are grid depths), and the grid's
  // depths k·d̄ carry rounding: a margin far below the grid step keeps rounding from deciding
  // whether the row at z_th or at z_th + 10 d̄ counts.
  const double margin = 1e-6 * d;
  const double begin = z_th + margin;
  const double end = z_th + kCreepReadingDepthDiameters * d + margin;
  AddDepthRangeMean(friction_ratio, begin, end, "creep_friction_ratio", scalars);
  AddDepthRangeMean(volume_fraction, begin, end, "creep_volume_fraction", scalars);
}

void AddSteadyCreepLayer(const std::vector<WidthAverage>& local_deformation, double z_th,
                         double z_2, double d, double drum_to_paper_speed,
                         std::map<std::string, double>* scalars) {
  const DepthProfile profile = ProfileOf(local_deformation, /*positive_only=*/true);
  const std::pair<SteadyCreepKeys, double> starts[] = {{kSteadyCreepFromZth, z_th},
                                                       {kSteadyCreepFromZ2, z_2}};
  for (const auto& [keys, z_start] : starts) {
    const absl::StatusOr<double> at_start =
        analysis::InterpolateProfile(profile, z_start, /*logarithmic=*/true);
    if (at_start.ok()) (*scalars)[keys.deformation_at_start] = *at_start;
    // Deformation per thesis half-turn = ratio × deformation per own half-turn: it falls
    // through 1 where the drum's own falls through 1/ratio.
    for (const auto& [name, level] :
         {std::pair<const char*, double>{keys.thickness_own_clock, 1.0},
          {keys.thickness_paper_clock, 1.0 / drum_to_paper_speed}}) {
      const absl::StatusOr<std::optional<double>> end =
          analysis::DepthFallingBelow(profile, z_start, level);
      if (end.ok() && end->has_value()) (*scalars)[name] = (**end - z_start) / d;
    }
  }
}

absl::Status AddWholeSurface(const FrameStore& frames, int64_t first_frame,
                             analysis::DrumSurfaceOptions options, double drum_radius,
                             double angle_deg, double height_at_axis, double d,
                             DrumAnalysis* out) {
  options.half_span = kSurfaceProfileReach * drum_radius;
  const double end_start = kSurfaceEndStart * drum_radius;
  std::vector<double> plus_end, minus_end;  // [deg], rise towards +horizontal
  std::map<double, std::pair<double, int>> column_sums;  // h -> (Σ height, frames)
  RETURN_IF_ERROR(frames.ForEachFrom(first_frame, [&](const Snapshot& frame) -> absl::Status {
    absl::StatusOr<analysis::DrumSurfaceColumns> columns =
        analysis::SurfaceColumns(frame, options);
    if (!columns.ok()) return columns.status();
    for (size_t c = 0; c < columns->horizontal_position.size(); ++c) {
      std::pair<double, int>& sum = column_sums[columns->horizontal_position[c]];
      sum.first += columns->height[c];
      ++sum.second;
    }
    const absl::StatusOr<analysis::DrumSurface> plus =
        analysis::FitSurfaceLine(*columns, end_start, options.half_span);
    const absl::StatusOr<analysis::DrumSurface> minus =
        analysis::FitSurfaceLine(*columns, -options.half_span, -end_start);
    if (plus.ok()) plus_end.push_back(plus->angle / kDegreesToRadians);
    if (minus.ok()) minus_end.push_back(minus->angle / kDegreesToRadians);
    return absl::OkStatus();
  }));
  analysis::Table profile({"h_over_d", "surface_height_over_d", "departure_from_central_line_over_d",
                           "frames"});
  const double slope = std::tan(angle_deg * kDegreesToRadians);
  for (const auto& [h, sum] : column_sums) {
    const double height = sum.first / sum.second;
    profile.AddRow({h / d, height / d, (height - height_at_axis - slope * h) / d,
                    static_cast<double>(sum.second)});
  }
  out->tables["surface_profile.csv"] = profile.ToCsv();
  if (plus_end.empty() || minus_end.empty()) return absl::OkStatus();
  // The upper end is the one the central line rises towards.
  const double plus_mean = Mean(plus_end, 0, plus_end.size());
  const double minus_mean = Mean(minus_end, 0, minus_end.size());
  const bool plus_is_upper = angle_deg >= 0.0;
  std::map<std::string, double>& s = out->scalars;
  s["surface_angle_upper_end_deg"] = plus_is_upper ? plus_mean : minus_mean;
  s["surface_angle_lower_end_deg"] = plus_is_upper ? minus_mean : plus_mean;
  // Measured along the rise, so that flatter ends read positive for either turning direction.
  s["surface_s_shape_deg"] =
      (plus_is_upper ? 1.0 : -1.0) * (angle_deg - 0.5 * (plus_mean + minus_mean));
  return absl::OkStatus();
}

void AddMuIFitScalars(const std::vector<double>& inertial_number,
                      const std::vector<double>& friction_ratio,
                      std::map<std::string, double>* scalars) {
  std::map<std::string, double>& s = *scalars;
  const absl::StatusOr<analysis::LinearMuIFit> linear =
      analysis::FitLinearMuI(inertial_number, friction_ratio);
  const absl::StatusOr<analysis::NonLinearMuIFit> nonlinear =
      analysis::FitNonLinearMuI(inertial_number, friction_ratio, {}, kThesisI0);
  s["mu_i_fit_found"] = linear.ok() && nonlinear.ok() ? 1.0 : 0.0;
  if (linear.ok()) {
    s["mu_s"] = linear->mu_s.value;
    s["mu_s_error"] = linear->mu_s.standard_error;
    s["mu_i_slope_b"] = linear->b.value;
    s["mu_i_slope_b_error"] = linear->b.standard_error;
  }
  if (nonlinear.ok()) {
    s["mu_1"] = nonlinear->mu_1.value;
    s["mu_1_error"] = nonlinear->mu_1.standard_error;
    s["mu_2"] = nonlinear->mu_2.value;
    s["mu_2_error"] = nonlinear->mu_2.standard_error;
  }
}

analysis::VoronoiContainer VoronoiContainerInWalls(const proto::Study& study) {
  const proto::Domain& domain = study.domain();
  analysis::VoronoiContainer box;
  box.min = ToEigen(domain.min_m());
  box.max = ToEigen(domain.max_m());
  box.periodic = {domain.periodic_x(), domain.periodic_y(), domain.periodic_z()};
  return analysis::ContainerOnWallPlanes(box, StationaryPlaneWalls(study));
}

absl::StatusOr<DrumAnalysis> AnalyseDrumRun(const proto::Study& study, const RunRecord& record) {
  DrumAnalysis out;
  std::map<std::string, double>& s = out.scalars;
  const double d = record.info.mean_diameter;

  double values[10];
  const char* keys[10] = {"drum_radius_m",                "bed_width_m",
                          "analysis_origin_x_m",          "grid_x_first_diameters",
                          "grid_x_last_diameters",        "grid_depth_above_axis_diameters",
                          "grid_max_depth_diameters",     "box_length_y_diameters",
                          "surface_half_span_diameters",  "paper_speed_deg_per_s"};
  for (int k = 0; k < 10; ++k) {
    absl::StatusOr<double> value = Parameter(study, keys[k]);
    if (!value.ok()) return value.status();
    values[k] = *value;
  }
  const double drum_radius = values[0], bed_width = values[1];
  const double paper_speed_deg_per_s = values[9];
  if (!(paper_speed_deg_per_s > 0.0 && std::isfinite(paper_speed_deg_per_s))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "analysis_parameters[\"paper_speed_deg_per_s\"] = ", paper_speed_deg_per_s,
        ": must be a positive speed (the thesis speed this drum stands for, deg/s)"));
  }
  const double origin_x = values[2];
  // Optional: L_x = L_z of the boxes (§3.3: 2 d̄; the thesis checked d̄ and 3 d̄). A box as thick
  // as the collisional layer would average it away, hence the upper bound.
  double box_length_xz = 2.0;
  if (const auto it = study.analysis_parameters().find("box_length_xz_diameters");
      it != study.analysis_parameters().end()) {
    box_length_xz = it->second;
    if (!(box_length_xz >= 0.5 && box_length_xz <= 5.0)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "analysis_parameters[\"box_length_xz_diameters\"] = ", box_length_xz,
          ": must lie in [0.5, 5] (mean diameters)"));
    }
  }
  // After the config's own parameters: those are wrong whatever run is analysed.
  ASSIGN_OR_RETURN(const double sample_start, SamplingStartTime(study, record));

  // Drum rotation from the mantle wall; solid density from the free beads' material.
  const proto::Wall* mantle = nullptr;
  for (const proto::Wall& wall : study.walls())
    if (wall.name() == "mantle") mantle = &wall;
  if (mantle == nullptr || !mantle->has_rotation()) {
    return absl::InvalidArgumentError("drum analysis: needs a rotating wall named \"mantle\"");
  }
  const proto::Vector3& axis_proto = mantle->rotation().axis();
  const Eigen::Vector3d axis =
      Eigen::Vector3d(axis_proto.x(), axis_proto.y(), axis_proto.z()).normalized();
  const double omega = mantle->rotation().angular_speed_deg_per_s() * kDegreesToRadians;
  double solid_density = 0.0;
  for (const proto::ParticleSource& source : study.particles()) {
    if (!source.has_lattice()) continue;
    for (const proto::Material& material : study.materials())
      if (material.name() == source.material()) solid_density = material.density_kg_per_m3();
    break;
  }
  const Eigen::Vector3d gravity(study.gravity_m_per_s2().x(), study.gravity_m_per_s2().y(),
                                study.gravity_m_per_s2().z());
  const double g = gravity.norm();
  s["drum_speed_deg_per_s"] = omega / kDegreesToRadians;
  s["paper_speed_deg_per_s"] = paper_speed_deg_per_s;
  s["froude_number"] = omega * omega * drum_radius / g;
  s["drum_diameter_diameters"] = 2.0 * drum_radius / d;

  // 1. Sampling frames: read one at a time (a paper-scale run's do not fit in memory), over
  // several passes, since frame F needs the mean surface of all of them.
  const FrameStore& store = record.frames;
  const int64_t first_frame = store.FirstAtOrAfter(sample_start - 0.5 * record.info.time_step);
  const int64_t frame_count = store.size() - first_frame;
  if (frame_count < 4) {
    return absl::FailedPreconditionError(absl::StrCat(
        "drum analysis: ", frame_count, " frames at t >= ", sample_start,
        " s; need >= 4 (set output.frame_interval_s and output.frames_start_stage or ",
        "frames_start_time_s)"));
  }
  s["sample_frames"] = static_cast<double>(frame_count);
  s["sample_window_s"] = store.stamps().back().time - store.stamps()[first_frame].time;
  int free_count = 0, fixed_count = 0;
  // Largest elastic-equivalent overlap |f_n|/k_n over the window, in mean radii: how far the
  // softened scales are from the rigid limit during the flow (damping included in f_n, so this
  // bounds the overlap from above for a closing contact).
  double max_overlap = 0.0;

  // 2. Surface per frame.
  analysis::DrumSurfaceOptions surface_options;
  surface_options.axis_point_W = Eigen::Vector3d(origin_x, 0.0, 0.0);
  surface_options.axis_W = axis;
  surface_options.up_W = -gravity / g;
  surface_options.mean_diameter = d;
  surface_options.column_width = d;
  surface_options.half_span = values[8] * d;
  surface_options.drum_width = bed_width;
  std::vector<double> angles, heights;
  analysis::Table surface_table({"time_s", "surface_angle_deg", "surface_height_at_axis_m"});
  Eigen::Vector3d horizontal = Eigen::Vector3d::Zero(), up = Eigen::Vector3d::Zero();
  RETURN_IF_ERROR(store.ForEachFrom(first_frame, [&](const Snapshot& frame) -> absl::Status {
    free_count = fixed_count = 0;
    for (uint8_t fixed : frame.particles.is_fixed) (fixed ? fixed_count : free_count)++;
    for (const Eigen::Vector3d& f : frame.contacts.normal_forces)
      max_overlap = std::max(max_overlap, f.norm() / record.info.normal_stiffness);
    absl::StatusOr<analysis::DrumSurface> surface =
        analysis::DrumSurfaceLine(frame, surface_options);
    if (!surface.ok()) {
      return absl::Status(surface.status().code(),
                          absl::StrCat("drum analysis at t = ", frame.time, " s: ",
                                       surface.status().message()));
    }
    angles.push_back(surface->angle / kDegreesToRadians);
    heights.push_back(surface->height_at_axis);
    horizontal = surface->horizontal_W;
    up = surface->up_W;
    surface_table.AddRow({frame.time, angles.back(), heights.back()});
    return absl::OkStatus();
  }));
  // The particle counts are the last frame's.
  s["max_overlap_in_window_over_mean_radius"] = max_overlap / (0.5 * d);
  s["free_particles"] = free_count;
  s["glued_particles"] = fixed_count;
  out.tables["surface.csv"] = surface_table.ToCsv();
  const size_t half = angles.size() / 2;
  const double angle_deg = Mean(angles, 0, angles.size());
  s["surface_angle_deg"] = angle_deg;
  s["surface_angle_sd_deg"] = StandardDeviation(angles);
  s["surface_height_at_axis_diameters"] = Mean(heights, 0, heights.size()) / d;
  if (const absl::Status status = AddWholeSurface(store, first_frame, surface_options, drum_radius, angle_deg,
                                                  Mean(heights, 0, heights.size()), d, &out);
      !status.ok()) {
    return status;
  }

  // 3. Stationarity.
  const double angle_drift = Mean(angles, half, angles.size()) - Mean(angles, 0, half);
  std::vector<double> kinetic;
  for (size_t k = 0; k < record.time_series.times.size(); ++k) {
    if (record.time_series.times[k] >= sample_start - 0.5 * record.info.time_step) {
      kinetic.push_back(record.time_series.samples[k][0] / std::max(free_count, 1));
    }
  }
  const double kinetic_mean = Mean(kinetic, 0, kinetic.size());
  const double kinetic_drift =
      kinetic.size() >= 2 && kinetic_mean > 0.0
          ? (Mean(kinetic, kinetic.size() / 2, kinetic.size()) - Mean(kinetic, 0, kinetic.size() / 2)) /
                kinetic_mean
          : 0.0;
  s["surface_angle_drift_deg"] = angle_drift;
  s["kinetic_energy_per_particle_j"] = kinetic_mean;
  s["kinetic_energy_relative_drift"] = kinetic_drift;
  s["stationary"] = std::abs(angle_drift) <= kMaxAngleDriftDeg &&
                            std::abs(kinetic_drift) <= kMaxKineticEnergyDrift
                        ? 1.0
                        : 0.0;

  // 4. Frame F: y downstream along the mean surface, z into the bed, turning with the drum.
  analysis::DrumSurface mean_surface;
  mean_surface.horizontal_W = horizontal;
  mean_surface.up_W = up;
  absl::StatusOr<analysis::Frame> frame = analysis::DrumCentreFrame(
      mean_surface, angle_deg * kDegreesToRadians, surface_options.axis_point_W, omega * axis);
  if (!frame.ok()) return frame.status();

  // 5. Coarse-grained fields.
  analysis::CoarseGrainGrid grid;
  grid.frame = *frame;
  for (int k = static_cast<int>(values[3]); k <= static_cast<int>(values[4]); ++k)
    grid.x_values.push_back(k * d);
  for (int k = -static_cast<int>(values[5]); k <= static_cast<int>(values[6]); ++k)
    grid.z_values.push_back(k * d);
  grid.y_center = 0.0;
  grid.box_size = Eigen::Vector3d(box_length_xz * d, values[7] * d, box_length_xz * d);
  analysis::CoarseGrainOptions options;
  options.mean_diameter = d;
  options.solid_density = solid_density;
  options.drum_angular_speed = omega;
  options.voronoi_container = VoronoiContainerInWalls(study);
  // The same space bounds the boxes' volumes for σ (the narrow drum's front column reaches
  // 0.17 d̄ past the glass).
  options.particle_space = options.voronoi_container;
  absl::StatusOr<analysis::CoarseGrainAccumulator> accumulator =
      analysis::CoarseGrainAccumulator::Create(grid, options);
  if (!accumulator.ok()) return accumulator.status();
  RETURN_IF_ERROR(store.ForEachFrom(
      first_frame, [&](const Snapshot& snapshot) { return accumulator->Add(snapshot); }));
  absl::StatusOr<analysis::CoarseGrainedFields> fields = accumulator->Finish();
  if (!fields.ok()) return fields.status();

  auto average = [&](auto field) { return analysis::WidthAveraged(*fields, field); };
  const std::vector<WidthAverage> speed = average([](const BoxFields& b) { return b.speed; });
  auto opt_scaled = [](const std::optional<double>& v, double scale) -> std::optional<double> {
    if (!v.has_value()) return std::nullopt;
    return *v / scale;
  };
  auto in_degrees = [&](const std::optional<double>& radians) {
    return opt_scaled(radians, kDegreesToRadians);
  };
  // δθ by the thesis's rule (see the header): the 3D-axis misalignment of each frame's tensors,
  // averaged over frames. The other readings are reported beside it.
  const std::vector<WidthAverage> misalignment =
      average([&](const BoxFields& b) { return in_degrees(b.misalignment_3d_per_snapshot); });
  const std::vector<WidthAverage> misalignment_flow_plane =
      average([&](const BoxFields& b) { return in_degrees(b.misalignment); });
  const std::vector<WidthAverage> misalignment_flow_plane_per_snapshot =
      average([&](const BoxFields& b) { return in_degrees(b.misalignment_per_snapshot); });
  const std::vector<WidthAverage> misalignment_3d_time_averaged =
      average([&](const BoxFields& b) { return in_degrees(b.misalignment_3d); });
  const std::vector<WidthAverage> inertial =
      average([](const BoxFields& b) { return b.inertial_number; });
  const std::vector<WidthAverage> friction =
      average([](const BoxFields& b) { return b.friction_ratio; });
  const std::vector<WidthAverage> fraction =
      average([](const BoxFields& b) { return b.volume_fraction; });
  const std::vector<WidthAverage> deformation =
      average([](const BoxFields& b) { return b.local_deformation; });
  const std::vector<WidthAverage> pressure =
      average([](const BoxFields& b) { return b.pressure; });
  const std::vector<WidthAverage> coordination =
      average([](const BoxFields& b) { return b.coordination_number; });
  const std::vector<WidthAverage> fluctuation =
      average([](const BoxFields& b) { return b.velocity_fluctuation; });
  const std::vector<WidthAverage> codirectionality =
      average([&](const BoxFields& b) { return in_degrees(b.codirectionality_misalignment); });
  const std::vector<WidthAverage> contact_anisotropy =
      average([](const BoxFields& b) { return b.contact_anisotropy; });
  const std::vector<WidthAverage> force_anisotropy =
      average([](const BoxFields& b) { return b.force_anisotropy; });
  // Contacts per box and frame: with the anisotropies, what sets the per-frame scatter of the
  // major axes that the δθ rule carries.
  const std::vector<WidthAverage> contacts_per_frame =
      average([&](const BoxFields& b) -> std::optional<double> {
        if (!b.fabric.has_value()) return std::nullopt;
        return static_cast<double>(b.fabric->contact_count) / frame_count;
      });

  const double velocity_scale = std::sqrt(g * d);
  analysis::Table profiles(
      {"z_over_d", "speed_over_sqrt_gd", "speed_spread", "delta_theta_deg", "delta_theta_spread_deg",
       "local_deformation", "inertial_number", "inertial_number_spread", "friction_ratio",
       "friction_ratio_spread", "volume_fraction", "pressure_pa", "coordination_number",
       "velocity_fluctuation_over_sqrt_gd", "delta_theta_flow_plane_deg",
       "delta_theta_flow_plane_per_snapshot_deg", "delta_theta_3d_time_averaged_deg", "alpha_deg",
       "alpha_spread_deg", "contact_anisotropy", "force_anisotropy", "contacts_per_box_frame"});
  for (size_t k = 0; k < speed.size(); ++k) {
    profiles.AddRow({speed[k].z / d, opt_scaled(speed[k].mean, velocity_scale),
                     speed[k].spread / velocity_scale, misalignment[k].mean,
                     misalignment[k].spread, deformation[k].mean, inertial[k].mean,
                     inertial[k].spread, friction[k].mean, friction[k].spread, fraction[k].mean,
                     pressure[k].mean, coordination[k].mean,
                     opt_scaled(fluctuation[k].mean, velocity_scale),
                     misalignment_flow_plane[k].mean,
                     misalignment_flow_plane_per_snapshot[k].mean,
                     misalignment_3d_time_averaged[k].mean, codirectionality[k].mean,
                     codirectionality[k].spread, contact_anisotropy[k].mean,
                     force_anisotropy[k].mean, contacts_per_frame[k].mean});
  }
  out.tables["profiles.csv"] = profiles.ToCsv();
  analysis::Table boxes({"x_over_d", "z_over_d", "inertial_number", "friction_ratio",
                         "volume_fraction", "delta_theta_deg", "speed_over_sqrt_gd",
                         "local_deformation", "pressure_pa", "alpha_deg"});
  for (const BoxFields& b : fields->boxes) {
    boxes.AddRow({b.x / d, b.z / d, b.inertial_number, b.friction_ratio, b.volume_fraction,
                  in_degrees(b.misalignment_3d_per_snapshot), opt_scaled(b.speed, velocity_scale),
                  b.local_deformation, b.pressure, in_degrees(b.codirectionality_misalignment)});
  }
  out.tables["boxes.csv"] = boxes.ToCsv();

  // 6. Layers.
  analysis::LayerProfiles layer_profiles;
  layer_profiles.speed = ProfileOf(speed, /*positive_only=*/true);
  layer_profiles.misalignment = ProfileOf(misalignment, false);
  layer_profiles.inertial_number = ProfileOf(inertial, true);
  layer_profiles.volume_fraction = ProfileOf(fraction, false);
  // The layers start at the free surface (§3.4: "the first layer, from near the free surface");
  // the dilute boxes above it carry a few grazing contacts whose δθ is noise.
  const absl::StatusOr<double> surface_depth =
      analysis::FreeSurfaceDepth(layer_profiles.volume_fraction);
  if (surface_depth.ok()) {
    for (DepthProfile* profile : {&layer_profiles.speed, &layer_profiles.misalignment,
                                  &layer_profiles.inertial_number}) {
      DepthProfile trimmed;
      for (size_t k = 0; k < profile->depth.size(); ++k) {
        if (profile->depth[k] < *surface_depth) continue;
        trimmed.depth.push_back(profile->depth[k]);
        trimmed.value.push_back(profile->value[k]);
      }
      *profile = std::move(trimmed);
    }
  }
  // The exponential |v| fit starts at the free surface rather than at z_1 (AnalyseLayers'
  // default): where the collisional layer is barely resolved, z_1 is noisy (0-8 d̄ at ci scale)
  // and a fit started below the exponential's end would put z_th deep in the creep layer.
  analysis::LayerOptions layer_options;
  if (surface_depth.ok() && !layer_profiles.speed.depth.empty()) {
    layer_options.velocity_fit_start = layer_profiles.speed.depth.front();
  }
  absl::StatusOr<analysis::LayerSummary> layers =
      analysis::AnalyseLayers(layer_profiles, layer_options);
  s["layers_found"] = layers.ok() ? 1.0 : 0.0;
  if (!layers.ok()) {
    std::fprintf(stderr, "drum analysis: no layers: %s\n",
                 std::string(layers.status().message()).c_str());
  }
  std::optional<double> z_surf, z_th;
  if (layers.ok()) {
    s["z_1_diameters"] = layers->misalignment.z_1 / d;
    s["z_2_diameters"] = layers->misalignment.z_2 / d;
    s["z_3_diameters"] = layers->misalignment.z_3 / d;
    s["delta_theta_plateau_deg"] = layers->misalignment.plateau_misalignment;
    // The same layer read with the other δθ rules (BoxFields: flow plane, time-averaged tensors).
    auto plateau_mean = [&](const std::vector<WidthAverage>& profile, const std::string& key) {
      AddDepthRangeMean(profile, layers->misalignment.z_1, layers->misalignment.z_2, key, &s);
    };
    plateau_mean(misalignment_flow_plane, "delta_theta_plateau_flow_plane_deg");
    plateau_mean(misalignment_flow_plane_per_snapshot,
                 "delta_theta_plateau_flow_plane_per_snapshot_deg");
    plateau_mean(misalignment_3d_time_averaged, "delta_theta_plateau_3d_time_averaged_deg");
    s["z_th_diameters"] = layers->velocity.z_th / d;
    s["velocity_decay_length_diameters"] = layers->velocity.decay_length / d;
    s["velocity_fit_points"] = layers->velocity.point_count;
    z_th = layers->velocity.z_th;
    // α (App. C.5) above and below z_th: the thesis finds it small where the flow is sheared
    // enough and large in the creep layer ("due to the lack of shear").
    if (layers->z_surf.has_value()) {
      AddDepthRangeMean(codirectionality, *layers->z_surf, layers->velocity.z_th,
                        "alpha_flowing_deg", &s);
    }
    // z_th < z <= z_3, drum_sweep's creep layer.
    AddDepthRangeMean(codirectionality,
                      std::nextafter(layers->velocity.z_th, std::numeric_limits<double>::infinity()),
                      layers->misalignment.z_3, "alpha_creep_deg", &s);
    if (layers->z_surf.has_value()) {
      z_surf = *layers->z_surf;
      s["z_surf_diameters"] = *layers->z_surf / d;
      s["h_f_diameters"] = *layers->flow_thickness / d;
    }
    if (layers->inertial_number_at_z1.has_value())
      s["inertial_number_at_z1"] = *layers->inertial_number_at_z1;
    if (layers->inertial_number_at_zth.has_value()) {
      s["inertial_number_at_zth"] = *layers->inertial_number_at_zth;
      // I_th spans decades across flows (thesis: 1e-3 to 1e-2); compared in decades.
      s["log10_inertial_number_at_zth"] = std::log10(*layers->inertial_number_at_zth);
    }
    if (layers->inertial_number_at_z2.has_value()) {
      s["inertial_number_at_z2"] = *layers->inertial_number_at_z2;
      s["log10_inertial_number_at_z2"] = std::log10(*layers->inertial_number_at_z2);
    }
    AddCreepLayerMeans(friction, fraction, layers->velocity.z_th, d, &s);
    AddSteadyCreepLayer(deformation, layers->velocity.z_th, layers->misalignment.z_2, d,
                        omega / kDegreesToRadians / paper_speed_deg_per_s, &s);
  }

  // 7. μ(I) over the collisional and dense layers.
  std::vector<double> fit_i, fit_mu;
  for (size_t k = 0; k < inertial.size(); ++k) {
    if (!inertial[k].mean.has_value() || !friction[k].mean.has_value()) continue;
    const double z = inertial[k].z;
    if (!z_th.has_value() || z > *z_th) continue;
    if (z_surf.has_value() && z < *z_surf) continue;
    if (!(*inertial[k].mean > 0.0) || *inertial[k].mean > kDiluteInertialNumber) continue;
    fit_i.push_back(*inertial[k].mean);
    fit_mu.push_back(*friction[k].mean);
  }
  s["mu_i_fit_points"] = static_cast<double>(fit_i.size());
  AddMuIFitScalars(fit_i, fit_mu, &s);
  return out;
}

}  // namespace granular
