#include "granular/contact/hooke_batch.h"

#include "granular/contact/pair_parameters.h"

namespace granular {

// Defined in hooke_batch_{sse2,avx2,avx512}.cc, each built for its instruction set.
void HookeBatchSse2(const HookeBatchCoefficients*, const HookeBatchParticles&, double*, double,
                    const HookeBatchContacts&);
void HookeBatchAvx2(const HookeBatchCoefficients*, const HookeBatchParticles&, double*, double,
                    const HookeBatchContacts&);
void HookeBatchAvx512(const HookeBatchCoefficients*, const HookeBatchParticles&, double*, double,
                      const HookeBatchContacts&);
// touching_pairs_avx512.cc
int32_t FindTouchingPairsAvx512(const PairListView&, int64_t, int64_t, const TouchingPairs&,
                                int32_t);

namespace {

bool CpuRuns(HookeBatchIsa isa) {
  switch (isa) {
    case HookeBatchIsa::kAvx512:
      return __builtin_cpu_supports("avx512f");
    case HookeBatchIsa::kAvx2:
      return __builtin_cpu_supports("avx2");
    default:
      return true;  // SSE2 is part of x86-64
  }
}

}  // namespace

bool VectorTouchingTestAvailable() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
         __builtin_cpu_supports("bmi2");
}

int32_t FindTouchingPairsScalar(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                                const TouchingPairs& out, int32_t count) {
  for (int64_t pair = pair_begin; pair < pair_end; ++pair) {
    const int32_t i = list.first[pair];
    const int32_t j = list.second[pair];
    const double* shift = list.shifts + 3 * list.shift_index[pair];
    const double* position_i = list.position + 3 * static_cast<int64_t>(i);
    const double* position_j = list.position + 3 * static_cast<int64_t>(j);
    // Eigen's p_i - p_j - shift and squaredNorm, term by term.
    const double x = (position_i[0] - position_j[0]) - shift[0];
    const double y = (position_i[1] - position_j[1]) - shift[1];
    const double z = (position_i[2] - position_j[2]) - shift[2];
    const double contact_distance = list.radius[i] + list.radius[j];
    const double distance_sq = (x * x + y * y) + z * z;
    // Branch-free: about half the listed pairs touch, in no pattern a predictor can learn, so
    // every pair is written at the end of the output and only touching ones are kept. A NaN
    // distance counts as touching, as in the scalar pair loop (the guard then reports it).
    const bool touching = !(distance_sq >= contact_distance * contact_distance);
    if (list.touching[pair] && !touching) {
      for (int c = 0; c < 6; ++c) list.histories[6 * pair + c] = 0.0;
    }
    list.touching[pair] = touching;
    out.first[count] = i;
    out.second[count] = j;
    out.pair[count] = pair;
    out.coefficients[count] = list.material[i] * list.material_count + list.material[j];
    out.separation[0][count] = x;
    out.separation[1][count] = y;
    out.separation[2][count] = z;
    out.distance_sq[count] = distance_sq;
    count += touching;
  }
  return count;
}

int32_t FindTouchingPairs(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                          const TouchingPairs& out, int32_t count) {
  static const bool vectorised = VectorTouchingTestAvailable();
  return vectorised ? FindTouchingPairsAvx512(list, pair_begin, pair_end, out, count)
                    : FindTouchingPairsScalar(list, pair_begin, pair_end, out, count);
}

HookeBatchCoefficients ToHookeBatchCoefficients(const PairParameters& params) {
  HookeBatchCoefficients c;
  c.normal_stiffness = params.normal_stiffness;
  c.tangential_stiffness = params.tangential_stiffness;
  c.tangential_damping = params.tangential_damping;
  c.sliding_friction = params.sliding_friction;
  c.absolute_normal_damping = params.absolute_normal_damping;
  c.restitution_damping_factor = params.restitution_damping_factor;
  const bool rolling =
      params.rolling_model == RollingModel::kEpsd2 && params.rolling_friction > 0.0;
  c.rolling_friction = rolling ? params.rolling_friction : 0.0;
  // Associated as RollingResistanceTorque's 2.25 k_n mu_r mu_r R* R*.
  c.rolling_stiffness_factor =
      rolling ? 2.25 * params.normal_stiffness * params.rolling_friction * params.rolling_friction
              : 0.0;
  return c;
}

bool HookeBatchSupports(const PairParameters& params) {
  const bool damping_known =
      params.absolute_normal_damping >= 0.0 || params.restitution_damping_factor >= 0.0;
  return damping_known && params.rolling_model != RollingModel::kConstantTorque;
}

HookeBatchIsa ResolveHookeBatchIsa(HookeBatchIsa requested) {
  if (requested != HookeBatchIsa::kAuto) {
    return CpuRuns(requested) ? requested : ResolveHookeBatchIsa(HookeBatchIsa::kAuto);
  }
  if (CpuRuns(HookeBatchIsa::kAvx512)) return HookeBatchIsa::kAvx512;
  if (CpuRuns(HookeBatchIsa::kAvx2)) return HookeBatchIsa::kAvx2;
  return HookeBatchIsa::kSse2;
}

const char* HookeBatchIsaName(HookeBatchIsa isa) {
  switch (isa) {
    case HookeBatchIsa::kAvx512:
      return "avx512";
    case HookeBatchIsa::kAvx2:
      return "avx2";
    case HookeBatchIsa::kSse2:
      return "sse2";
    default:
      return "auto";
  }
}

void HookeBatch(HookeBatchIsa isa, const HookeBatchCoefficients* coefficients,
                const HookeBatchParticles& particles, double* histories, double dt,
                const HookeBatchContacts& contacts) {
  switch (isa) {
    case HookeBatchIsa::kAvx512:
      HookeBatchAvx512(coefficients, particles, histories, dt, contacts);
      return;
    case HookeBatchIsa::kAvx2:
      HookeBatchAvx2(coefficients, particles, histories, dt, contacts);
      return;
    default:
      HookeBatchSse2(coefficients, particles, histories, dt, contacts);
      return;
  }
}

}  // namespace granular
