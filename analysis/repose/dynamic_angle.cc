#include "analysis/repose/dynamic_angle.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {
namespace {

// Axes closer to parallel than this (|cos| of their angle) cannot span an image plane.
constexpr double kMaxAxisCosine = 1.0 - 1e-9;

}  // namespace

absl::StatusOr<BinaryImage> RenderParticleImage(const std::vector<Eigen::Vector3d>& positions,
                                                const std::vector<double>& radii,
                                                const ImageSpec& spec) {
  if (positions.size() != radii.size()) {
    return absl::InvalidArgumentError(absl::StrCat("RenderParticleImage: ", positions.size(),
                                                   " positions but ", radii.size(), " radii"));
  }
  if (spec.width_px <= 0 || spec.height_px <= 0 || !(spec.pixel_size > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "RenderParticleImage: image must be > 0 px and pixel_size > 0 m, got ", spec.width_px,
        " x ", spec.height_px, " px at ", spec.pixel_size, " m/px"));
  }
  if (spec.column_axis_W.norm() == 0.0 || spec.up_axis_W.norm() == 0.0) {
    return absl::InvalidArgumentError("RenderParticleImage: image axes must be non-zero");
  }
  const Eigen::Vector3d u = spec.column_axis_W.normalized();
  if (std::abs(u.dot(spec.up_axis_W.normalized())) > kMaxAxisCosine) {
    return absl::InvalidArgumentError("RenderParticleImage: image axes are parallel");
  }
  // Image y: the up axis made orthogonal to u, so the image is a true orthographic view.
  const Eigen::Vector3d v = (spec.up_axis_W - spec.up_axis_W.dot(u) * u).normalized();
  const Eigen::Vector3d normal = u.cross(v);
  BinaryImage image;
  image.width = spec.width_px;
  image.height = spec.height_px;
  image.pixels.assign(static_cast<size_t>(image.width) * image.height, 0);
  const double half_width = 0.5 * image.width * spec.pixel_size;
  const double half_height = 0.5 * image.height * spec.pixel_size;
  for (size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d offset = positions[i] - spec.center_W;
    if (spec.max_depth.has_value() && std::abs(offset.dot(normal)) > *spec.max_depth) continue;
    const double x = offset.dot(u), y = offset.dot(v), r = radii[i];
    // Pixel centre (row, col) is at x = (col + ½)·px − W/2, y = H/2 − (row + ½)·px.
    const int col_begin = std::max(0, static_cast<int>(std::floor((x - r + half_width) / spec.pixel_size)));
    const int col_end = std::min(image.width - 1, static_cast<int>(std::floor((x + r + half_width) / spec.pixel_size)));
    const int row_begin = std::max(0, static_cast<int>(std::floor((half_height - y - r) / spec.pixel_size)));
    const int row_end = std::min(image.height - 1, static_cast<int>(std::floor((half_height - y + r) / spec.pixel_size)));
    for (int row = row_begin; row <= row_end; ++row) {
      const double py = half_height - (row + 0.5) * spec.pixel_size;
      for (int col = col_begin; col <= col_end; ++col) {
        const double px = (col + 0.5) * spec.pixel_size - half_width;
        if ((px - x) * (px - x) + (py - y) * (py - y) <= r * r) {
          image.pixels[static_cast<size_t>(row) * image.width + col] = 1;
        }
      }
    }
  }
  return image;
}

absl::StatusOr<BinaryImage> Binarise(const std::vector<double>& grey, int width, int height,
                                     double threshold) {
  if (width <= 0 || height <= 0 || grey.size() != static_cast<size_t>(width) * height) {
    return absl::InvalidArgumentError(absl::StrCat("Binarise: ", grey.size(),
                                                   " values for a ", width, " x ", height,
                                                   " image"));
  }
  BinaryImage image;
  image.width = width;
  image.height = height;
  image.pixels.resize(grey.size());
  for (size_t i = 0; i < grey.size(); ++i) image.pixels[i] = grey[i] >= threshold ? 1 : 0;
  return image;
}

absl::StatusOr<SurfaceAngle> FitSurfaceAngle(const BinaryImage& image) {
  if (image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    return absl::InvalidArgumentError("FitSurfaceAngle: pixel count does not match the size");
  }
  SurfaceAngle result;
  result.surface_row.assign(image.width, -1);
  std::vector<double> x, y;  // in pixels; y upwards
  for (int col = 0; col < image.width; ++col) {
    int top = -1;
    for (int row = 0; row < image.height; ++row) {
      if (image.filled(row, col)) {
        top = row;
        break;
      }
    }
    if (top <= 0) continue;  // empty column, or the surface is above the image
    result.surface_row[col] = top;
    x.push_back(col + 0.5);
    y.push_back(image.height - (top + 0.5));
  }
  if (x.size() < 3) {
    return absl::FailedPreconditionError(absl::StrCat(
        "FitSurfaceAngle: only ", x.size(), " columns show a surface; need at least 3"));
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(x, y);
  if (!fit.ok()) return fit.status();
  const double slope = fit->parameters[1];
  result.angle = std::atan(slope);
  result.angle_error = fit->standard_errors[1] / (1.0 + slope * slope);
  result.columns_used = static_cast<int>(x.size());
  return result;
}

absl::StatusOr<SurfaceAngle> DynamicReposeAngle(const Snapshot& snapshot, const ImageSpec& spec) {
  absl::StatusOr<BinaryImage> image =
      RenderParticleImage(snapshot.particles.positions, snapshot.particles.radii, spec);
  if (!image.ok()) return image.status();
  return FitSurfaceAngle(*image);
}

}  // namespace granular::analysis
