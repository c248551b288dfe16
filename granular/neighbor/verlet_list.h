// verlet_list.h -- O(N) neighbour search: a cell list builds a Verlet list with a skin.
//
// Each pair within r_i + r_j + skin is stored once, under the particle that comes first in
// memory order, as compressed rows (CSR). A transposed index gives every particle the pairs in
// which it is the second member, in increasing pair order, so forces can be gathered per
// particle in a fixed order: that is what makes results independent of the thread count.
// Periodic pairs store the image shift that was the minimum image at build time; it stays valid
// until the next build because positions are only wrapped at builds.
#ifndef GRANULAR_NEIGHBOR_VERLET_LIST_H_
#define GRANULAR_NEIGHBOR_VERLET_LIST_H_

#include <cstdint>
#include <utility>
#include <vector>

#include "Eigen/Core"
#include "granular/neighbor/periodic_box.h"

namespace granular {

class VerletList {
 public:
  // Returns the order in which particles should be stored for locality: sorted by cell index,
  // ties broken by `ids` so the order depends only on positions and ids, never on history.
  static std::vector<int32_t> SpatialOrder(const std::vector<Eigen::Vector3d>& positions,
                                           const std::vector<int64_t>& ids,
                                           const PeriodicBox& box, double cell_size);

  // Builds the list. `pairable[i] == 0` marks particles whose mutual pairs are skipped (two
  // fixed wall particles never interact); a pair is kept if either member is pairable.
  // Positions must already be wrapped into the box along periodic axes.
  void Build(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
             const std::vector<uint8_t>& pairable, const PeriodicBox& box, double skin);

  // True once some particle has moved more than skin/2 since the last build (then a pair could
  // have come into contact unseen).
  bool NeedsRebuild(const std::vector<Eigen::Vector3d>& positions) const;
  // The same test for one particle, for callers that fuse it into their own loop.
  bool MovedTooFar(int32_t i, const Eigen::Vector3d& position) const {
    if (static_cast<size_t>(i) >= reference_positions_.size()) return true;  // not built yet
    return (position - reference_positions_[i]).squaredNorm() > 0.25 * skin_ * skin_;
  }

  int64_t pair_count() const { return static_cast<int64_t>(second_.size()); }
  // Particles the list was built for (0 before the first build).
  int32_t row_count() const {
    return row_offsets_.empty() ? 0 : static_cast<int32_t>(row_offsets_.size() - 1);
  }
  // Pairs of particle i as first member: [row_begin(i), row_begin(i+1)).
  int64_t row_begin(int32_t i) const { return row_offsets_[i]; }
  int32_t second(int64_t pair) const { return second_[pair]; }
  // The pair of particles i < j, or -1 when they are not listed (rows are sorted by j, and a
  // j appears at most once in a row: periodic axes hold at least three cells).
  int64_t FindPair(int32_t i, int32_t j) const;
  const Eigen::Vector3d& shift(int64_t pair) const { return shifts_[shift_index_[pair]]; }
  // Pairs in which particle j is second member: transposed_[transposed_offsets_[j] ..].
  int64_t transposed_begin(int32_t j) const { return transposed_offsets_[j]; }
  int64_t transposed_pair(int64_t k) const { return transposed_pairs_[k]; }
  int32_t first_of(int64_t pair) const { return first_[pair]; }
  // The same per-pair arrays, raw, for the batch kernels (hooke_batch.h).
  const int32_t* first_data() const { return first_.data(); }
  const int32_t* second_data() const { return second_.data(); }
  const uint8_t* shift_index_data() const { return shift_index_.data(); }
  const double* shifts_data() const { return shifts_.data()->data(); }
  double cell_size() const { return cell_size_; }

 private:
  // Radii above this multiple of the median radius are "large" (frames among membrane spheres,
  // boulders among sand): one cell grid sized by the largest particle would put hundreds of
  // small ones in a cell and make the small-small search quadratic in the cell occupancy.
  static constexpr double kLargeRadiusRatio = 2.0;

  // One grid of cell 2 r_max + skin, 27 cells around each particle.
  void BuildOneGrid(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<double>& radii, const std::vector<uint8_t>& pairable,
                    const PeriodicBox& box);
  // With large particles: small-small pairs on a grid sized by the small ones, large-large on
  // one sized by the large ones, and each large particle scanning the small grid's cells
  // within its reach. False (nothing built) when there are no large particles or a periodic
  // axis is too short for the scans (BuildOneGrid then applies, or refuses the box); the pairs
  // are the same as BuildOneGrid's either way.
  bool BuildTwoLevel(const std::vector<Eigen::Vector3d>& positions,
                     const std::vector<double>& radii, const std::vector<uint8_t>& pairable,
                     const PeriodicBox& box);
  // Sorts a row's (j, shift index) entries.
  static void SortRow(std::vector<std::pair<int32_t, uint8_t>>* row);
  // Sorts row i's (j, shift index) entries and appends them as row i.
  void AppendRow(int32_t i, std::vector<std::pair<int32_t, uint8_t>>* row);

  std::vector<int64_t> row_offsets_;
  std::vector<int32_t> first_;
  std::vector<int32_t> second_;
  std::vector<uint8_t> shift_index_;
  std::vector<Eigen::Vector3d> shifts_;  // the 27 image shifts
  std::vector<int64_t> transposed_offsets_;
  std::vector<int64_t> transposed_pairs_;
  std::vector<Eigen::Vector3d> reference_positions_;
  double skin_ = 0.0;
  double cell_size_ = 0.0;
};

}  // namespace granular

#endif  // GRANULAR_NEIGHBOR_VERLET_LIST_H_
