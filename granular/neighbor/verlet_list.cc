#include "granular/neighbor/verlet_list.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "granular/common/check.h"
#include "granular/common/thread_team.h"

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

namespace {

// Particles sorted into a CellGrid (counting sort): the members of cell c are
// members[start[c] .. start[c + 1]).
struct CellIndex {
  std::vector<int64_t> start;
  std::vector<int32_t> members;
};

// Sorts the particles of `subset` into the grid's cells.
CellIndex SortIntoCells(const CellGrid& grid, const PeriodicBox& box,
                        const std::vector<Eigen::Vector3d>& positions,
                        const std::vector<int32_t>& subset) {
  CellIndex index;
  std::vector<int64_t> cell_of(subset.size());
  index.start.assign(grid.Total() + 1, 0);
  for (size_t k = 0; k < subset.size(); ++k) {
    cell_of[k] = grid.Index(grid.Coordinates(positions[subset[k]], box));
    ++index.start[cell_of[k] + 1];
  }
  std::partial_sum(index.start.begin(), index.start.end(), index.start.begin());
  index.members.resize(subset.size());
  std::vector<int64_t> fill(index.start.begin(), index.start.end() - 1);
  for (size_t k = 0; k < subset.size(); ++k) index.members[fill[cell_of[k]]++] = subset[k];
  return index;
}

// Calls visit(j, shift_index) for every particle j of the cells within `half_width[axis]` cells
// of cell `ci` (wrapped across periodic axes, with the image of j's cell; cells beyond a
// non-periodic axis do not exist). shift_index encodes the image as in shifts_: the image of j
// next to i sits at x_j + shift, so the separation is x_i - x_j - shift. Each cell is visited
// once as long as 2 half_width + 1 <= count along periodic axes.
template <typename Visit>
void ForNeighbourCells(const CellGrid& grid, const CellIndex& cells, const std::array<int, 3>& ci,
                       const std::array<int, 3>& half_width, Visit&& visit) {
  for (int dz = -half_width[2]; dz <= half_width[2]; ++dz) {
    for (int dy = -half_width[1]; dy <= half_width[1]; ++dy) {
      for (int dx = -half_width[0]; dx <= half_width[0]; ++dx) {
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
        const uint8_t shift_index =
            static_cast<uint8_t>((image[0] + 1) + 3 * (image[1] + 1) + 9 * (image[2] + 1));
        for (int64_t k = cells.start[cell]; k < cells.start[cell + 1]; ++k) {
          visit(cells.members[k], shift_index);
        }
      }
    }
  }
}

// The shift index of the opposite image (the pair seen from its other member).
inline uint8_t OppositeShift(uint8_t shift_index) { return static_cast<uint8_t>(26 - shift_index); }

}  // namespace

void VerletList::Build(const std::vector<Eigen::Vector3d>& positions,
                       const std::vector<double>& radii, const std::vector<uint8_t>& pairable,
                       const PeriodicBox& box, double skin) {
  const int32_t n = static_cast<int32_t>(positions.size());
  skin_ = skin;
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
  if (!BuildTwoLevel(positions, radii, pairable, box)) BuildOneGrid(positions, radii, pairable, box);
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

void VerletList::BuildOneGrid(const std::vector<Eigen::Vector3d>& positions,
                              const std::vector<double>& radii,
                              const std::vector<uint8_t>& pairable, const PeriodicBox& box) {
  const int32_t n = static_cast<int32_t>(positions.size());
  double max_radius = 0.0;
  for (double r : radii) max_radius = std::max(max_radius, r);
  cell_size_ = 2.0 * max_radius + skin_;
  const CellGrid grid(box, cell_size_, n);
  for (int axis = 0; axis < 3; ++axis) {
    // With fewer than 3 cells a periodic pair could be found through two images.
    GRANULAR_CHECK(!box.periodic[axis] || grid.count[axis] >= 3,
                   "periodic box must be at least 3 interaction ranges long");
  }
  std::vector<int32_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  const CellIndex cells = SortIntoCells(grid, box, positions, all);
  // Each row is found and sorted on its own, so threads build contiguous ranges of rows into
  // their own buffers; joined in row order they are the serial build's list, bit for bit.
  struct RowRange {
    std::vector<int32_t> second;
    std::vector<uint8_t> shift_index;
    std::vector<int64_t> row_end;  // within the range, per row
  };
  std::vector<RowRange> ranges;
#pragma omp parallel
  {
    const ThreadTeamPlace place = CurrentThreadTeamPlace();
    const int threads = place.threads, thread = place.thread;
#pragma omp single
    ranges.resize(threads);
    const int32_t begin = static_cast<int32_t>(int64_t{n} * thread / threads);
    const int32_t end = static_cast<int32_t>(int64_t{n} * (thread + 1) / threads);
    RowRange& range = ranges[thread];
    range.row_end.reserve(end - begin);
    std::vector<std::pair<int32_t, uint8_t>> row;
    for (int32_t i = begin; i < end; ++i) {
      row.clear();
      ForNeighbourCells(grid, cells, grid.Coordinates(positions[i], box), {1, 1, 1},
                        [&](int32_t j, uint8_t shift_index) {
                          if (j <= i || (!pairable[i] && !pairable[j])) return;
                          const Eigen::Vector3d separation =
                              positions[i] - positions[j] - shifts_[shift_index];
                          const double reach = radii[i] + radii[j] + skin_;
                          if (separation.squaredNorm() < reach * reach) {
                            row.emplace_back(j, shift_index);
                          }
                        });
      SortRow(&row);
      for (const auto& [j, shift_index] : row) {
        range.second.push_back(j);
        range.shift_index.push_back(shift_index);
      }
      range.row_end.push_back(static_cast<int64_t>(range.second.size()));
    }
  }
  std::vector<int64_t> range_start(ranges.size() + 1, 0);
  for (size_t t = 0; t < ranges.size(); ++t) {
    range_start[t + 1] = range_start[t] + static_cast<int64_t>(ranges[t].second.size());
  }
  first_.resize(range_start.back());
  second_.resize(range_start.back());
  shift_index_.resize(range_start.back());
  const int range_count = static_cast<int>(ranges.size());
#pragma omp parallel for schedule(static, 1)
  for (int t = 0; t < range_count; ++t) {
    const int32_t begin = static_cast<int32_t>(int64_t{n} * t / range_count);
    const RowRange& range = ranges[t];
    std::copy(range.second.begin(), range.second.end(), second_.begin() + range_start[t]);
    std::copy(range.shift_index.begin(), range.shift_index.end(),
              shift_index_.begin() + range_start[t]);
    int64_t pair = range_start[t];
    for (size_t k = 0; k < range.row_end.size(); ++k) {
      const int32_t i = begin + static_cast<int32_t>(k);
      row_offsets_[i + 1] = range_start[t] + range.row_end[k];
      for (; pair < row_offsets_[i + 1]; ++pair) first_[pair] = i;
    }
  }
}

bool VerletList::BuildTwoLevel(const std::vector<Eigen::Vector3d>& positions,
                               const std::vector<double>& radii,
                               const std::vector<uint8_t>& pairable, const PeriodicBox& box) {
  const int32_t n = static_cast<int32_t>(positions.size());
  if (n < 2) return false;
  std::vector<double> sorted = radii;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double small_limit = kLargeRadiusRatio * sorted[n / 2];
  std::vector<int32_t> small, large;
  double small_max = 0.0, large_max = 0.0;
  for (int32_t i = 0; i < n; ++i) {
    if (radii[i] > small_limit) {
      large.push_back(i);
      large_max = std::max(large_max, radii[i]);
    } else {
      small.push_back(i);
      small_max = std::max(small_max, radii[i]);
    }
  }
  if (large.empty() || small.empty()) return false;
  const CellGrid fine(box, 2.0 * small_max + skin_, n);
  const CellGrid coarse(box, 2.0 * large_max + skin_, n);
  // A large particle scans the fine cells within its reach of the small ones.
  std::array<int, 3> reach_cells = {0, 0, 0};
  for (int axis = 0; axis < 3; ++axis) {
    reach_cells[axis] = static_cast<int>(
        std::ceil((large_max + small_max + skin_) / fine.CellLength(axis, box)));
    // Where a periodic axis is too short for the scan (or for the coarse grid) to meet every
    // cell once, the one-grid build applies (it has its own length check).
    if (box.periodic[axis] && (2 * reach_cells[axis] + 1 > fine.count[axis] ||
                               coarse.count[axis] < 3 || fine.count[axis] < 3)) {
      return false;
    }
  }
  cell_size_ = fine.size;
  const CellIndex small_cells = SortIntoCells(fine, box, positions, small);
  const CellIndex large_cells = SortIntoCells(coarse, box, positions, large);
  std::vector<std::vector<std::pair<int32_t, uint8_t>>> rows(n);
  auto keep = [&](int32_t i, int32_t j, uint8_t shift_index) {
    if (!pairable[i] && !pairable[j]) return;
    const Eigen::Vector3d separation = positions[i] - positions[j] - shifts_[shift_index];
    const double reach = radii[i] + radii[j] + skin_;
    if (separation.squaredNorm() >= reach * reach) return;
    // Stored under the member that comes first in memory order.
    if (i < j) {
      rows[i].emplace_back(j, shift_index);
    } else {
      rows[j].emplace_back(i, OppositeShift(shift_index));
    }
  };
  for (const int32_t i : small) {
    ForNeighbourCells(fine, small_cells, fine.Coordinates(positions[i], box), {1, 1, 1},
                      [&](int32_t j, uint8_t shift_index) {
                        if (j > i) keep(i, j, shift_index);
                      });
  }
  for (const int32_t i : large) {
    ForNeighbourCells(coarse, large_cells, coarse.Coordinates(positions[i], box), {1, 1, 1},
                      [&](int32_t j, uint8_t shift_index) {
                        if (j > i) keep(i, j, shift_index);
                      });
    std::array<int, 3> own_reach;
    for (int axis = 0; axis < 3; ++axis) {
      own_reach[axis] = static_cast<int>(
          std::ceil((radii[i] + small_max + skin_) / fine.CellLength(axis, box)));
    }
    ForNeighbourCells(fine, small_cells, fine.Coordinates(positions[i], box), own_reach,
                      [&](int32_t j, uint8_t shift_index) { keep(i, j, shift_index); });
  }
  for (int32_t i = 0; i < n; ++i) AppendRow(i, &rows[i]);
  return true;
}

void VerletList::SortRow(std::vector<std::pair<int32_t, uint8_t>>* row) {
  // Sorted rows make the pair order a function of the configuration alone.
  std::sort(row->begin(), row->end());
}

int64_t VerletList::FindPair(int32_t i, int32_t j) const {
  const auto row_first = second_.begin() + row_offsets_[i];
  const auto row_last = second_.begin() + row_offsets_[i + 1];
  const auto it = std::lower_bound(row_first, row_last, j);
  return it != row_last && *it == j ? static_cast<int64_t>(it - second_.begin()) : -1;
}

void VerletList::AppendRow(int32_t i, std::vector<std::pair<int32_t, uint8_t>>* row) {
  SortRow(row);
  for (const auto& [j, shift_index] : *row) {
    first_.push_back(i);
    second_.push_back(j);
    shift_index_.push_back(shift_index);
  }
  row_offsets_[i + 1] = static_cast<int64_t>(second_.size());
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
