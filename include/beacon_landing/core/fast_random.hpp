#pragma once
/*! \file fast_random.hpp
 *  The filter draws about eleven normal deviates per particle per frame; std::normal_distribution
 *  over mt19937, or even Box-Muller, costs as much as the whole likelihood. xoshiro256+ and an
 *  inverse-CDF table give four deviates per 64-bit draw: the distribution is the normal one
 *  interpolated between 4096 quantiles (tails cut at 3.4 sigma, variance within 1%), which is
 *  ample for a particle filter's process noise.
 */

#include <array>
#include <cmath>
#include <cstdint>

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
    return deviate(quantiles(), bits);
  }

  /*! \p count deviates into \p out: the same as \p count calls of gaussian() in a row, but
   *  whole draws at a time, without a branch per deviate. */
  void gaussians(double* out, int count) {
    int k = 0;
    for (; k < count && spare_count_ > 0; ++k) out[k] = gaussian();
    const std::array<float, kQuantiles + 1>& q = quantiles();
    for (; k + 4 <= count; k += 4) {
      const std::uint64_t bits = next();
      for (int j = 0; j < 4; ++j) out[k + j] = deviate(q, static_cast<std::uint32_t>((bits >> (16 * j)) & 0xFFFFu));
    }
    for (; k < count; ++k) out[k] = gaussian();
  }

 private:
  static constexpr int kQuantiles = 4096;

  /*! The deviate of 16 random bits: 12 pick the quantile, 4 the point between it and the next. */
  static double deviate(const std::array<float, kQuantiles + 1>& q, std::uint32_t bits) {
    const std::uint32_t index = bits >> 4;
    const float fraction = (static_cast<float>(bits & 15u) + 0.5f) * (1.0f / 16.0f);
    return q[index] + fraction * (q[index + 1] - q[index]);
  }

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

  /*! Quantiles of the standard normal at (k + 0.5) / (kQuantiles + 1), by bisection on erfc. */
  static const std::array<float, kQuantiles + 1>& quantiles() {
    static const std::array<float, kQuantiles + 1> table = [] {
      std::array<float, kQuantiles + 1> t{};
      for (int k = 0; k <= kQuantiles; ++k) {
        const double p = (k + 0.5) / (kQuantiles + 1.0);
        double lo = -10.0, hi = 10.0;
        for (int iter = 0; iter < 60; ++iter) {
          const double mid = 0.5 * (lo + hi);
          (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
        }
        t[static_cast<size_t>(k)] = static_cast<float>(0.5 * (lo + hi));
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
