// dynamic_angle.h -- dynamic angle of repose θ_d from a rendered image of the drum centre, by
// the same procedure as the experiment (thesis Appendix C.2, Fig. C.2(c)-(d)): render the
// particles into a 288 × 288 px image at 0.1389 mm/px, binarise, take the topmost filled pixel
// of every column as the surface, fit a straight line; its slope gives θ_d. SI units.
//
// Rendering is an orthographic projection onto the image plane through `center_W` spanned by
// `column_axis_W` (image x, left to right) and `up_axis_W` (image y, bottom to top): each
// particle becomes a filled disk of its radius about its projected centre. A pixel is filled
// when its centre lies inside a disk, so the image is binary by construction; Binarise() is
// provided for grey images from elsewhere. Particles farther than `max_depth` from the image
// plane (along column × up) are not drawn, to mimic a camera that sees only the layer against
// the glass.
#ifndef ANALYSIS_REPOSE_DYNAMIC_ANGLE_H_
#define ANALYSIS_REPOSE_DYNAMIC_ANGLE_H_

#include <cstdint>
#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

// The camera of Appendix C.2: 288 px × 288 px at 0.1389 mm/px (about 4 cm × 4 cm).
inline constexpr int kDrumImagePixels = 288;
inline constexpr double kDrumImagePixelSize = 0.1389e-3;  // [m/px]

struct ImageSpec {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d column_axis_W = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up_axis_W = Eigen::Vector3d::UnitZ();
  int width_px = kDrumImagePixels;
  int height_px = kDrumImagePixels;
  double pixel_size = kDrumImagePixelSize;  // [m/px]
  std::optional<double> max_depth;          // [m]; absent: draw every particle
};

// Row-major, row 0 at the TOP of the image (as an image file), 1 = particle.
struct BinaryImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;
  bool filled(int row, int column) const { return pixels[row * width + column] != 0; }
};

// Fails on non-positive sizes, parallel or zero axes, or mismatched arrays.
absl::StatusOr<BinaryImage> RenderParticleImage(const std::vector<Eigen::Vector3d>& positions,
                                                const std::vector<double>& radii,
                                                const ImageSpec& spec);

// grey (row-major, row 0 at top) -> 1 where grey >= threshold.
absl::StatusOr<BinaryImage> Binarise(const std::vector<double>& grey, int width, int height,
                                     double threshold);

struct SurfaceAngle {
  // Angle of the fitted surface line to the image x axis [rad], positive when the surface
  // rises towards +x (larger column index). θ_d = |angle| for the usual drum orientation.
  double angle = 0.0;
  double angle_error = 0.0;  // standard error from the fit scatter [rad]
  int columns_used = 0;
  // Topmost filled row per column; −1 where the column is empty or its top row is filled
  // (the surface is then outside the image) — those columns are not fitted.
  std::vector<int> surface_row;
};

// Fails if fewer than 3 columns show a surface.
absl::StatusOr<SurfaceAngle> FitSurfaceAngle(const BinaryImage& image);

// Render the snapshot's particles (fixed included: bumpy walls are visible) and fit.
absl::StatusOr<SurfaceAngle> DynamicReposeAngle(const Snapshot& snapshot, const ImageSpec& spec);

}  // namespace granular::analysis

#endif  // ANALYSIS_REPOSE_DYNAMIC_ANGLE_H_
