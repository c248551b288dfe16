#include "granular/neighbor/verlet_list.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "granular/common/check.h"

namespace granular {
namespace {

// Cell grid over the box; non-periodic axes get a guard cell on each side for particles that
// have left the box slightly (walls hold them in; the instability guard catches the rest).
struct CellGrid {
  std::array<int, 3> count;
  Eigen::Vector3d origin;
  double size;
  bool periodic[3];

  // A sparse bed in a huge box would need more cells than memory allows; past
  // max(kMinimumCellBudget, kCellsPerParticle * n) cells the cells grow instead (correct, only
  // less efficient).
  static constexpr int64_t kMinimumCellBudget = int64_t{1} << 21;
  static constexpr int64_t kCellsPerParticle = 8;

  CellGrid(const PeriodicBox& box, double cell_size, int64_t particle_count) : size(cell_size) {
    const int64_t budget = std::max(kMinimumCellBudget, kCellsPerParticle * particle_count);
    Layout(box);
    while (Total() > budget) {
      size *= 1.25;
      Layout(box);
    }
  }

  void Layout(const PeriodicBox& box) {
    const Eigen::Vector3d length = box.Length();
    for (int axis = 0; axis < 3; ++axis) {
      periodic[axis] = box.periodic[axis];
      if (box.periodic[axis]) {
        count[axis] = std::max(1, static_cast<int>(std::floor(length[axis] / size)));
        origin[axis] = box.min[axis];
      } else {
        count[axis] = static_cast<int>(std::ceil(length[axis] / size)) + 2;
        origin[axis] = box.min[axis] - size;
      }
    }
  }

  double CellLength(int axis, const PeriodicBox& box) const {
    return periodic[axis] ? (box.max[axis] - box.min[axis]) / count[axis] : size;
  }

  std::array<int, 3> Coordinates(const Eigen::Vector3d& x, const PeriodicBox& box) const {
    std::array<int, 3> c;
    for (int axis = 0; axis < 3; ++axis) {
      const int raw = static_cast<int>(std::floor((x[axis] - origin[axis]) /
                                                  CellLength(axis, box)));
      c[axis] = std::clamp(raw, 0, count[axis] - 1);
    }
    return c;
  }

  int64_t Index(const std::array<int, 3>& c) const {
    return (static_cast<int64_t>(c[2]) * count[1] + c[1]) * count[0] + c[0];
  }
  int64_t Total() const { return static_cast<int64_t>(count[0]) * count[1] * count[2]; }
};

}  // namespace

std::vector<int32_t> VerletList::SpatialOrder(const std::vector<Eigen::Vector3d>& positions,
                                              const std::vector<int64_t>& ids,
                                              const PeriodicBox& box, double cell_size) {
  const CellGrid grid(box, cell_size, static_cast<int64_t>(positions.size()));
  const int32_t n = static_cast<int32_t>(positions.size());
  std::vector<int64_t> keys(n);
  for (int32_t i = 0; i < n; ++i) keys[i] = grid.Index(grid.Coordinates(positions[i], box));
  std::vector<int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : ids[a] < ids[b];
  });
  return order;
}

void VerletList::Build(const std::vector<Eigen::Vector3d>& positions,
                       const std::vector<double>& radii, const std::vector<uint8_t>& pairable,
                       const PeriodicBox& box, double skin) {
  const int32_t n = static_cast<int32_t>(positions.size());
  skin_ = skin;
  double max_radius = 0.0;
  for (double r : radii) max_radius = std::max(max_radius, r);
  cell_size_ = 2.0 * max_radius + skin;
  const CellGrid grid(box, cell_size_, n);
  for (int axis = 0; axis < 3; ++axis) {
    // With fewer than 3 cells a periodic pair could be found through two images.
    GRANULAR_CHECK(!box.periodic[axis] || grid.count[axis] >= 3,
                   "periodic box must be at least 3 interaction ranges long");
  }

  // Counting sort of particles into cells.
  std::vector<int64_t> cell_of(n);
  std::vector<int64_t> cell_start(grid.Total() + 1, 0);
  for (int32_t i = 0; i < n; ++i) {
    cell_of[i] = grid.Index(grid.Coordinates(positions[i], box));
    ++cell_start[cell_of[i] + 1];
  }
  std::partial_sum(cell_start.begin(), cell_start.end(), cell_start.begin());
  std::vector<int32_t> cell_members(n);
  {
    std::vector<int64_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (int32_t i = 0; i < n; ++i) cell_members[fill[cell_of[i]]++] = i;
  }

  shifts_.assign(27, Eigen::Vector3d::Zero());
  const Eigen::Vector3d length = box.Length();
  for (int index = 0; index < 27; ++index) {
    const int offset[3] = {index % 3 - 1, (index / 3) % 3 - 1, index / 9 - 1};
    for (int axis = 0; axis < 3; ++axis) shifts_[index][axis] = offset[axis] * length[axis];
  }

  row_offsets_.assign(n + 1, 0);
  first_.clear();
  second_.clear();
  shift_index_.clear();
  std::vector<std::pair<int32_t, uint8_t>> row;
  for (int32_t i = 0; i < n; ++i) {
    row.clear();
    const std::array<int, 3> ci = grid.Coordinates(positions[i], box);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          std::array<int, 3> cj = {ci[0] + dx, ci[1] + dy, ci[2] + dz};
          int image[3] = {0, 0, 0};  // how many box lengths the neighbour cell was wrapped
          bool outside = false;
          for (int axis = 0; axis < 3; ++axis) {
            if (cj[axis] < 0 || cj[axis] >= grid.count[axis]) {
              if (!grid.periodic[axis]) {
                outside = true;
                break;
              }
              image[axis] = cj[axis] < 0 ? -1 : 1;
              cj[axis] -= image[axis] * grid.count[axis];
            }
          }
          if (outside) continue;
          const int64_t cell = grid.Index(cj);
          // The image of j next to i sits at x_j + image * L, so the separation is
          // x_i - x_j - shift with shift = image * L.
          const uint8_t shift_index =
              static_cast<uint8_t>((image[0] + 1) + 3 * (image[1] + 1) + 9 * (image[2] + 1));
          for (int64_t k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
            const int32_t j = cell_members[k];
            if (j <= i) continue;
            if (!pairable[i] && !pairable[j]) continue;
            const Eigen::Vector3d separation = positions[i] - positions[j] - shifts_[shift_index];
            const double reach = radii[i] + radii[j] + skin;
            if (separation.squaredNorm() < reach * reach) row.emplace_back(j, shift_index);
          }
        }
      }
    }
    // Sorted rows make the pair order a function of the configuration alone.
    std::sort(row.begin(), row.end());
    for (const auto& [j, shift_index] : row) {
      first_.push_back(i);
      second_.push_back(j);
      shift_index_.push_back(shift_index);
    }
    row_offsets_[i + 1] = static_cast<int64_t>(second_.size());
  }

  transposed_offsets_.assign(n + 1, 0);
  for (int32_t j : second_) ++transposed_offsets_[j + 1];
  std::partial_sum(transposed_offsets_.begin(), transposed_offsets_.end(),
                   transposed_offsets_.begin());
  transposed_pairs_.resize(second_.size());
  std::vector<int64_t> fill(transposed_offsets_.begin(), transposed_offsets_.end() - 1);
  for (int64_t pair = 0; pair < pair_count(); ++pair) {
    transposed_pairs_[fill[second_[pair]]++] = pair;
  }
  reference_positions_ = positions;
}

bool VerletList::NeedsRebuild(const std::vector<Eigen::Vector3d>& positions) const {
  if (positions.size() != reference_positions_.size()) return true;
  const double limit_sq = 0.25 * skin_ * skin_;
  for (size_t i = 0; i < positions.size(); ++i) {
    if ((positions[i] - reference_positions_[i]).squaredNorm() > limit_sq) return true;
  }
  return false;
}

}  // namespace granular
