#include "studies/appC_calibration/drum_calibration_observables.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "analysis/coarse_grain/wall_velocity.h"
#include "analysis/layers/layers.h"
#include "analysis/repose/drum_surface.h"
#include "analysis/repose/dynamic_angle.h"
#include "analysis/table/table.h"
#include "granular/common/constants.h"
#include "granular/common/status_macros.h"
#include "granular/sim/proto_vector.h"

namespace granular {
namespace {

constexpr double kCameraDepthInDiameters = 2.0;  // App. C.2: "within 2 d̄ of the front wall"
constexpr double kBandDepthInDiameters = 40.0;   // v_yw bands from the axis to 40 d̄ deep

}  // namespace

absl::StatusOr<DrumCalibration> AnalyseDrumCalibration(const proto::Study& study,
                                                       const RunRecord& record) {
  const auto& parameters = study.analysis_parameters();
  if (parameters.find("analysis_origin_x_m") == parameters.end()) {
    return absl::InvalidArgumentError(
        "analysis_parameters[\"analysis_origin_x_m\"] is required by the drum calibration");
  }
  ASSIGN_OR_RETURN(const double sample_start, SamplingStartTime(study, record));
  const proto::Wall* mantle = nullptr;
  const proto::Wall* front = nullptr;
  for (const proto::Wall& wall : study.walls()) {
    if (wall.name() == "mantle") mantle = &wall;
    if (wall.name() == "front") front = &wall;
  }
  if (mantle == nullptr || !mantle->has_rotation() || front == nullptr || !front->has_plane()) {
    return absl::InvalidArgumentError(
        "drum calibration: needs a rotating wall \"mantle\" and a plane wall \"front\"");
  }
  const double d = record.info.mean_diameter;
  const Eigen::Vector3d axis = ToEigen(mantle->rotation().axis()).normalized();
  const double omega = mantle->rotation().angular_speed_deg_per_s() * kDegreesToRadians;
  const Eigen::Vector3d front_point = ToEigen(front->plane().point_m());
  const Eigen::Vector3d front_normal = ToEigen(front->plane().normal()).normalized();
  const Eigen::Vector3d gravity = ToEigen(study.gravity_m_per_s2());
  const Eigen::Vector3d up = -gravity.normalized();
  // Image plane: the front glass, centred on the drum axis; image x along up × axis.
  const Eigen::Vector3d axis_at_front =
      Eigen::Vector3d(parameters.at("analysis_origin_x_m"), 0.0, 0.0) +
      (front_point - Eigen::Vector3d(parameters.at("analysis_origin_x_m"), 0.0, 0.0)).dot(axis) *
          axis;
  analysis::DrumSurface axes;
  axes.up_W = (up - up.dot(axis) * axis).normalized();
  axes.horizontal_W = axes.up_W.cross(axis);
  DrumCalibration out;
  std::map<std::string, double>& s = out.scalars;
  analysis::ImageSpec camera;
  camera.center_W = axis_at_front;
  camera.column_axis_W = axes.horizontal_W;
  camera.up_axis_W = axes.up_W;
  camera.max_depth = kCameraDepthInDiameters * d;
  // The thesis's 288 px (4 cm) image sees only the flat centre of a 277 mm drum. In a smaller
  // drum the same image would reach the curved ends of the surface and the glued mantle, so the
  // image is cut to the drum-surface span (surface_half_span_diameters, as in ch3) when that is
  // smaller; the pixel size stays 0.1389 mm.
  const auto span = parameters.find("surface_half_span_diameters");
  if (span != parameters.end()) {
    const int pixels = static_cast<int>(2.0 * span->second * d / camera.pixel_size);
    camera.width_px = std::min(camera.width_px, pixels);
    camera.height_px = std::min(camera.height_px, pixels);
  }
  s["camera_image_pixels"] = camera.width_px;

  // Frames are read one at a time, twice: the velocity bands need θ_d from all of them.
  const FrameStore& frames = record.frames;
  const int64_t first_frame = frames.FirstAtOrAfter(sample_start - 0.5 * record.info.time_step);
  const int64_t frame_count = frames.size() - first_frame;
  if (frame_count < 2) {
    return absl::FailedPreconditionError(
        absl::StrCat("drum calibration: ", frame_count, " frames in the sampling window"));
  }
  analysis::Table angles({"time_s", "theta_d_deg", "columns_used"});
  double sum = 0.0, sum_squares = 0.0;
  RETURN_IF_ERROR(frames.ForEachFrom(first_frame, [&](const Snapshot& frame) -> absl::Status {
    absl::StatusOr<analysis::SurfaceAngle> angle = analysis::DynamicReposeAngle(frame, camera);
    if (!angle.ok()) return angle.status();
    // Signed image angle: positive when the surface rises towards +column (the lifted side).
    const double value = angle->angle / kDegreesToRadians;
    angles.AddRow({frame.time, value, static_cast<double>(angle->columns_used)});
    sum += value;
    sum_squares += value * value;
    return absl::OkStatus();
  }));
  const double n = static_cast<double>(frame_count);
  const double theta_d = sum / n;
  s["theta_d_deg"] = std::abs(theta_d);
  s["theta_d_sd_deg"] = std::sqrt(std::max(0.0, (sum_squares - n * theta_d * theta_d) / (n - 1)));
  s["sample_frames"] = n;
  s["drum_speed_deg_per_s"] = omega / kDegreesToRadians;
  out.angle_csv = angles.ToCsv();

  absl::StatusOr<analysis::Frame> frame = analysis::DrumCentreFrame(
      axes, theta_d * kDegreesToRadians, axis_at_front, omega * axis);
  if (!frame.ok()) return frame.status();
  analysis::WallBandOptions bands = analysis::DefaultWallBands(
      *frame, front_point, front_normal, d, kBandDepthInDiameters * d);
  absl::StatusOr<analysis::WallBandAccumulator> accumulator =
      analysis::WallBandAccumulator::Create(bands);
  if (!accumulator.ok()) return accumulator.status();
  RETURN_IF_ERROR(frames.ForEachFrom(
      first_frame, [&](const Snapshot& snapshot) { return accumulator->Add(snapshot); }));
  const absl::StatusOr<std::vector<analysis::WallBandVelocity>> profile = accumulator->Finish();
  if (!profile.ok()) return profile.status();
  analysis::Table table({"z_over_d", "v_yw_m_per_s", "v_yw_temporal_sd_m_per_s", "samples"});
  analysis::DepthProfile speed;
  double v_max = 0.0, z_at_max = 0.0;
  for (const analysis::WallBandVelocity& band : *profile) {
    table.AddRow({band.z / d, band.mean_downstream_velocity, band.temporal_spread,
                  static_cast<double>(band.sample_count)});
    if (!band.mean_downstream_velocity.has_value() || !(*band.mean_downstream_velocity > 0.0))
      continue;
    speed.depth.push_back(band.z);
    speed.value.push_back(*band.mean_downstream_velocity);
    if (*band.mean_downstream_velocity > v_max) {
      v_max = *band.mean_downstream_velocity;
      z_at_max = band.z;
    }
  }
  out.front_velocity_csv = table.ToCsv();
  s["front_velocity_max_m_per_s"] = v_max;
  s["front_velocity_max_depth_diameters"] = z_at_max / d;
  absl::StatusOr<analysis::ExponentialVelocityLayer> layer =
      analysis::FitExponentialVelocityLayer(speed, z_at_max);
  s["front_velocity_fit_found"] = layer.ok() ? 1.0 : 0.0;
  if (layer.ok()) {
    s["front_velocity_decay_length_diameters"] = layer->decay_length / d;
    s["front_velocity_exponential_end_diameters"] = layer->z_th / d;
  }
  return out;
}

}  // namespace granular
