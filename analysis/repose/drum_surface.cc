#include "analysis/repose/drum_surface.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "Eigen/Geometry"
#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {

absl::StatusOr<DrumSurfaceColumns> SurfaceColumns(const Snapshot& snapshot,
                                                  const DrumSurfaceOptions& options) {
  if (!(options.mean_diameter > 0.0) || !(options.column_width > 0.0) ||
      !(options.half_span > options.column_width) || !(options.drum_width > 0.0) ||
      !(options.top_coverage > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "SurfaceColumns: need mean_diameter > 0, column_width > 0, half_span > column_width, "
        "drum_width > 0 and top_coverage > 0 (got ", options.mean_diameter, ", ",
        options.column_width, ", ", options.half_span, ", ", options.drum_width, ", ",
        options.top_coverage, ")"));
  }
  if (options.axis_W.norm() == 0.0) {
    return absl::InvalidArgumentError("SurfaceColumns: axis_W must be non-zero");
  }
  const Eigen::Vector3d axis = options.axis_W.normalized();
  const Eigen::Vector3d up_raw = options.up_W - options.up_W.dot(axis) * axis;
  if (up_raw.norm() < 1e-9 * std::max(1.0, options.up_W.norm())) {
    return absl::InvalidArgumentError("SurfaceColumns: up_W must not be parallel to the axis");
  }
  DrumSurfaceColumns out;
  out.up_W = up_raw.normalized();
  out.horizontal_W = out.up_W.cross(axis);

  const int columns = static_cast<int>(std::floor(2.0 * options.half_span / options.column_width));
  const double first = -0.5 * columns * options.column_width;
  out.column_count = columns;
  out.rank = std::max(
      1, static_cast<int>(std::lround(options.top_coverage * options.column_width *
                                      options.drum_width /
                                      (options.mean_diameter * options.mean_diameter))));
  std::vector<std::vector<double>> heights(columns);
  const ParticleFrame& p = snapshot.particles;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fixed.empty() && p.is_fixed[i]) continue;
    const Eigen::Vector3d offset = p.positions[i] - options.axis_point_W;
    const double h = offset.dot(out.horizontal_W);
    const int column = static_cast<int>(std::floor((h - first) / options.column_width));
    if (column < 0 || column >= columns) continue;
    heights[column].push_back(offset.dot(out.up_W));
  }
  for (int c = 0; c < columns; ++c) {
    std::vector<double>& column = heights[c];
    if (static_cast<int>(column.size()) < out.rank) continue;
    std::nth_element(column.begin(), column.begin() + (out.rank - 1), column.end(),
                     std::greater<double>());
    out.horizontal_position.push_back(first + (c + 0.5) * options.column_width);
    out.height.push_back(column[out.rank - 1]);
  }
  return out;
}

absl::StatusOr<DrumSurface> FitSurfaceLine(const DrumSurfaceColumns& columns, double h_min,
                                           double h_max) {
  std::vector<double> xs, ys;
  for (size_t c = 0; c < columns.horizontal_position.size(); ++c) {
    const double h = columns.horizontal_position[c];
    if (h < h_min || h > h_max) continue;
    xs.push_back(h);
    ys.push_back(columns.height[c]);
  }
  if (xs.size() < 3) {
    return absl::FailedPreconditionError(absl::StrCat(
        "FitSurfaceLine: only ", xs.size(), " of ", columns.column_count, " columns in [", h_min,
        ", ", h_max, "] m hold ", columns.rank, " particles; need >= 3"));
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(xs, ys);
  if (!fit.ok()) return fit.status();
  DrumSurface surface;
  surface.up_W = columns.up_W;
  surface.horizontal_W = columns.horizontal_W;
  const double slope = fit->parameters[1];
  surface.angle = std::atan(slope);
  surface.angle_error = fit->standard_errors[1] / (1.0 + slope * slope);
  surface.height_at_axis = fit->parameters[0];
  surface.columns_used = static_cast<int>(xs.size());
  return surface;
}

absl::StatusOr<DrumSurface> DrumSurfaceLine(const Snapshot& snapshot,
                                            const DrumSurfaceOptions& options) {
  absl::StatusOr<DrumSurfaceColumns> columns = SurfaceColumns(snapshot, options);
  if (!columns.ok()) return columns.status();
  return FitSurfaceLine(*columns, -options.half_span, options.half_span);
}

absl::StatusOr<Frame> DrumCentreFrame(const DrumSurface& surface, double surface_angle,
                                      const Eigen::Vector3d& origin_W,
                                      const Eigen::Vector3d& angular_velocity_W) {
  // The surface line rises along `along` when the angle is positive; the flow runs down it.
  const Eigen::Vector3d along =
      std::cos(surface_angle) * surface.horizontal_W + std::sin(surface_angle) * surface.up_W;
  const Eigen::Vector3d y_axis = surface_angle >= 0.0 ? Eigen::Vector3d(-along) : along;
  const Eigen::Vector3d z_axis =
      std::sin(surface_angle) * surface.horizontal_W - std::cos(surface_angle) * surface.up_W;
  absl::StatusOr<Frame> frame = FrameFromAxes(origin_W, y_axis.cross(z_axis), y_axis, z_axis);
  if (!frame.ok()) return frame.status();
  frame->angular_velocity_W = angular_velocity_W;
  return frame;
}

}  // namespace granular::analysis
