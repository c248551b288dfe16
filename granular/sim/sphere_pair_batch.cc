// Sphere pairs through the batch contact kernel (hooke_batch.h). Three passes per chunk of
// rows: find the touching pairs (the scalar loop's distance test, unchanged), evaluate them
// several at a time, then scatter forces and torques in pair order, as the scalar row loop
// does; nothing in the first two passes reads a force, so the sums are associated exactly as
// before and the bits do not change.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "granular/sim/dem_system.h"

namespace granular {
namespace {

// Rows per chunk: enough contacts to fill the lanes, few enough that the chunk's arrays stay
// in the first-level cache.
constexpr int32_t kRowsPerChunk = 64;

struct PairBatchScratch {
  std::vector<int32_t> first, second, coefficients;
  std::vector<int64_t> pair;
  std::vector<double> separation[3], distance_sq, force[3], torque_first[3], torque_second[3],
      overlap_ratio;

  void Reserve(size_t size) {
    if (first.size() >= size) return;
    for (auto* v : {&first, &second, &coefficients}) v->resize(size);
    pair.resize(size);
    for (int a = 0; a < 3; ++a) {
      separation[a].resize(size);
      force[a].resize(size);
      torque_first[a].resize(size);
      torque_second[a].resize(size);
    }
    distance_sq.resize(size);
    overlap_ratio.resize(size);
  }
};

}  // namespace

void DemSystem::ChoosePairKernel() {
  const int materials = pairs_.material_count();
  batch_coefficients_.assign(static_cast<size_t>(materials) * materials, {});
  bool batchable = !has_level_set_ && settings_.pair_kernel != PairKernel::kScalar;
  for (int a = 0; a < materials; ++a) {
    for (int b = 0; b < materials; ++b) {
      const PairParameters& params = pairs_.Get(a, b);
      batchable = batchable && HookeBatchSupports(params);
      batch_coefficients_[static_cast<size_t>(a) * materials + b] = ToHookeBatchCoefficients(params);
    }
  }
  batch_pairs_ = batchable;
  HookeBatchIsa requested = HookeBatchIsa::kAuto;
  if (settings_.pair_kernel == PairKernel::kSse2) requested = HookeBatchIsa::kSse2;
  if (settings_.pair_kernel == PairKernel::kAvx2) requested = HookeBatchIsa::kAvx2;
  if (settings_.pair_kernel == PairKernel::kAvx512) requested = HookeBatchIsa::kAvx512;
  batch_isa_ = ResolveHookeBatchIsa(requested);
}

const char* DemSystem::pair_kernel_name() const {
  return batch_pairs_ ? HookeBatchIsaName(batch_isa_) : "scalar";
}

int64_t DemSystem::SpherePairRowsBatched(int32_t block_begin, int32_t block_end, double dt,
                                         double* worst_ratio, int64_t* worst_pair) {
  int64_t touching = 0;
  thread_local PairBatchScratch scratch;
  Particles& p = particles_;
  const int materials = pairs_.material_count();
  HookeBatchParticles particles;
  particles.velocity = p.velocity.data()->data();
  particles.angular_velocity = p.angular_velocity.data()->data();
  particles.radius = p.radius.data();
  particles.inverse_mass = p.inverse_mass.data();
  static_assert(sizeof(ContactHistory) == 6 * sizeof(double),
                "the batch kernel reads ContactHistory as 6 doubles");
  double* histories = pair_history_.data()->tangential_displacement.data();
  PairListView view;
  view.first = list_.first_data();
  view.second = list_.second_data();
  view.shift_index = list_.shift_index_data();
  view.shifts = list_.shifts_data();
  view.position = p.position.data()->data();
  view.radius = p.radius.data();
  view.material = p.material.data();
  view.material_count = materials;
  view.touching = pair_touching_.data();
  view.histories = histories;

  for (int32_t chunk_begin = block_begin; chunk_begin < block_end;
       chunk_begin += kRowsPerChunk) {
    const int32_t chunk_end = std::min(block_end, chunk_begin + kRowsPerChunk);
    // The touching test writes every listed pair once (branch-free), then the padding.
    scratch.Reserve(static_cast<size_t>(list_.row_begin(chunk_end) -
                                        list_.row_begin(chunk_begin)) +
                    kHookeBatchPadding);
    int32_t* out_first = scratch.first.data();
    int32_t* out_second = scratch.second.data();
    int64_t* out_pair = scratch.pair.data();
    TouchingPairs found;
    found.first = out_first;
    found.second = out_second;
    found.pair = out_pair;
    found.coefficients = scratch.coefficients.data();
    for (int a = 0; a < 3; ++a) found.separation[a] = scratch.separation[a].data();
    found.distance_sq = scratch.distance_sq.data();
    const int32_t count = FindTouchingPairs(view, list_.row_begin(chunk_begin),
                                            list_.row_begin(chunk_end), found, 0);
    touching += count;
    if (count == 0) continue;
    // Padding lanes repeat the last contact: valid indices, results never read.
    for (int32_t k = count; k < count + kHookeBatchPadding; ++k) {
      scratch.first[k] = scratch.first[count - 1];
      scratch.second[k] = scratch.second[count - 1];
      scratch.pair[k] = scratch.pair[count - 1];
      scratch.coefficients[k] = scratch.coefficients[count - 1];
      for (int a = 0; a < 3; ++a) scratch.separation[a][k] = scratch.separation[a][count - 1];
      scratch.distance_sq[k] = scratch.distance_sq[count - 1];
    }

    HookeBatchContacts contacts;
    contacts.count = count;
    contacts.first = scratch.first.data();
    contacts.second = scratch.second.data();
    contacts.pair = scratch.pair.data();
    contacts.coefficients = scratch.coefficients.data();
    for (int a = 0; a < 3; ++a) {
      contacts.separation[a] = scratch.separation[a].data();
      contacts.force[a] = scratch.force[a].data();
      contacts.torque_first[a] = scratch.torque_first[a].data();
      contacts.torque_second[a] = scratch.torque_second[a].data();
    }
    contacts.distance_sq = scratch.distance_sq.data();
    contacts.overlap_ratio = scratch.overlap_ratio.data();
    HookeBatch(batch_isa_, batch_coefficients_.data(), particles, histories, dt, contacts);

    // Rows are contiguous in the chunk, so row i's own sums stay in registers.
    Eigen::Vector3d* __restrict force_sum = p.force.data();
    Eigen::Vector3d* __restrict torque_sum = p.torque.data();
    Eigen::Vector3d* __restrict pair_force = pair_force_.data();
    const double* __restrict fx = scratch.force[0].data();
    const double* __restrict fy = scratch.force[1].data();
    const double* __restrict fz = scratch.force[2].data();
    const double* __restrict tix = scratch.torque_first[0].data();
    const double* __restrict tiy = scratch.torque_first[1].data();
    const double* __restrict tiz = scratch.torque_first[2].data();
    const double* __restrict tjx = scratch.torque_second[0].data();
    const double* __restrict tjy = scratch.torque_second[1].data();
    const double* __restrict tjz = scratch.torque_second[2].data();
    const double* __restrict ratios = scratch.overlap_ratio.data();
    double thread_worst = *worst_ratio;
    int64_t thread_worst_pair = *worst_pair;
    int32_t k = 0;
    while (k < count) {
      const int32_t i = out_first[k];
      Eigen::Vector3d force_i = force_sum[i];
      Eigen::Vector3d torque_i = torque_sum[i];
      for (; k < count && out_first[k] == i; ++k) {
        const int64_t pair = out_pair[k];
        const int32_t j = out_second[k];
        const Eigen::Vector3d force(fx[k], fy[k], fz[k]);
        pair_force[pair] = force;
        force_i += force;
        torque_i += Eigen::Vector3d(tix[k], tiy[k], tiz[k]);
        const Eigen::Vector3d torque_j(tjx[k], tjy[k], tjz[k]);
        if (j == i) {  // a periodic self-image (not touching in a valid box; kept exact)
          force_i -= force;
          torque_i += torque_j;
        } else if (j < block_end) {
          force_sum[j] -= force;
          torque_sum[j] += torque_j;
        } else {
          StoreCrossing(pair, force, torque_j);
        }
        if (ratios[k] > thread_worst) {
          thread_worst = ratios[k];
          thread_worst_pair = pair;
        }
      }
      force_sum[i] = force_i;
      torque_sum[i] = torque_i;
    }
    *worst_ratio = thread_worst;
    *worst_pair = thread_worst_pair;
  }
  return touching;
}

}  // namespace granular
