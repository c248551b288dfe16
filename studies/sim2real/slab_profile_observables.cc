#include "studies/sim2real/slab_profile_observables.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"

namespace granular::sim2real {
namespace {

constexpr double kLowerFraction = 0.2;    // of the pile height: above the toe
constexpr double kUpperFraction = 0.8;    // below the crest
constexpr double kRunoutQuantile = 0.98;  // robust front position
constexpr int kMinimumFreeParticles = 20;

struct Surface {
  double low = 0.0;          // s of the first bin's left edge [m]
  double bin_width = 0.0;    // [m]
  std::vector<double> top;   // surface height per bin above the floor [m]; 0 where empty
};

absl::StatusOr<std::vector<int>> FreeParticles(const Snapshot& final) {
  std::vector<int> free;
  const ParticleFrame& p = final.particles;
  for (size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed[i]) free.push_back(static_cast<int>(i));
  if (static_cast<int>(free.size()) < kMinimumFreeParticles) {
    return absl::FailedPreconditionError(absl::StrCat("slab profile: only ", free.size(),
                                                      " free particles, need >= ",
                                                      kMinimumFreeParticles));
  }
  return free;
}

double Distance(const SlabProfileOptions& options, double x) {
  return options.two_sided ? std::abs(x - options.origin_x) : x - options.origin_x;
}

absl::StatusOr<Surface> BuildSurface(const Snapshot& final, const SlabProfileOptions& options,
                                     const std::vector<int>& free) {
  if (!(options.mean_diameter > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("slab profile: mean_diameter must be > 0 m, got ", options.mean_diameter));
  }
  const ParticleFrame& p = final.particles;
  Surface surface;
  surface.bin_width = options.mean_diameter;
  surface.low = options.two_sided ? 0.0 : 1e300;
  double high = -1e300;
  for (int i : free) {
    const double s = Distance(options, p.positions[i].x());
    if (!options.two_sided) surface.low = std::min(surface.low, s - p.radii[i]);
    high = std::max(high, s + p.radii[i]);
  }
  const int bins = std::max(1, static_cast<int>(std::ceil((high - surface.low) / surface.bin_width)));
  surface.top.assign(bins, 0.0);
  for (int i : free) {
    const double s = Distance(options, p.positions[i].x());
    const int bin = std::clamp(static_cast<int>((s - surface.low) / surface.bin_width), 0, bins - 1);
    surface.top[bin] = std::max(surface.top[bin], p.positions[i].z() + p.radii[i] - options.floor_z);
  }
  return surface;
}

// Height map: bins of d̄ along s (those of BuildSurface) and along y (over the free particles' y
// range); each cell's top z + r − floor_z, 0 where empty.
struct HeightMap {
  int y_bins = 0;
  std::vector<double> cells;  // s-major: cells[b * y_bins + c]
};

HeightMap BuildHeightMap(const Snapshot& final, const SlabProfileOptions& options,
                         const std::vector<int>& free, const Surface& silhouette) {
  const ParticleFrame& p = final.particles;
  double y_low = 1e300, y_high = -1e300;
  for (int i : free) {
    y_low = std::min(y_low, p.positions[i].y());
    y_high = std::max(y_high, p.positions[i].y());
  }
  const double w = silhouette.bin_width;
  const int y_bins = std::max(1, static_cast<int>(std::floor((y_high - y_low) / w)) + 1);
  const int s_bins = static_cast<int>(silhouette.top.size());
  std::vector<double> cells(static_cast<size_t>(s_bins) * y_bins, 0.0);
  for (int i : free) {
    const double s = Distance(options, p.positions[i].x());
    const int b = std::clamp(static_cast<int>((s - silhouette.low) / w), 0, s_bins - 1);
    const int c = std::clamp(static_cast<int>((p.positions[i].y() - y_low) / w), 0, y_bins - 1);
    double& top = cells[static_cast<size_t>(b) * y_bins + c];
    top = std::max(top, p.positions[i].z() + p.radii[i] - options.floor_z);
  }
  return {y_bins, std::move(cells)};
}

Surface Strip(const HeightMap& map, const Surface& silhouette, int c) {
  Surface strip = silhouette;
  for (size_t b = 0; b < strip.top.size(); ++b) strip.top[b] = map.cells[b * map.y_bins + c];
  return strip;
}

// atan(−slope) [deg] of the least-squares line through the bins beyond the crest whose surface
// lies between kLowerFraction and kUpperFraction of the crest height.
absl::StatusOr<double> FlankAngle(const Surface& surface) {
  const auto crest_it = std::max_element(surface.top.begin(), surface.top.end());
  const double height = *crest_it;
  const int crest = static_cast<int>(crest_it - surface.top.begin());
  std::vector<double> xs, zs;
  for (int bin = crest; bin < static_cast<int>(surface.top.size()); ++bin) {
    const double z = surface.top[bin];
    if (z < kLowerFraction * height || z > kUpperFraction * height) continue;
    xs.push_back(surface.low + (bin + 0.5) * surface.bin_width);
    zs.push_back(z);
  }
  if (xs.size() < 3) {
    return absl::FailedPreconditionError(
        absl::StrCat("slab profile: ", xs.size(), " flank bins between ", kLowerFraction, " and ",
                     kUpperFraction, " of the pile height ", height, " m; need >= 3"));
  }
  const double n = static_cast<double>(xs.size());
  double sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (size_t k = 0; k < xs.size(); ++k) {
    sx += xs[k];
    sz += zs[k];
    sxx += xs[k] * xs[k];
    sxz += xs[k] * zs[k];
  }
  const double slope = (n * sxz - sx * sz) / (n * sxx - sx * sx);
  return std::atan(std::max(0.0, -slope)) / kDegreesToRadians;
}

}  // namespace

absl::StatusOr<std::map<std::string, double>> SlabScalarObservables(
    const Snapshot& final, const SlabProfileOptions& options) {
  auto free_or = FreeParticles(final);
  if (!free_or.ok()) return free_or.status();
  const std::vector<int>& free = *free_or;
  auto surface_or = BuildSurface(final, options, free);
  if (!surface_or.ok()) return surface_or.status();
  const Surface& surface = *surface_or;
  const ParticleFrame& p = final.particles;

  const double height = *std::max_element(surface.top.begin(), surface.top.end());
  auto silhouette_angle = FlankAngle(surface);
  if (!silhouette_angle.ok()) return silhouette_angle.status();
  const HeightMap map = BuildHeightMap(final, options, free, surface);
  // Per y strip (one grain wide: a meridian profile, as a photograph of a free-standing pile
  // shows), then the mean over the strips that have a flank.
  double strip_sum = 0.0;
  int strips = 0;
  for (int c = 0; c < map.y_bins; ++c) {
    auto a = FlankAngle(Strip(map, surface, c));
    if (!a.ok()) continue;
    strip_sum += *a;
    ++strips;
  }
  if (strips == 0) return absl::FailedPreconditionError("slab profile: no y strip has a flank");

  std::vector<double> reach;
  double com_height = 0.0, com_distance = 0.0;
  for (int i : free) {
    const double s = Distance(options, p.positions[i].x());
    reach.push_back(s + p.radii[i]);
    com_height += p.positions[i].z() - options.floor_z;
    com_distance += s;
  }
  std::sort(reach.begin(), reach.end());
  const size_t quantile_index =
      std::min(reach.size() - 1, static_cast<size_t>(kRunoutQuantile * (reach.size() - 1) + 0.5));

  std::map<std::string, double> result;
  result["angle_of_repose_deg"] = strip_sum / strips;
  result["angle_of_repose_silhouette_deg"] = *silhouette_angle;
  result["pile_height_m"] = height;
  result["runout_m"] = reach[quantile_index];
  result["center_of_mass_height_m"] = com_height / free.size();
  result["center_of_mass_distance_m"] = com_distance / free.size();
  result["free_particles"] = static_cast<double>(free.size());
  return result;
}

absl::StatusOr<std::vector<double>> SlabProfileHeights(const Snapshot& final,
                                                       const SlabProfileOptions& options,
                                                       const std::vector<double>& coordinates) {
  auto free_or = FreeParticles(final);
  if (!free_or.ok()) return free_or.status();
  auto surface_or = BuildSurface(final, options, *free_or);
  if (!surface_or.ok()) return surface_or.status();
  const Surface& surface = *surface_or;
  std::vector<double> heights;
  for (double s0 : coordinates) {
    double sum = 0.0;
    int count = 0;
    for (int bin = 0; bin < static_cast<int>(surface.top.size()); ++bin) {
      const double centre = surface.low + (bin + 0.5) * surface.bin_width;
      if (std::abs(centre - s0) > options.mean_diameter) continue;
      sum += surface.top[bin];
      ++count;
    }
    heights.push_back(count > 0 ? sum / count : 0.0);  // beyond the pile: bare floor
  }
  return heights;
}

}  // namespace granular::sim2real
