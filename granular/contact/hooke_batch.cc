#include "granular/contact/hooke_batch.h"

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

int32_t FindTouchingPairs(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                          const TouchingPairs& out, int32_t count) {
  return FindTouchingPairsAvx512(list, pair_begin, pair_end, out, count);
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
