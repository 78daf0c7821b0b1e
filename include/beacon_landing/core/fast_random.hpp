#pragma once
/*! \file fast_random.hpp
 *  The filter draws about eleven normal deviates per particle per frame; std::normal_distribution
 *  over mt19937, or even Box-Muller, costs as much as the whole likelihood. xoshiro256+ and an
 *  inverse-CDF table give four deviates per 64-bit draw: the distribution is the normal one
 *  interpolated between 4096 quantiles (tails cut at 3.4 sigma, variance within 1%), which is
 *  ample for a particle filter's process noise.
 */

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

// gaussians() turns whole draws into deviates eight at a time where the CPU has AVX2.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define BEACON_LANDING_HAS_AVX2_DEVIATES 1
#include <immintrin.h>

#include "beacon_landing/core/avx2_pairs.hpp"
#else
#define BEACON_LANDING_HAS_AVX2_DEVIATES 0
#endif

namespace beacon_landing {

class FastRandom {
 public:
  explicit FastRandom(std::uint64_t seed = 1) { reseed(seed); }

  void reseed(std::uint64_t seed) {
    // splitmix64 spreads any seed (0 included) over the whole state.
    for (auto& s : state_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
    spare_count_ = 0;
  }

  /*! Uniform in [0, 1). */
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /*! Standard normal deviate (see the file comment). */
  double gaussian() {
    if (spare_count_ == 0) {
      spare_bits_ = next();
      spare_count_ = 4;
    }
    const std::uint32_t bits = static_cast<std::uint32_t>(spare_bits_ & 0xFFFFu);
    spare_bits_ >>= 16;
    --spare_count_;
    return deviate(segments(), bits);
  }

  /*! \p count deviates into \p out: the same as \p count calls of gaussian() in a row, but
   *  whole draws at a time, without a branch per deviate. */
  void gaussians(double* out, int count) {
    int k = 0;
    for (; k < count && spare_count_ > 0; ++k) out[k] = gaussian();
    const Segments& q = segments();
#if BEACON_LANDING_HAS_AVX2_DEVIATES
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) {
      // The draws first, into a block, then their deviates in lanes.
      std::uint64_t draws[kBlockDraws];
      while (count - k >= 8) {
        const int pairs = std::min(kBlockDraws, (count - k) / 4) / 2;
        for (int d = 0; d < 2 * pairs; ++d) draws[d] = next();
        deviatesAvx2(q, draws, pairs, out + k);
        k += 8 * pairs;
      }
    }
#endif
    for (; k + 4 <= count; k += 4) {
      const std::uint64_t bits = next();
      for (int j = 0; j < 4; ++j) out[k + j] = deviate(q, static_cast<std::uint32_t>((bits >> (16 * j)) & 0xFFFFu));
    }
    for (; k < count; ++k) out[k] = gaussian();
  }

 private:
  static constexpr int kQuantiles = 4096;
  using Segments = std::array<float, 2 * kQuantiles>;
  static constexpr int kBlockDraws = 64;  // even: the lanes take two draws at a time

  /*! The deviate of 16 random bits: 12 pick the quantile, 4 the point between it and the next. */
  static double deviate(const Segments& segments, std::uint32_t bits) {
    const float* segment = segments.data() + 2 * (bits >> 4);
    const float fraction = (static_cast<float>(bits & 15u) + 0.5f) * (1.0f / 16.0f);
    return segment[0] + fraction * segment[1];
  }

#if BEACON_LANDING_HAS_AVX2_DEVIATES
  /*! deviate() of the sixteen-bit fields of 2 \p pairs draws, in order (the low field of a draw
   *  first, as x86 stores it), by the same operations in lanes: the same bits. A segment is one
   *  8-byte load (avx2_pairs.hpp). */
  __attribute__((target("avx2"))) static void deviatesAvx2(const Segments& segments, const std::uint64_t* draws,
                                                           int pairs, double* out) {
    const float* table = segments.data();
    const __m256i low_bits = _mm256_set1_epi32(15);
    const __m256 half = _mm256_set1_ps(0.5f), sixteenth = _mm256_set1_ps(1.0f / 16.0f);
    for (int p = 0; p < pairs; ++p) {
      const __m256i bits = _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(draws + 2 * p)));
      alignas(32) std::int32_t index[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(index), _mm256_srli_epi32(bits, 4));
      __m256 quantile, step;
      avx2::loadPairs(table, index, &quantile, &step);
      const __m256 fraction =
          _mm256_mul_ps(_mm256_add_ps(_mm256_cvtepi32_ps(_mm256_and_si256(bits, low_bits)), half), sixteenth);
      const __m256 d = _mm256_add_ps(quantile, _mm256_mul_ps(fraction, step));
      _mm256_storeu_pd(out + 8 * p, _mm256_cvtps_pd(_mm256_castps256_ps128(d)));
      _mm256_storeu_pd(out + 8 * p + 4, _mm256_cvtps_pd(_mm256_extractf128_ps(d, 1)));
    }
  }
#endif

  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t next() {
    const std::uint64_t result = state_[0] + state_[3];
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  /*! Quantiles q_k of the standard normal at (k + 0.5) / (kQuantiles + 1), by bisection on
   *  erfc, as the segments (q_k, q_k+1 - q_k). */
  static const Segments& segments() {
    static const Segments table = [] {
      std::array<float, kQuantiles + 1> q{};
      for (int k = 0; k <= kQuantiles; ++k) {
        const double p = (k + 0.5) / (kQuantiles + 1.0);
        double lo = -10.0, hi = 10.0;
        for (int iter = 0; iter < 60; ++iter) {
          const double mid = 0.5 * (lo + hi);
          (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
        }
        q[static_cast<size_t>(k)] = static_cast<float>(0.5 * (lo + hi));
      }
      Segments t{};
      for (size_t k = 0; k < kQuantiles; ++k) {
        t[2 * k] = q[k];
        t[2 * k + 1] = q[k + 1] - q[k];
      }
      return t;
    }();
    return table;
  }

  std::uint64_t state_[4];
  std::uint64_t spare_bits_ = 0;
  int spare_count_ = 0;
};

}  // namespace beacon_landing
