/*! \file particle_scoring_avx2.cpp
 *  The AVX2 kernel of BeaconLikelihood::accumulate: eight particles across the lanes of single
 *  precision, beacon by beacon. Each lane takes its particle through the portable loop's
 *  operations (beacon_likelihood.cpp) in the same order and sums its costs in beacon order, and
 *  AVX2 without FMA contracts nothing, so the bits agree (particle_scoring.hpp). The
 *  projections, the visibility test, the nearest-light queries that a current fine cell of the
 *  memo settles and the robust cost run in the lanes; a lane whose fine cell is stale or
 *  ambiguous asks NearestLightField::nearestSquared() which light is nearest, which also brings
 *  the memo up to date.
 *  The table reads are scalar loads put into lanes, not AVX2 gathers: on the Zen 4 this was
 *  measured on, a gather of four doubles took 2.2 ns, four loads 0.85 ns (avx2_pairs.hpp).
 */

#include "beacon_landing/core/particle_scoring.hpp"

#if BEACON_LANDING_HAS_AVX2_KERNEL

#include <immintrin.h>

#include <algorithm>

#include "beacon_landing/core/avx2_pairs.hpp"
#include <cstring>

// Every function that touches a vector is compiled for AVX2; the rest of the library is not.
#define BEACON_LANDING_AVX2 __attribute__((target("avx2")))

namespace beacon_landing {
namespace scoring {

bool avx2Supported() { return __builtin_cpu_supports("avx2"); }

namespace {

constexpr int kLanes = 8;
constexpr int kChunk = 16;  // beacons per pass of the three stages

/*! One nearest-light query per lane: the squared distance (the cap's square when none is
 *  within it) and the light's index (-1 then). */
struct LaneQuery {
  __m256 d_sq;
  __m256i light;
};

/*! The portable code's (x >= 0 && y >= 0 && x < cols && y < rows): ordered comparisons, false
 *  for NaN. */
BEACON_LANDING_AVX2 inline __m256 inRectangle(__m256 x, __m256 y, int cols, int rows) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 low = _mm256_and_ps(_mm256_cmp_ps(x, zero, _CMP_GE_OQ), _mm256_cmp_ps(y, zero, _CMP_GE_OQ));
  const __m256 high = _mm256_and_ps(_mm256_cmp_ps(x, _mm256_set1_ps(static_cast<float>(cols)), _CMP_LT_OQ),
                                    _mm256_cmp_ps(y, _mm256_set1_ps(static_cast<float>(rows)), _CMP_LT_OQ));
  return _mm256_and_ps(low, high);
}

BEACON_LANDING_AVX2 inline __m256i maskOf(__m256 lanes) { return _mm256_castps_si256(lanes); }

/*! int(y) * cols + int(x) per lane (truncating, as static_cast does), 0 outside \p lanes. */
BEACON_LANDING_AVX2 inline __m256i cellIndex(__m256i x, __m256i y, int cols, __m256 lanes) {
  return _mm256_and_si256(_mm256_add_epi32(_mm256_mullo_epi32(y, _mm256_set1_epi32(cols)), x), maskOf(lanes));
}

/*! The lanes of \p index, for scalar loads. */
struct LaneIndices {
  alignas(32) int lane[kLanes];
};
BEACON_LANDING_AVX2 inline LaneIndices lanesOf(__m256i index) {
  LaneIndices l;
  _mm256_store_si256(reinterpret_cast<__m256i*>(l.lane), index);
  return l;
}

/*! (\p to_u - \p u)^2 + (\p to_v - \p v)^2, as squaredDistanceToLight() takes it. */
BEACON_LANDING_AVX2 inline __m256 squaredDistance(__m256 to_u, __m256 to_v, __m256 u, __m256 v) {
  const __m256 du = _mm256_sub_ps(to_u, u), dv = _mm256_sub_ps(to_v, v);
  return _mm256_add_ps(_mm256_mul_ps(du, du), _mm256_mul_ps(dv, dv));
}

/*! The squared distances from (\p u, \p v) to the lights \p index (lanes outside \p lanes read
 *  light 0), each light's (u, v) pair in one 8-byte load (avx2_pairs.hpp). */
BEACON_LANDING_AVX2 inline __m256 squaredDistances(const float* lights, __m256i index, __m256 lanes, __m256 u,
                                                   __m256 v) {
  const LaneIndices l = lanesOf(_mm256_and_si256(index, maskOf(lanes)));
  __m256 light_u, light_v;
  avx2::loadPairs(lights, l.lane, &light_u, &light_v);
  return squaredDistance(light_u, light_v, u, v);
}

BEACON_LANDING_AVX2 inline __m256 atLeast(__m256 a, int b) {
  return _mm256_cmp_ps(a, _mm256_set1_ps(static_cast<float>(b)), _CMP_GE_OQ);
}
BEACON_LANDING_AVX2 inline __m256 below(__m256 a, int b) {
  return _mm256_cmp_ps(a, _mm256_set1_ps(static_cast<float>(b)), _CMP_LT_OQ);
}

/*! scoring::idealIsInImage() of the lanes in \p candidates. */
BEACON_LANDING_AVX2 inline __m256 inImage(const CameraModel::VisibilityGrid& grid, __m256 candidates, __m256 u,
                                          __m256 v) {
  const __m256 inv_cell = _mm256_set1_ps(static_cast<float>(grid.inv_cell));
  const __m256 gx = _mm256_mul_ps(_mm256_sub_ps(u, _mm256_set1_ps(static_cast<float>(grid.origin_u))), inv_cell);
  const __m256 gy = _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(static_cast<float>(grid.origin_v))), inv_cell);
  const __m256 on_grid = _mm256_and_ps(candidates, inRectangle(gx, gy, grid.cols, grid.rows));
  // Lanes in the grid's inner rectangle are in the image without a look-up.
  const __m256 inner = _mm256_and_ps(_mm256_and_ps(atLeast(gx, grid.first_col), below(gx, grid.end_col)),
                                     _mm256_and_ps(atLeast(gy, grid.first_row), below(gy, grid.end_row)));
  if (_mm256_movemask_ps(_mm256_andnot_ps(inner, on_grid)) == 0) return on_grid;
  // Lanes off the grid read cell 0, which exists: some lane is on it.
  const LaneIndices cell = lanesOf(cellIndex(_mm256_cvttps_epi32(gx), _mm256_cvttps_epi32(gy), grid.cols, on_grid));
  const __m256i inside = _mm256_setr_epi32(grid.cells[cell.lane[0]], grid.cells[cell.lane[1]], grid.cells[cell.lane[2]],
                                           grid.cells[cell.lane[3]], grid.cells[cell.lane[4]], grid.cells[cell.lane[5]],
                                           grid.cells[cell.lane[6]], grid.cells[cell.lane[7]]);
  return _mm256_andnot_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(inside, _mm256_setzero_si256())), on_grid);
}

/*! Each lane's FineCell, one 16-byte load per lane and a transpose: the coordinates of its
 *  (first) light, its epoch and light as one 32-bit lane, its other light in the low half of
 *  another. */
struct LaneCells {
  __m256 u, v;
  __m256i tag, other;
};
BEACON_LANDING_AVX2 inline __m256 cellPair(const NearestLightField::FineCell* fine, int low, int high) {
  static_assert(sizeof(NearestLightField::FineCell) == 16, "a FineCell is four 32-bit words");
  return _mm256_set_m128(_mm_load_ps(&fine[high].u), _mm_load_ps(&fine[low].u));
}
BEACON_LANDING_AVX2 inline LaneCells loadFineCells(const NearestLightField::FineCell* fine, const LaneIndices& index) {
  const __m256 c04 = cellPair(fine, index.lane[0], index.lane[4]), c15 = cellPair(fine, index.lane[1], index.lane[5]);
  const __m256 c26 = cellPair(fine, index.lane[2], index.lane[6]), c37 = cellPair(fine, index.lane[3], index.lane[7]);
  // In each half: (u, v, tag, other) of lanes k and k + 1 interleaved, then lanes 0 to 3 (4 to 7) of each word.
  const __m256 uv01 = _mm256_unpacklo_ps(c04, c15), rest01 = _mm256_unpackhi_ps(c04, c15);
  const __m256 uv23 = _mm256_unpacklo_ps(c26, c37), rest23 = _mm256_unpackhi_ps(c26, c37);
  return {_mm256_shuffle_ps(uv01, uv23, _MM_SHUFFLE(1, 0, 1, 0)),
          _mm256_shuffle_ps(uv01, uv23, _MM_SHUFFLE(3, 2, 3, 2)),
          _mm256_castps_si256(_mm256_shuffle_ps(rest01, rest23, _MM_SHUFFLE(1, 0, 1, 0))),
          _mm256_castps_si256(_mm256_shuffle_ps(rest01, rest23, _MM_SHUFFLE(3, 2, 3, 2)))};
}

/*! The nearest light of the lanes in \p queried (the rest at the cap): the memo's one or two
 *  candidates where its fine cell is current, else NearestLightField::nearestSquared()'s light;
 *  then the distance to it from the single-precision coordinates, as squaredDistanceToLight(). */
BEACON_LANDING_AVX2 LaneQuery nearestLights(const NearestLightField& field, const NearestLightField::MemoView& memo,
                                            float cap_sq_single, __m256 queried, __m256 u, __m256 v) {
  const __m256 cap_sq = _mm256_set1_ps(cap_sq_single);
  const __m256 inv_cell = _mm256_set1_ps(static_cast<float>(memo.inv_cell));
  const __m256 fu = _mm256_mul_ps(_mm256_sub_ps(u, _mm256_set1_ps(static_cast<float>(memo.u0))), inv_cell);
  const __m256 fv = _mm256_mul_ps(_mm256_sub_ps(v, _mm256_set1_ps(static_cast<float>(memo.v0))), inv_cell);
  queried = _mm256_and_ps(queried, inRectangle(fu, fv, memo.cols, memo.rows));
  const __m256i none = _mm256_set1_epi32(-1);
  LaneQuery result{cap_sq, none};
  if (_mm256_movemask_ps(queried) == 0) return result;
  __m256i light = none, other = none;
  __m256 settled = _mm256_setzero_ps();  // lanes the memo answers
  __m256 d_sq = cap_sq;                  // to light, in the lanes the memo answers
  if (memo.enabled) {
    // Rounding may put a lane a hair past the last fine cell of its row or column: clamped, it
    // still lies within the margin that the memo's cells allow for. Lanes not queried read
    // fine cell 0, which exists.
    const __m256 fine_per_cell = _mm256_set1_ps(NearestLightField::kFinePerCell);
    const __m256i fine_x = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(fu, fine_per_cell)),
                                            _mm256_set1_epi32(memo.fine_cols - 1));
    const __m256i fine_y = _mm256_min_epi32(_mm256_cvttps_epi32(_mm256_mul_ps(fv, fine_per_cell)),
                                            _mm256_set1_epi32(memo.rows * NearestLightField::kFinePerCell - 1));
    const LaneCells cell = loadFineCells(memo.fine, lanesOf(cellIndex(fine_x, fine_y, memo.fine_cols, queried)));
    const __m256i current = _mm256_cmpeq_epi32(_mm256_and_si256(cell.tag, _mm256_set1_epi32(0xFFFF)),
                                               _mm256_set1_epi32(memo.epoch));
    // The light indices as signed 16-bit numbers: the two markers are negative.
    const __m256i cell_light = _mm256_srai_epi32(cell.tag, 16);
    const __m256i cell_other = _mm256_srai_epi32(_mm256_slli_epi32(cell.other, 16), 16);
    const __m256i has_lights = _mm256_and_si256(current, _mm256_cmpgt_epi32(cell_light, none));
    const __m256i no_light =
        _mm256_and_si256(current, _mm256_cmpeq_epi32(cell_light, _mm256_set1_epi32(NearestLightField::kNoLight)));
    settled = _mm256_castsi256_ps(_mm256_or_si256(has_lights, no_light));
    light = _mm256_blendv_epi8(none, cell_light, has_lights);
    other = _mm256_blendv_epi8(none, cell_other, has_lights);
    d_sq = squaredDistance(cell.u, cell.v, u, v);
  }
  const __m256 asked = _mm256_andnot_ps(settled, queried);
  const int fallback = _mm256_movemask_ps(asked);
  if (fallback != 0) {
    alignas(32) float lane_u[kLanes], lane_v[kLanes];
    LaneIndices nearest = lanesOf(light);
    _mm256_store_ps(lane_u, u);
    _mm256_store_ps(lane_v, v);
    for (int k = 0; k < kLanes; ++k) {
      if (fallback & (1 << k)) field.nearestSquared(lane_u[k], lane_v[k], &nearest.lane[k]);
    }
    light = _mm256_load_si256(reinterpret_cast<const __m256i*>(nearest.lane));
    other = _mm256_blendv_epi8(other, light, maskOf(asked));
    const __m256 asked_lit = _mm256_and_ps(asked, _mm256_castsi256_ps(_mm256_cmpgt_epi32(light, none)));
    if (_mm256_movemask_ps(asked_lit) != 0)
      d_sq = _mm256_blendv_ps(d_sq, squaredDistances(memo.lights, light, asked_lit, u, v), asked_lit);
  }
  const __m256 lit = _mm256_and_ps(queried, _mm256_castsi256_ps(_mm256_cmpgt_epi32(light, none)));
  if (_mm256_movemask_ps(lit) == 0) return result;
  __m256i nearer = light;
  // Most fine cells have one light, stored twice: the second candidate only where a lane has
  // two.
  const __m256i pair = _mm256_andnot_si256(_mm256_cmpeq_epi32(light, other), maskOf(lit));
  if (_mm256_movemask_ps(_mm256_castsi256_ps(pair)) != 0) {
    const __m256 other_sq = squaredDistances(memo.lights, other, lit, u, v);
    const __m256 other_nearer = _mm256_cmp_ps(other_sq, d_sq, _CMP_LT_OQ);
    d_sq = _mm256_blendv_ps(d_sq, other_sq, other_nearer);
    nearer = _mm256_blendv_epi8(light, other, maskOf(other_nearer));
  }
  const __m256 within = _mm256_and_ps(lit, _mm256_cmp_ps(d_sq, cap_sq, _CMP_LT_OQ));
  result.d_sq = _mm256_blendv_ps(cap_sq, d_sq, within);
  result.light = _mm256_blendv_epi8(none, nearer, maskOf(within));
  return result;
}

/*! The robust cost of the distances sqrt(\p d_sq), per lane. */
BEACON_LANDING_AVX2 inline __m256 laneCost(__m256 d_sq, float p, float q) {
  const __m256 d = _mm256_sqrt_ps(d_sq);
  if (q == 1.0f) return _mm256_div_ps(d, _mm256_add_ps(d, _mm256_set1_ps(p)));
  alignas(32) float lane[kLanes];
  _mm256_store_ps(lane, d);
  for (float& c : lane) c = robustCost(c, p, q);  // std::pow has no vector twin with the same bits
  return _mm256_load_ps(lane);
}

/*! The eight particles' homographies from \p first on (a short last group repeats its last
 *  particle), as particleHomography() and centreHomography() give them, in single precision. */
BEACON_LANDING_AVX2 inline void laneHomographies(const ScoringInputs& in, const ParticleSet& particles, int first,
                                                 __m256 (&h)[9]) {
  const int n = particles.size();
  // Gathered into lane arrays first, then one loop over the lanes, which the compiler
  // vectorises: the same operations per lane as the portable kernel's, so the same bits.
  alignas(32) double x[kLanes], y[kLanes], z[kLanes], yaw[kLanes], roll[kLanes], pitch[kLanes];
  for (int k = 0; k < kLanes; ++k) {
    const int i = std::min(first + k, n - 1);
    x[k] = particles.x[i];
    y[k] = particles.y[i];
    z[k] = particles.z[i];
    yaw[k] = particles.yaw[i];
    roll[k] = particles.roll_offset[i];
    pitch[k] = particles.pitch_offset[i];
  }
  alignas(32) double h_double[9][kLanes];
  for (int k = 0; k < kLanes; ++k) {
    particleHomography(*in.basis, x[k], y[k], z[k], yaw[k], roll[k], pitch[k], &h_double[0][k], kLanes);
    centreHomography(in.centre_x, in.centre_y, &h_double[0][k], kLanes);
  }
  for (int e = 0; e < 9; ++e)
    h[e] = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_load_pd(h_double[e] + 4)),
                           _mm256_cvtpd_ps(_mm256_load_pd(h_double[e])));
}

}  // namespace

BEACON_LANDING_AVX2 void scoreParticlesAvx2(const ScoringInputs& in, ParticleSet* particles) {
  const NearestLightField& field = *in.field;
  const NearestLightField::MemoView memo = field.memoView();
  const CameraModel::VisibilityGrid grid = in.camera->visibilityGrid();
  const LikelihoodParameters& lp = *in.parameters;
  const SingleConstants constants = singleConstants(field, lp);
  // As in the portable loop (beacon_likelihood.cpp), which explains these.
  const int claimable = std::min(field.lightCount(), 64);
  const __m256 radius_sq = _mm256_set1_ps(constants.radius_sq);
  const __m256 min_depth = _mm256_set1_ps(constants.min_depth);
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256i bit = _mm256_set1_epi32(1), word = _mm256_set1_epi32(32);
  const int n = particles->size();
  for (int first = 0; first < n; first += kLanes) {
    __m256 h[9];
    laneHomographies(in, *particles, first, h);
    __m256 total = _mm256_setzero_ps();
    // The claimed lights 0..31 and 32..63, one bit each.
    __m256i claimed_low = _mm256_setzero_si256(), claimed_high = _mm256_setzero_si256();
    for (int chunk = 0; chunk < in.beacon_count; chunk += kChunk) {
      const int count = std::min(kChunk, in.beacon_count - chunk);
      const float* beacon_u = in.beacon_u + chunk;
      const float* beacon_v = in.beacon_v + chunk;
      // Three stages, as in the portable loop: a beacon's chain from its projection through its
      // lookup to its cost is longer than the reorder buffer can overlap, the stages' are not.
      __m256 w[kChunk], u[kChunk], v[kChunk];
      for (int b = 0; b < count; ++b) {
        const __m256 bu = _mm256_set1_ps(beacon_u[b]), bv = _mm256_set1_ps(beacon_v[b]);
        w[b] = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(h[6], bu), _mm256_mul_ps(h[7], bv)), h[8]);
        const __m256 inv_w = _mm256_div_ps(one, w[b]);
        u[b] = _mm256_mul_ps(
            _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(h[0], bu), _mm256_mul_ps(h[1], bv)), h[2]), inv_w);
        v[b] = _mm256_mul_ps(
            _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(h[3], bu), _mm256_mul_ps(h[4], bv)), h[5]), inv_w);
      }
      LaneQuery query[kChunk];
      for (int b = 0; b < count; ++b) {
        const __m256 visible = inImage(grid, _mm256_cmp_ps(w[b], min_depth, _CMP_GE_OQ), u[b], v[b]);
        query[b] = nearestLights(field, memo, constants.cap_sq, visible, u[b], v[b]);
      }
      for (int b = 0; b < count; ++b) {
        // A shift by 32 or more (light -1, or a light of the other word or beyond the 64
        // claimable lights) gives no bit.
        const __m256i claims = maskOf(_mm256_cmp_ps(query[b].d_sq, radius_sq, _CMP_LE_OQ));
        claimed_low = _mm256_or_si256(claimed_low, _mm256_and_si256(_mm256_sllv_epi32(bit, query[b].light), claims));
        claimed_high = _mm256_or_si256(
            claimed_high, _mm256_and_si256(_mm256_sllv_epi32(bit, _mm256_sub_epi32(query[b].light, word)), claims));
        total = _mm256_add_ps(total, laneCost(query[b].d_sq, constants.p, constants.q));
      }
    }
    alignas(32) float lane_total[kLanes];
    alignas(32) std::uint32_t lane_low[kLanes], lane_high[kLanes];
    _mm256_store_ps(lane_total, total);
    _mm256_store_si256(reinterpret_cast<__m256i*>(lane_low), claimed_low);
    _mm256_store_si256(reinterpret_cast<__m256i*>(lane_high), claimed_high);
    for (int k = 0; k < kLanes && first + k < n; ++k) {
      const int unexplained = claimable - bitCount(lane_low[k] | std::uint64_t{lane_high[k]} << 32);
      particles->log_weight[first + k] -=
          lp.gain * (static_cast<double>(lane_total[k]) + lp.unexplained_light_cost * unexplained);
    }
  }
}

}  // namespace scoring
}  // namespace beacon_landing

#endif  // BEACON_LANDING_HAS_AVX2_KERNEL
