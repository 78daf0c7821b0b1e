#pragma once
/*! \file fast_exp.hpp
 *  exp() of the particles' log weights less their maximum, inline and branch-free: libm's exp is
 *  a call per particle that no loop can vectorise, and it was a tenth of the update's
 *  non-likelihood time at 100000 particles. Cody-Waite reduction by ln 2 in two parts and the
 *  Taylor polynomial of degree 13 on |r| <= ln 2 / 2: within 1 ulp of libm (test_fast_exp).
 *  Only bit operations on 64-bit lanes, so loops over arrays vectorise (vector_clones.hpp).
 */

#include <cstdint>
#include <cstring>

namespace beacon_landing {

/*! e^x for -708 <= x <= 1 (the weights' use: x <= 0, a hair above from rounding); 0 below
 *  -708, where e^x would soon no longer be a normal number, and for NaN or infinities. */
inline double fastExpNonPositive(double x) {
  constexpr double kLog2e = 1.44269504088896340736;
  // ln 2 = kLn2High + kLn2Low; kLn2High holds few enough bits that n * kLn2High is exact.
  constexpr double kLn2High = 6.93147180369123816490e-01;
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  // Adding 1.5 * 2^52 rounds to the nearest integer and leaves it in the low mantissa bits.
  constexpr double kRoundingShift = 6755399441055744.0;
  // In range: 0 <= x <= 1 (bit patterns up to 1.0's) or -708 <= x < 0 (from -0.0's pattern up
  // to -708's); NaN, infinities and the rest are not. Integer comparisons and a mask, not a
  // branch: a comparison of doubles would keep the loops around this from vectorising.
  constexpr std::uint64_t kOneBits = 0x3FF0000000000000ull, kSignBit = 0x8000000000000000ull;
  constexpr std::uint64_t kLowestBits = 0xC086200000000000ull;  // -708.0
  std::uint64_t x_bits;
  std::memcpy(&x_bits, &x, sizeof x_bits);
  const std::uint64_t in_range = 0 - static_cast<std::uint64_t>((x_bits <= kOneBits) |
                                                                 (x_bits - kSignBit <= kLowestBits - kSignBit));
  const std::uint64_t a_bits = x_bits & in_range;
  double a;
  std::memcpy(&a, &a_bits, sizeof a);
  const double shifted = a * kLog2e + kRoundingShift;
  const double n = shifted - kRoundingShift;
  std::int64_t shifted_bits, shift_bits;
  std::memcpy(&shifted_bits, &shifted, sizeof shifted_bits);
  std::memcpy(&shift_bits, &kRoundingShift, sizeof shift_bits);
  const double r = (a - n * kLn2High) - n * kLn2Low;
  // 1/k! for k = 13 down to 0, by Horner's rule.
  constexpr double kInverseFactorial[14] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                            1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,
                                            1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,        0.5,
                                            1.0,                1.0};
  double p = kInverseFactorial[0];
  for (int k = 1; k < 14; ++k) p = p * r + kInverseFactorial[k];
  // 2^n from its exponent bits: n lies in [-1022, 0].
  const std::int64_t scale_bits = (shifted_bits - shift_bits + 1023) << 52;
  double scale;
  std::memcpy(&scale, &scale_bits, sizeof scale);
  const double result = p * scale;
  std::uint64_t result_bits;
  std::memcpy(&result_bits, &result, sizeof result_bits);
  result_bits &= in_range;
  double masked;
  std::memcpy(&masked, &result_bits, sizeof masked);
  return masked;
}

}  // namespace beacon_landing
