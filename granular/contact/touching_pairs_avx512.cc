// The touching test of hooke_batch.h (FindTouchingPairs) for AVX-512: eight list pairs per
// step, gathered, tested and compacted in registers. Compiled with its own -m flags (BUILD);
// called only where the CPU runs them (hooke_batch.cc). Plain arrays and intrinsics only, for
// the reason hooke_batch_body.inc gives.
#include <immintrin.h>

#include "granular/contact/hooke_batch.h"

namespace granular {
namespace {

[[gnu::always_inline]] inline __m256i Times3(__m256i v) {
  return _mm256_add_epi32(_mm256_add_epi32(v, v), v);
}

}  // namespace

int32_t FindTouchingPairsAvx512(const PairListView& list, int64_t pair_begin, int64_t pair_end,
                                const TouchingPairs& out, int32_t count) {
  constexpr uint64_t kLowBitPerByte = 0x0101010101010101ULL;
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __m256i materials = _mm256_set1_epi32(list.material_count);
  int64_t pair = pair_begin;
  for (; pair + 8 <= pair_end; pair += 8) {
    const __m256i first = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(list.first + pair));
    const __m256i second =
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(list.second + pair));
    const __m256i image = _mm256_cvtepu8_epi32(
        _mm_loadl_epi64(reinterpret_cast<const __m128i*>(list.shift_index + pair)));
    const __m256i first3 = Times3(first);
    const __m256i second3 = Times3(second);
    const __m256i image3 = Times3(image);
    const double* p = list.position;
    const double* s = list.shifts;
    const __m512d x = _mm512_sub_pd(_mm512_sub_pd(_mm512_i32gather_pd(first3, p, 8),
                                                  _mm512_i32gather_pd(second3, p, 8)),
                                    _mm512_i32gather_pd(image3, s, 8));
    const __m512d y = _mm512_sub_pd(_mm512_sub_pd(_mm512_i32gather_pd(first3, p + 1, 8),
                                                  _mm512_i32gather_pd(second3, p + 1, 8)),
                                    _mm512_i32gather_pd(image3, s + 1, 8));
    const __m512d z = _mm512_sub_pd(_mm512_sub_pd(_mm512_i32gather_pd(first3, p + 2, 8),
                                                  _mm512_i32gather_pd(second3, p + 2, 8)),
                                    _mm512_i32gather_pd(image3, s + 2, 8));
    const __m512d contact_distance = _mm512_add_pd(_mm512_i32gather_pd(first, list.radius, 8),
                                                   _mm512_i32gather_pd(second, list.radius, 8));
    const __m512d distance_sq =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(x, x), _mm512_mul_pd(y, y)),
                      _mm512_mul_pd(z, z));
    // !(d^2 >= c^2): a NaN distance counts as touching, as in the pair loop.
    const __mmask8 touching = _mm512_cmp_pd_mask(
        distance_sq, _mm512_mul_pd(contact_distance, contact_distance), _CMP_NGE_UQ);

    uint64_t was_bytes;
    __builtin_memcpy(&was_bytes, list.touching + pair, 8);
    const unsigned ended = static_cast<unsigned>(_pext_u64(was_bytes, kLowBitPerByte)) &
                           ~static_cast<unsigned>(touching) & 0xffu;
    if (__builtin_expect(ended != 0, 0)) {
      for (int l = 0; l < 8; ++l) {
        if (ended & (1u << l)) {
          for (int c = 0; c < 6; ++c) list.histories[6 * (pair + l) + c] = 0.0;
        }
      }
    }
    const uint64_t now_bytes = _pdep_u64(touching, kLowBitPerByte);
    __builtin_memcpy(list.touching + pair, &now_bytes, 8);

    // Register compression, then a full-width store: the output holds 8 spare entries, and
    // compress-to-memory is microcoded (slow) on some cores.
    const __m256i material_first = _mm256_i32gather_epi32(list.material, first, 4);
    const __m256i material_second = _mm256_i32gather_epi32(list.material, second, 4);
    const __m256i coefficients =
        _mm256_add_epi32(_mm256_mullo_epi32(material_first, materials), material_second);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.first + count),
                        _mm256_maskz_compress_epi32(touching, first));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.second + count),
                        _mm256_maskz_compress_epi32(touching, second));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.coefficients + count),
                        _mm256_maskz_compress_epi32(touching, coefficients));
    _mm512_storeu_si512(out.pair + count,
                        _mm512_maskz_compress_epi64(
                            touching, _mm512_add_epi64(_mm512_set1_epi64(pair), lane)));
    _mm512_storeu_pd(out.separation[0] + count, _mm512_maskz_compress_pd(touching, x));
    _mm512_storeu_pd(out.separation[1] + count, _mm512_maskz_compress_pd(touching, y));
    _mm512_storeu_pd(out.separation[2] + count, _mm512_maskz_compress_pd(touching, z));
    _mm512_storeu_pd(out.distance_sq + count, _mm512_maskz_compress_pd(touching, distance_sq));
    count += __builtin_popcount(touching);
  }
  // The tail through the scalar test (hooke_batch.cc, built for the baseline instruction set).
  return FindTouchingPairsScalar(list, pair, pair_end, out, count);
}

}  // namespace granular
