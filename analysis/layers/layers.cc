#include "analysis/layers/layers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "Eigen/Core"
#include "Eigen/QR"
#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {
namespace {

absl::Status ValidateProfile(const DepthProfile& profile, const char* name) {
  if (profile.depth.size() != profile.value.size()) {
    return absl::InvalidArgumentError(absl::StrCat(name, ": ", profile.depth.size(),
                                                   " depths but ", profile.value.size(),
                                                   " values"));
  }
  for (size_t i = 1; i < profile.depth.size(); ++i) {
    if (!(profile.depth[i] > profile.depth[i - 1])) {
      return absl::InvalidArgumentError(
          absl::StrCat(name, ": depths must be strictly increasing (index ", i, ")"));
    }
  }
  return absl::OkStatus();
}

// Prefix sums for O(1) least-squares fits of any contiguous segment. Depths are centred so
// the sums of squares do not cancel catastrophically.
class SegmentFitter {
 public:
  SegmentFitter(const std::vector<double>& x, const std::vector<double>& y) {
    const size_t n = x.size();
    double mean = 0.0;
    for (const double xi : x) mean += xi / n;
    offset_ = mean;
    s_.assign(n + 1, Sums{});
    for (size_t i = 0; i < n; ++i) {
      const double xi = x[i] - offset_;
      Sums next = s_[i];
      next.n += 1.0;
      next.x += xi;
      next.y += y[i];
      next.xx += xi * xi;
      next.xy += xi * y[i];
      next.yy += y[i] * y[i];
      s_[i + 1] = next;
    }
  }

  struct Line {
    double slope = 0.0;
    double intercept = 0.0;  // at centred x = 0, i.e. at depth offset_
    double sse = 0.0;
  };

  // Straight line over samples [begin, end).
  Line Linear(int begin, int end) const {
    const Sums d = Difference(begin, end);
    const double sxx = d.xx - d.x * d.x / d.n;
    const double sxy = d.xy - d.x * d.y / d.n;
    const double syy = d.yy - d.y * d.y / d.n;
    Line line;
    line.slope = sxx > 0.0 ? sxy / sxx : 0.0;
    line.intercept = (d.y - line.slope * d.x) / d.n;
    line.sse = std::max(0.0, syy - line.slope * sxy);
    return line;
  }

  // Constant over samples [begin, end).
  Line Constant(int begin, int end) const {
    const Sums d = Difference(begin, end);
    Line line;
    line.intercept = d.y / d.n;
    line.sse = std::max(0.0, d.yy - d.y * d.y / d.n);
    return line;
  }

  double offset() const { return offset_; }

 private:
  struct Sums {
    double n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
  };
  Sums Difference(int begin, int end) const {
    const Sums& a = s_[begin];
    const Sums& b = s_[end];
    return Sums{b.n - a.n, b.x - a.x, b.y - a.y, b.xx - a.xx, b.xy - a.xy, b.yy - a.yy};
  }
  double offset_ = 0.0;
  std::vector<Sums> s_;
};

// Depth where lines `left` and `right` meet, clamped to [depth_left_end, depth_right_begin].
double Breakpoint(const SegmentFitter::Line& left, const SegmentFitter::Line& right,
                  double offset, double depth_left_end, double depth_right_begin) {
  const double slope_difference = left.slope - right.slope;
  double depth = 0.5 * (depth_left_end + depth_right_begin);
  if (slope_difference != 0.0) {
    depth = offset + (right.intercept - left.intercept) / slope_difference;
  }
  return std::clamp(depth, depth_left_end, depth_right_begin);
}


// Fine stage: knot positions are searched on a grid of kRefinementStepsPerSample steps per
// sample spacing within ±kRefinementSamples samples of the coarse estimate.
constexpr int kRefinementSamples = 2;
constexpr int kRefinementStepsPerSample = 4;

// Least-squares residual of y against the columns of `design` (n × p); the coefficients are
// written to `coefficients`.
double ResidualOfLinearModel(const Eigen::MatrixXd& design, const Eigen::VectorXd& y,
                             Eigen::VectorXd& coefficients) {
  coefficients = design.colPivHouseholderQr().solve(y);
  return (design * coefficients - y).squaredNorm();
}

// Candidate knot positions around `center` (a depth), spaced by a fraction of `spacing`.
std::vector<double> KnotCandidates(double center, double spacing) {
  std::vector<double> candidates;
  const int steps = kRefinementSamples * kRefinementStepsPerSample;
  for (int k = -steps; k <= steps; ++k) {
    candidates.push_back(center + spacing * k / kRefinementStepsPerSample);
  }
  return candidates;
}

double MeanSpacing(const std::vector<double>& z) {
  return (z.back() - z.front()) / (z.size() - 1);
}
}  // namespace

absl::StatusOr<double> InterpolateProfile(const DepthProfile& profile, double depth,
                                          bool logarithmic) {
  absl::Status status = ValidateProfile(profile, "InterpolateProfile");
  if (!status.ok()) return status;
  const std::vector<double>& z = profile.depth;
  if (z.empty() || depth < z.front() || depth > z.back()) {
    return absl::OutOfRangeError(absl::StrCat("InterpolateProfile: depth ", depth,
                                              " m is outside the sampled range"));
  }
  const size_t upper = std::max<size_t>(
      1, std::lower_bound(z.begin(), z.end(), depth) - z.begin());
  const size_t lower = upper - 1;
  if (upper >= z.size()) return profile.value.back();
  const double t = (depth - z[lower]) / (z[upper] - z[lower]);
  const double a = profile.value[lower], b = profile.value[upper];
  if (!logarithmic) return a + t * (b - a);
  if (!(a > 0.0) || !(b > 0.0)) {
    return absl::InvalidArgumentError(
        "InterpolateProfile: logarithmic interpolation needs positive values");
  }
  return std::exp(std::log(a) + t * (std::log(b) - std::log(a)));
}

absl::StatusOr<std::optional<double>> DepthFallingBelow(const DepthProfile& profile, double from,
                                                        double level) {
  if (!(level > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("DepthFallingBelow: level must be > 0, got ", level));
  }
  const absl::StatusOr<double> at_from = InterpolateProfile(profile, from, /*logarithmic=*/true);
  if (!at_from.ok()) return at_from.status();
  if (*at_from < level) return std::optional<double>(from);
  double z_above = from, value_above = *at_from;
  for (size_t k = 0; k < profile.depth.size(); ++k) {
    if (profile.depth[k] <= from) continue;
    const double value = profile.value[k];
    if (!(value > 0.0)) {
      return absl::InvalidArgumentError("DepthFallingBelow: the profile needs positive values");
    }
    if (value < level) {
      const double t = std::log(value_above / level) / std::log(value_above / value);
      return std::optional<double>(z_above + t * (profile.depth[k] - z_above));
    }
    z_above = profile.depth[k];
    value_above = value;
  }
  return std::optional<double>();
}

absl::StatusOr<ExponentialVelocityLayer> FitExponentialVelocityLayer(
    const DepthProfile& speed, double z_start, int min_points_per_segment) {
  absl::Status status = ValidateProfile(speed, "FitExponentialVelocityLayer");
  if (!status.ok()) return status;
  const int m = std::max(min_points_per_segment, 3);
  std::vector<double> z, log_v;
  for (size_t i = 0; i < speed.depth.size(); ++i) {
    if (speed.depth[i] >= z_start && speed.value[i] > 0.0) {
      z.push_back(speed.depth[i]);
      log_v.push_back(std::log(speed.value[i]));
    }
  }
  const int n = static_cast<int>(z.size());
  if (n < 2 * m) {
    return absl::FailedPreconditionError(absl::StrCat(
        "FitExponentialVelocityLayer: ", n, " samples with |v| > 0 below z_start = ", z_start,
        " m; need at least ", 2 * m));
  }
  const SegmentFitter fitter(z, log_v);
  int best_split = -1;
  double best_sse = std::numeric_limits<double>::infinity();
  for (int split = m; split <= n - m; ++split) {
    const double sse = fitter.Linear(0, split).sse + fitter.Linear(split, n).sse;
    if (sse < best_sse) {
      best_sse = sse;
      best_split = split;
    }
  }
  // Coarse knot: where the two discontinuous segment lines meet.
  const double coarse_knot = Breakpoint(fitter.Linear(0, best_split),
                                        fitter.Linear(best_split, n), fitter.offset(),
                                        z[best_split - 1], z[best_split]);
  // Fine stage: continuous two-slope model ln|v| = c + s1 min(z − k, 0) + s2 max(z − k, 0).
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(log_v.data(), n);
  double z_th = coarse_knot;
  double best_fine = std::numeric_limits<double>::infinity();
  for (const double knot : KnotCandidates(coarse_knot, MeanSpacing(z))) {
    if (knot < z[m - 1] || knot > z[n - m]) continue;
    Eigen::MatrixXd design(n, 3);
    for (int i = 0; i < n; ++i) {
      design(i, 0) = 1.0;
      design(i, 1) = std::min(z[i] - knot, 0.0);
      design(i, 2) = std::max(z[i] - knot, 0.0);
    }
    Eigen::VectorXd coefficients;
    const double sse = ResidualOfLinearModel(design, y, coefficients);
    if (sse < best_fine) {
      best_fine = sse;
      z_th = knot;
    }
  }
  // The exponential layer: samples down to z_th (a knot on a sample belongs to both sides).
  const double on_knot = 1e-9 * MeanSpacing(z);
  std::vector<double> z_layer, log_v_layer;
  for (int i = 0; i < n && z[i] <= z_th + on_knot; ++i) {
    z_layer.push_back(z[i]);
    log_v_layer.push_back(log_v[i]);
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(z_layer, log_v_layer);
  if (!fit.ok()) return fit.status();
  const double slope = fit->parameters[1];
  if (!(slope < 0.0)) {
    return absl::FailedPreconditionError(
        "FitExponentialVelocityLayer: |v| does not decay with depth in the shallow segment");
  }
  ExponentialVelocityLayer layer;
  layer.z_start = z.front();
  layer.z_th = z_th;
  layer.decay_length = -1.0 / slope;
  // λ = −1/s, so SE(λ) = SE(s)/s².
  layer.decay_length_error = fit->standard_errors[1] / (slope * slope);
  layer.speed_at_start = std::exp(fit->parameters[0] + slope * layer.z_start);
  layer.point_count = static_cast<int>(z_layer.size());
  return layer;
}

absl::StatusOr<MisalignmentLayers> DetectMisalignmentLayers(const DepthProfile& misalignment,
                                                            int min_points_per_segment) {
  absl::Status status = ValidateProfile(misalignment, "DetectMisalignmentLayers");
  if (!status.ok()) return status;
  const int m = std::max(min_points_per_segment, 2);
  const int n = static_cast<int>(misalignment.depth.size());
  if (n < 4 * m) {
    return absl::FailedPreconditionError(absl::StrCat(
        "DetectMisalignmentLayers: ", n, " samples; need at least ", 4 * m));
  }
  const SegmentFitter fitter(misalignment.depth, misalignment.value);
  double best_sse = std::numeric_limits<double>::infinity();
  int best[3] = {-1, -1, -1};
  for (int i1 = m; i1 <= n - 3 * m; ++i1) {
    // Layer 1 is fitted subject to slope <= 0: when the free line rises, the constrained
    // optimum is the constant (the decrease is absent or unresolved; see the header).
    const SegmentFitter::Line first = fitter.Linear(0, i1);
    const double first_sse = first.slope > 0.0 ? fitter.Constant(0, i1).sse : first.sse;
    for (int i2 = i1 + m; i2 <= n - 2 * m; ++i2) {
      const double sse12 = first_sse + fitter.Constant(i1, i2).sse;
      if (sse12 >= best_sse) continue;
      for (int i3 = i2 + m; i3 <= n - m; ++i3) {
        const SegmentFitter::Line third = fitter.Linear(i2, i3);
        if (third.slope < 0.0) continue;
        const double sse = sse12 + third.sse + fitter.Linear(i3, n).sse;
        if (sse < best_sse) {
          best_sse = sse;
          best[0] = i1;
          best[1] = i2;
          best[2] = i3;
        }
      }
    }
  }
  if (best[0] < 0) {
    return absl::FailedPreconditionError(
        "DetectMisalignmentLayers: no decrease-plateau-increase pattern in δθ(z)");
  }
  const std::vector<double>& z = misalignment.depth;
  const SegmentFitter::Line decrease = fitter.Linear(0, best[0]);
  const SegmentFitter::Line plateau = fitter.Constant(best[0], best[1]);
  const SegmentFitter::Line increase = fitter.Linear(best[1], best[2]);
  const SegmentFitter::Line relaxation = fitter.Linear(best[2], n);
  const double offset = fitter.offset();
  const double coarse[3] = {
      Breakpoint(decrease, plateau, offset, z[best[0] - 1], z[best[0]]),
      Breakpoint(plateau, increase, offset, z[best[1] - 1], z[best[1]]),
      Breakpoint(increase, relaxation, offset, z[best[2] - 1], z[best[2]])};
  // Fine stage: the continuous model
  //   δθ = c + a1 min(z − z1, 0) + a3 (clamp(z, z2, z3) − z2) + a4 max(z − z3, 0)
  // (flat between z1 and z2), with a1 <= 0 and a3 >= 0, knots refined jointly.
  const double spacing = MeanSpacing(z);
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(misalignment.value.data(), n);
  const std::vector<double> candidates1 = KnotCandidates(coarse[0], spacing);
  const std::vector<double> candidates2 = KnotCandidates(coarse[1], spacing);
  const std::vector<double> candidates3 = KnotCandidates(coarse[2], spacing);
  MisalignmentLayers layers;
  double best_fine = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd design(n, 4);
  Eigen::VectorXd coefficients;
  for (const double k1 : candidates1) {
    for (const double k2 : candidates2) {
      if (k2 <= k1 || k1 < z.front()) continue;
      for (const double k3 : candidates3) {
        if (k3 <= k2 || k3 > z.back()) continue;
        for (int i = 0; i < n; ++i) {
          design(i, 0) = 1.0;
          design(i, 1) = std::min(z[i] - k1, 0.0);
          design(i, 2) = std::clamp(z[i], k2, k3) - k2;
          design(i, 3) = std::max(z[i] - k3, 0.0);
        }
        double sse = ResidualOfLinearModel(design, y, coefficients);
        double z_1 = k1;
        if (coefficients[1] > 0.0) {
          // a1 <= 0 active: refit with a1 = 0. Layer 1 then has no decrease and z_1 is the
          // shallowest sample (the collisional layer is not resolved by the profile).
          Eigen::MatrixXd reduced(n, 3);
          reduced << design.col(0), design.col(2), design.col(3);
          Eigen::VectorXd reduced_coefficients;
          sse = ResidualOfLinearModel(reduced, y, reduced_coefficients);
          coefficients = Eigen::Vector4d(reduced_coefficients[0], 0.0, reduced_coefficients[1],
                                         reduced_coefficients[2]);
          z_1 = z.front();
        }
        if (sse >= best_fine || coefficients[2] < 0.0) continue;
        best_fine = sse;
        layers.z_1 = z_1;
        layers.z_2 = k2;
        layers.z_3 = k3;
        layers.plateau_misalignment = coefficients[0];
        layers.decrease_slope = coefficients[1];
        layers.increase_slope = coefficients[2];
        layers.relaxation_slope = coefficients[3];
        layers.residual_sum_of_squares = sse;
      }
    }
  }
  if (!std::isfinite(best_fine)) {
    return absl::FailedPreconditionError(
        "DetectMisalignmentLayers: the continuous refinement found no admissible knots");
  }
  return layers;
}

absl::StatusOr<double> FreeSurfaceDepth(const DepthProfile& volume_fraction,
                                        double surface_fraction_of_max) {
  absl::Status status = ValidateProfile(volume_fraction, "FreeSurfaceDepth");
  if (!status.ok()) return status;
  const std::vector<double>& phi = volume_fraction.value;
  if (phi.empty()) return absl::FailedPreconditionError("FreeSurfaceDepth: empty profile");
  const double threshold = surface_fraction_of_max * *std::max_element(phi.begin(), phi.end());
  if (!(threshold > 0.0)) {
    return absl::FailedPreconditionError("FreeSurfaceDepth: φ is zero everywhere");
  }
  if (phi.front() >= threshold) {
    return absl::FailedPreconditionError(
        "FreeSurfaceDepth: φ is already above the threshold at the shallowest sample; the "
        "free surface lies above the profile");
  }
  for (size_t i = 1; i < phi.size(); ++i) {
    if (phi[i] >= threshold) {
      const double t = (threshold - phi[i - 1]) / (phi[i] - phi[i - 1]);
      return volume_fraction.depth[i - 1] +
             t * (volume_fraction.depth[i] - volume_fraction.depth[i - 1]);
    }
  }
  return absl::InternalError("FreeSurfaceDepth: unreachable");
}

absl::StatusOr<LayerSummary> AnalyseLayers(const LayerProfiles& profiles,
                                           const LayerOptions& options) {
  LayerSummary summary;
  absl::StatusOr<MisalignmentLayers> misalignment =
      DetectMisalignmentLayers(profiles.misalignment, options.min_points_per_segment);
  if (!misalignment.ok()) return misalignment.status();
  summary.misalignment = *misalignment;
  const double z_start = options.velocity_fit_start.value_or(misalignment->z_1);
  absl::StatusOr<ExponentialVelocityLayer> velocity = FitExponentialVelocityLayer(
      profiles.speed, z_start, std::max(options.min_points_per_segment, 3));
  if (!velocity.ok()) return velocity.status();
  summary.velocity = *velocity;
  if (!profiles.volume_fraction.depth.empty()) {
    absl::StatusOr<double> z_surf =
        FreeSurfaceDepth(profiles.volume_fraction, options.surface_fraction_of_max);
    if (!z_surf.ok()) return z_surf.status();
    summary.z_surf = *z_surf;
    summary.flow_thickness = misalignment->z_2 - *z_surf;
  }
  if (!profiles.inertial_number.depth.empty()) {
    absl::StatusOr<double> i_1 =
        InterpolateProfile(profiles.inertial_number, misalignment->z_1, /*logarithmic=*/true);
    if (i_1.ok()) summary.inertial_number_at_z1 = *i_1;
    absl::StatusOr<double> i_th =
        InterpolateProfile(profiles.inertial_number, velocity->z_th, /*logarithmic=*/true);
    if (i_th.ok()) summary.inertial_number_at_zth = *i_th;
    absl::StatusOr<double> i_2 =
        InterpolateProfile(profiles.inertial_number, misalignment->z_2, /*logarithmic=*/true);
    if (i_2.ok()) summary.inertial_number_at_z2 = *i_2;
  }
  return summary;
}

}  // namespace granular::analysis
