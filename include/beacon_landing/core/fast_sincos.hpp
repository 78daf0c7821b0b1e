#pragma once
/*! \file fast_sincos.hpp
 *  Sine and cosine of one angle together, inline and branch-free: the filter takes about six
 *  per particle per frame, and libm's sincos (a call, with branches on the argument's range) cost
 *  more than the whole motion model around them. Cody-Waite reduction by pi/2 in three parts and
 *  Cephes' minimax polynomials on [-pi/4, pi/4]: within 2.3e-16 of libm for |angle| < 1e5 rad
 *  (test_fast_sincos), ample for angles that are wrapped or small. Only bit operations on 64-bit lanes, so loops
 *  over arrays vectorise with the baseline SSE2 (or NEON) instruction set.
 */

#include <cstdint>
#include <cstring>

namespace beacon_landing {

struct SinCos {
  double sin, cos;
};

inline SinCos fastSinCos(double angle) {
  // pi/2 = kPiHalf1 + kPiHalf2 + kPiHalf3; the first two parts hold few enough bits that
  // n * part is exact for the quadrant counts of the supported range.
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiHalf1 = 2.0 * 7.85398125648498535156e-1;
  constexpr double kPiHalf2 = 2.0 * 3.77489470793079817668e-8;
  constexpr double kPiHalf3 = 2.0 * 2.69515142907905952645e-15;
  // Adding 1.5 * 2^52 rounds to the nearest integer and leaves it in the low mantissa bits.
  constexpr double kRoundingShift = 6755399441055744.0;
  const double shifted = angle * kTwoOverPi + kRoundingShift;
  const double n = shifted - kRoundingShift;
  std::uint64_t quadrant;
  std::memcpy(&quadrant, &shifted, sizeof quadrant);
  const double r = ((angle - n * kPiHalf1) - n * kPiHalf2) - n * kPiHalf3;
  const double z = r * r;
  const double sin_r =
      r + r * z *
              (((((1.58962301576546568060e-10 * z - 2.50507477628578072866e-8) * z + 2.75573136213857245213e-6) * z -
                 1.98412698295895385996e-4) * z + 8.33333333332211858878e-3) * z - 1.66666666666666307295e-1);
  const double cos_r =
      1.0 - 0.5 * z +
      z * z *
          (((((-1.13585365213876817300e-11 * z + 2.08757008419747316778e-9) * z - 2.75573141792967388112e-7) * z +
             2.48015872888517045348e-5) * z - 1.38888888888730564116e-3) * z + 4.16666666666665929218e-2);
  // Quadrant q: sin = (s, c, -s, -c)[q], cos = (c, -s, -c, s)[q], as masks and sign bits.
  std::uint64_t s_bits, c_bits;
  std::memcpy(&s_bits, &sin_r, sizeof s_bits);
  std::memcpy(&c_bits, &cos_r, sizeof c_bits);
  const std::uint64_t swap = 0 - (quadrant & 1u);
  const std::uint64_t sin_bits = ((c_bits & swap) | (s_bits & ~swap)) ^ ((quadrant & 2u) << 62);
  const std::uint64_t cos_bits = ((s_bits & swap) | (c_bits & ~swap)) ^ (((quadrant + 1u) & 2u) << 62);
  SinCos result;
  std::memcpy(&result.sin, &sin_bits, sizeof sin_bits);
  std::memcpy(&result.cos, &cos_bits, sizeof cos_bits);
  return result;
}

}  // namespace beacon_landing
