#include "analysis/bending/bending.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {

absl::StatusOr<BendingStiffness> SmallStrainBendingStiffness(const std::vector<double>& deflection,
                                                             const std::vector<double>& force,
                                                             double max_deflection) {
  if (deflection.size() != force.size()) {
    return absl::InvalidArgumentError(absl::StrCat("SmallStrainBendingStiffness: ",
                                                   deflection.size(), " deflections but ",
                                                   force.size(), " forces"));
  }
  if (!(max_deflection > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "SmallStrainBendingStiffness: max_deflection must be > 0 m, got ", max_deflection));
  }
  std::vector<double> d, f;
  for (size_t i = 0; i < deflection.size(); ++i) {
    if (std::abs(deflection[i]) > max_deflection) continue;
    d.push_back(deflection[i]);
    f.push_back(force[i]);
  }
  if (d.size() < 3) {
    return absl::FailedPreconditionError(absl::StrCat(
        "SmallStrainBendingStiffness: ", d.size(), " points with |δ| <= ", max_deflection,
        " m; need at least 3"));
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(d, f);
  if (!fit.ok()) return fit.status();
  BendingStiffness result;
  result.stiffness = ValueWithError{fit->parameters[1], fit->standard_errors[1]};
  result.force_offset = fit->parameters[0];
  result.points_used = static_cast<int>(d.size());
  return result;
}

absl::StatusOr<ValueWithError> FlexuralModulus(const ValueWithError& bending_stiffness,
                                               const SheetDimensions& sheet) {
  if (!(bending_stiffness.value > 0.0) || !(sheet.length > 0.0) || !(sheet.width > 0.0) ||
      !(sheet.height > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "FlexuralModulus: K (", bending_stiffness.value, " N/m), L (", sheet.length, " m), b (",
        sheet.width, " m) and h (", sheet.height, " m) must all be > 0"));
  }
  // eq. 4.1: E_f = K L³/(4 b h³), linear in K.
  const double factor = std::pow(sheet.length, 3) / (4.0 * sheet.width * std::pow(sheet.height, 3));
  return ValueWithError{factor * bending_stiffness.value,
                        factor * bending_stiffness.standard_error};
}

absl::StatusOr<SheetDimensions> SheetDimensionsFromParticles(const Snapshot& snapshot,
                                                             const Eigen::Vector3d& length_axis,
                                                             const Eigen::Vector3d& width_axis,
                                                             const Eigen::Vector3d& height_axis) {
  const ParticleFrame& particles = snapshot.particles;
  if (length_axis.norm() == 0.0 || width_axis.norm() == 0.0 || height_axis.norm() == 0.0) {
    return absl::InvalidArgumentError("SheetDimensionsFromParticles: axes must be non-zero");
  }
  const Eigen::Vector3d axes[3] = {length_axis.normalized(), width_axis.normalized(),
                                   height_axis.normalized()};
  double low[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, high[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  int used = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!particles.is_fixed.empty() && particles.is_fixed[i]) continue;
    for (int a = 0; a < 3; ++a) {
      const double coordinate = particles.positions[i].dot(axes[a]);
      low[a] = std::min(low[a], coordinate - particles.radii[i]);
      high[a] = std::max(high[a], coordinate + particles.radii[i]);
    }
    ++used;
  }
  if (used == 0) {
    return absl::FailedPreconditionError("SheetDimensionsFromParticles: no free particles");
  }
  return SheetDimensions{high[0] - low[0], high[1] - low[1], high[2] - low[2]};
}

}  // namespace granular::analysis
