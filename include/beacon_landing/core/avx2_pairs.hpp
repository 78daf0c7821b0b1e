#pragma once
/*! \file avx2_pairs.hpp
 *  The AVX2 kernels' table reads (particle_scoring_avx2.cpp, fast_random.hpp): eight pairs of
 *  floats, each pair one 8-byte load, spread into eight lanes of their first elements and
 *  eight of their second. Scalar loads put into lanes, not a gather: on the Zen 4 this was
 *  measured on, a gather was slower. Included only where x86-64 intrinsics exist.
 */

#include <immintrin.h>

#include <cstdint>

namespace beacon_landing {
namespace avx2 {

/*! Pairs \p a and \p b of \p table (pair i at table[2 i]) as (a0, a1, b0, b1). */
__attribute__((target("avx2"))) inline __m128 twoPairs(const float* table, std::int32_t a, std::int32_t b) {
  const __m128 low = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(table + 2 * a));
  return _mm_loadh_pi(low, reinterpret_cast<const __m64*>(table + 2 * b));
}

/*! Pairs \p index[0..7] of \p table: lanes 0, 1, 4, 5 and 2, 3, 6, 7 go into two vectors, whose
 *  even elements are then the pairs' first elements in lanes 0 to 7, the odd ones their second. */
__attribute__((target("avx2"))) inline void loadPairs(const float* table, const std::int32_t* index, __m256* first,
                                                      __m256* second) {
  const __m256 lanes_0145 = _mm256_set_m128(twoPairs(table, index[4], index[5]), twoPairs(table, index[0], index[1]));
  const __m256 lanes_2367 = _mm256_set_m128(twoPairs(table, index[6], index[7]), twoPairs(table, index[2], index[3]));
  *first = _mm256_shuffle_ps(lanes_0145, lanes_2367, _MM_SHUFFLE(2, 0, 2, 0));
  *second = _mm256_shuffle_ps(lanes_0145, lanes_2367, _MM_SHUFFLE(3, 1, 3, 1));
}

}  // namespace avx2
}  // namespace beacon_landing
