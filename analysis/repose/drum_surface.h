// drum_surface.h -- the free surface of a half-filled rotating drum estimated from its particles:
// the angle of the flat central part (the dynamic angle of repose, thesis §3.3 and App. C.2) and
// its height at the drum centre. Used to place the thesis's analysis frame (y along the local
// free surface, z into the bed) and to test stationarity. SI units, angles in radians.
//
// RULE. Free particles are projected onto the cross-section plane spanned by `horizontal`
// (up × axis, so it is perpendicular to the axis) and `up` (made perpendicular to the axis).
// Columns `column_width` wide cover |h| <= half_span about the drum axis. A column's surface
// height is the centroid height of its k-th highest particle, k = max(1, round(top_coverage ×
// column_width × drum_width / d̄²)): k counts about half a monolayer over the column (default
// top_coverage 0.5), so a few saltating grains above the bed do not move the surface. A straight
// line fitted to (h, surface height) gives the angle (positive when the surface rises towards
// +horizontal) and the height at h = 0 (relative to the axis point, along up).
#ifndef ANALYSIS_REPOSE_DRUM_SURFACE_H_
#define ANALYSIS_REPOSE_DRUM_SURFACE_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct DrumSurfaceOptions {
  Eigen::Vector3d axis_point_W = Eigen::Vector3d::Zero();  // a point on the drum axis [m]
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();       // drum axis (normalised here)
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();         // against gravity
  double mean_diameter = 0.0;  // d̄ [m], > 0
  double column_width = 0.0;   // [m], > 0 (d̄ is the usual choice)
  double half_span = 0.0;      // [m], > column_width
  double drum_width = 0.0;     // axial extent of the bed [m], > 0 (periodic period or W)
  double top_coverage = 0.5;   // > 0, monolayers counted down from the top of a column
};

struct DrumSurface {
  double angle = 0.0;        // [rad], rise towards +horizontal
  double angle_error = 0.0;  // standard error from the fit scatter [rad]
  double height_at_axis = 0.0;  // fitted surface height at h = 0 [m], along up
  int columns_used = 0;
  Eigen::Vector3d horizontal_W = Eigen::Vector3d::UnitY();  // unit, up × axis
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();          // unit, ⟂ axis
};

// The column heights of the RULE before the line fit: the centre h of every column that holds
// k particles and its surface height, both [m] (h along horizontal_W from the axis point, height
// along up_W). The whole-surface profile (App. C, Fig. C.4: the "S-shape") is these columns over
// a half_span reaching towards the mantle.
struct DrumSurfaceColumns {
  std::vector<double> horizontal_position;  // column centres, increasing
  std::vector<double> height;
  int column_count = 0;  // columns over ±half_span, filled or not
  int rank = 1;          // k
  Eigen::Vector3d horizontal_W = Eigen::Vector3d::UnitY();  // unit, up × axis
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();          // unit, ⟂ axis
};

// Fails on bad options.
absl::StatusOr<DrumSurfaceColumns> SurfaceColumns(const Snapshot& snapshot,
                                                  const DrumSurfaceOptions& options);

// Fails on bad options or when fewer than 3 columns hold k particles.
absl::StatusOr<DrumSurface> DrumSurfaceLine(const Snapshot& snapshot,
                                            const DrumSurfaceOptions& options);

// The straight-line fit of the RULE over the columns with h_min <= h <= h_max: the angle of one
// segment of the surface. Fails when fewer than 3 columns lie in the range.
absl::StatusOr<DrumSurface> FitSurfaceLine(const DrumSurfaceColumns& columns, double h_min,
                                           double h_max);

// The analysis frame of §3.3 at the drum centre: origin `origin_W` (on the axis), y downstream
// along a surface line of angle `surface_angle` [rad] (as DrumSurface::angle, in the plane of
// `surface.horizontal_W` and `surface.up_W`), z perpendicular to it into the bed, x = y × z; the
// frame rotates at `angular_velocity_W` [rad/s] (the drum's), so velocities in it are relative
// to the drum (Frame::VelocityInFrame).
absl::StatusOr<Frame> DrumCentreFrame(const DrumSurface& surface, double surface_angle,
                                      const Eigen::Vector3d& origin_W,
                                      const Eigen::Vector3d& angular_velocity_W);

}  // namespace granular::analysis

#endif  // ANALYSIS_REPOSE_DRUM_SURFACE_H_
