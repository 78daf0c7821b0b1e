#pragma once
/*! \file particle_scoring.hpp
 *  Inside the core: the per-particle loop of BeaconLikelihood::accumulate, shared by its two
 *  kernels, the portable one (beacon_likelihood.cpp) and the AVX2 one
 *  (particle_scoring_avx2.cpp, eight particles across the lanes). Both take every particle
 *  through the same operations in the same order, without contracted multiply-adds, and so
 *  give the same bits.
 *
 *  Each particle's homography is built in double precision, moved to the beacons' centre and
 *  then rounded to single precision, in which the projections, the distances and the costs
 *  are taken: eight lanes instead of four, and the error stays below 1e-3 px (the robust
 *  cost's scale is 1 px; ParticleScoringPrecision.SinglePrecisionCostsMatchDoublePrecision).
 *  The nearest light is found exactly either way, and its distance is always taken from the
 *  field's single-precision coordinates, so whichever path found it (the memo, the coarse
 *  lists) gives the same bits.
 */

#include <cmath>
#include <cstdint>

#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/fast_sincos.hpp"

// The AVX2 kernel needs GCC's or clang's target attribute and x86-64 intrinsics.
#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define BEACON_LANDING_HAS_AVX2_KERNEL 1
#else
#define BEACON_LANDING_HAS_AVX2_KERNEL 0
#endif

namespace beacon_landing {
namespace scoring {

// A beacon closer to the camera plane than this is treated as behind it: the projection of a
// point at the camera's own depth is numerically meaningless.
constexpr double kMinDepthM = 0.2;

inline float robustCost(float d, float p, float q) { return q == 1.0f ? d / (d + p) : d / std::pow(d + p, q); }

// sin and cos by their series: the offsets stay within kMaxAttitudeOffsetRad, where the error is
// below 1e-7, and a particle then needs no trigonometric call for its attitude.
inline double smallSin(double a) { return a * (1.0 - a * a * (1.0 / 6.0)); }
inline double smallCos(double a) {
  const double a2 = a * a;
  return 1.0 - a2 * (0.5 - a2 * (1.0 / 24.0));
}

// Bits set in a word. The generic x86-64 target has no popcnt instruction, and the builtin's
// library call cost more than this.
inline int bitCount(std::uint64_t x) {
  x -= (x >> 1) & 0x5555555555555555ull;
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<int>((x * 0x0101010101010101ull) >> 56);
}

/*! The homography of one particle, row-major into \p h (element e at h[e * stride]: the AVX2
 *  kernel writes four particles' side by side): h * (bx, by, 1) is the camera point
 *  of beacon (bx, by, 0), K R_bc^T (R^T Rz(-yaw) (b - T) - t_bc), R = Ry(pitch + pitch offset)
 *  Rx(roll + roll offset), the angles' sines and cosines by the addition theorems.
 *  M = R^T Rz(-yaw) [e1 e2 -T] is written out (its zeros skipped): one 3x3 product, not three. */
inline void particleHomography(const BeaconLikelihood::ProjectionBasis& basis, double x, double y, double z,
                               double yaw, double roll_offset, double pitch_offset, double* h,
                               int stride = 1) {
  const SinCos yaw_sc = fastSinCos(yaw);
  const double c = yaw_sc.cos, s = yaw_sc.sin;
  const double gx = -(c * x + s * y), gy = s * x - c * y;
  const double cro = smallCos(roll_offset), sro = smallSin(roll_offset);
  const double cpo = smallCos(pitch_offset), spo = smallSin(pitch_offset);
  const SinCos& roll = basis.roll;
  const SinCos& pitch = basis.pitch;
  const double cr = roll.cos * cro - roll.sin * sro, sr = roll.sin * cro + roll.cos * sro;
  const double cp = pitch.cos * cpo - pitch.sin * spo, sp = pitch.sin * cpo + pitch.cos * spo;
  // R^T = [cp 0 -sp; sp*sr cr cp*sr; sp*cr -sr cp*cr]
  const double spsr = sp * sr, spcr = sp * cr, cpsr = cp * sr, cpcr = cp * cr;
  const double m[9] = {c * cp,           s * cp,           gx * cp + z * sp,
                       c * spsr - s * cr, s * spsr + c * cr, gx * spsr + gy * cr - z * cpsr,
                       c * spcr + s * sr, s * spcr - c * sr, gx * spcr - gy * sr - z * cpcr};
  const double* k = basis.k_camera;
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) {
      const double e = k[3 * r] * m[col] + k[3 * r + 1] * m[3 + col] + k[3 * r + 2] * m[6 + col];
      h[stride * (3 * r + col)] = col == 2 ? e - basis.k_camera_offset[r] : e;
    }
  }
}

/*! particleHomography()'s \p h for beacons given less the centre (\p centre_x, \p centre_y):
 *  h * (b - c, 1) = h * (b, 1). Shifted in double, the matrix then keeps no large offset that
 *  single precision would round (a runway frame may sit far from the beacons). */
inline void centreHomography(double centre_x, double centre_y, double* h, int stride = 1) {
  for (int r = 0; r < 3; ++r) {
    double* row = h + stride * 3 * r;
    row[2 * stride] = row[0] * centre_x + row[stride] * centre_y + row[2 * stride];
  }
}

/*! The per-frame constants of the loop, in single precision, as both kernels round them. */
struct SingleConstants {
  float cap_sq;     // an unseen beacon's squared distance: sqrt(cap * cap) == cap, its cost the cap's
  float radius_sq;  // a beacon this close to its light claims it
  float p, q;       // the robust cost's shape
  float min_depth;  // kMinDepthM
};
inline SingleConstants singleConstants(const NearestLightField& field, const LikelihoodParameters& lp) {
  const float cap = static_cast<float>(field.cap());
  return {cap * cap, static_cast<float>(lp.match_radius_px * lp.match_radius_px), static_cast<float>(lp.p_px),
          static_cast<float>(lp.q), static_cast<float>(kMinDepthM)};
}

/*! CameraModel::idealIsInImage() in single precision (as the AVX2 kernel's lanes take it). */
inline bool idealIsInImage(const CameraModel::VisibilityGrid& grid, float u, float v) {
  const float gx = (u - static_cast<float>(grid.origin_u)) * static_cast<float>(grid.inv_cell);
  const float gy = (v - static_cast<float>(grid.origin_v)) * static_cast<float>(grid.inv_cell);
  // Compared before the cast, which is undefined beyond int's range; NaN fails every comparison.
  if (!(gx >= 0.0f && gy >= 0.0f && gx < static_cast<float>(grid.cols) && gy < static_cast<float>(grid.rows)))
    return false;
  return grid.cells[static_cast<int>(gy) * grid.cols + static_cast<int>(gx)] != 0;
}

/*! The squared distance from (\p u, \p v) to light \p *light of \p lights (u, v pairs), or the
 *  cap's square, with \p *light set to -1, when there is none or it lies beyond the cap. */
inline float squaredDistanceToLight(const float* lights, float cap_sq, float u, float v, int* light) {
  if (*light < 0) return cap_sq;
  const float du = lights[2 * *light] - u, dv = lights[2 * *light + 1] - v;
  const float d_sq = du * du + dv * dv;
  if (d_sq < cap_sq) return d_sq;
  *light = -1;
  return cap_sq;
}

/*! Everything the per-particle loop reads besides the particles. */
struct ScoringInputs {
  const BeaconLikelihood::ProjectionBasis* basis;
  const CameraModel* camera;
  const NearestLightField* field;
  const LikelihoodParameters* parameters;
  double centre_x, centre_y;         // the beacons' centre
  const float *beacon_u, *beacon_v;  // the beacons less their centre
  int beacon_count;
};

#if BEACON_LANDING_HAS_AVX2_KERNEL
/*! Whether the CPU runs the AVX2 kernel. */
bool avx2Supported();
/*! The AVX2 kernel; call it only when avx2Supported(). */
void scoreParticlesAvx2(const ScoringInputs& inputs, ParticleSet* particles);
#endif

}  // namespace scoring
}  // namespace beacon_landing
