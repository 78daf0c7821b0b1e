/*! \file particle_scoring_avx2.cpp
 *  The AVX2 kernel of BeaconLikelihood::accumulate: four particles across the lanes, beacon
 *  by beacon. Each lane takes its particle through the portable loop's operations
 *  (beacon_likelihood.cpp) in the same order and sums its costs in beacon order, and AVX2
 *  without FMA contracts nothing, so the bits agree. The projections, the visibility test, the
 *  nearest-light queries that a current fine cell of the memo settles and the robust cost run
 *  in the lanes; a lane whose fine cell is stale or ambiguous asks
 *  NearestLightField::nearestSquared(), which also brings the memo up to date.
 *  The table reads are scalar loads put into lanes, not AVX2 gathers: on the Zen 4 this was
 *  measured on, a gather of four doubles took 2.2 ns, four loads 0.85 ns.
 */

#include "beacon_landing/core/particle_scoring.hpp"

#if BEACON_LANDING_HAS_AVX2_KERNEL

#include <immintrin.h>

#include <algorithm>
#include <cstring>

// Every function that touches a vector is compiled for AVX2; the rest of the library is not.
#define BEACON_LANDING_AVX2 __attribute__((target("avx2")))

namespace beacon_landing {
namespace scoring {

bool avx2Supported() { return __builtin_cpu_supports("avx2"); }

namespace {

constexpr int kLanes = 4;
constexpr int kChunk = 16;  // beacons per pass of the three stages

/*! One nearest-light query per lane: the squared distance (the cap's square when none is
 *  within it) and the light's index (-1 then), in 64-bit lanes. */
struct LaneQuery {
  __m256d d_sq;
  __m256i light;
};

/*! The portable code's (x >= 0 && y >= 0 && x < cols && y < rows): ordered comparisons, false
 *  for NaN. */
BEACON_LANDING_AVX2 inline __m256d inRectangle(__m256d x, __m256d y, int cols, int rows) {
  const __m256d zero = _mm256_setzero_pd();
  const __m256d low = _mm256_and_pd(_mm256_cmp_pd(x, zero, _CMP_GE_OQ), _mm256_cmp_pd(y, zero, _CMP_GE_OQ));
  const __m256d high = _mm256_and_pd(_mm256_cmp_pd(x, _mm256_set1_pd(cols), _CMP_LT_OQ),
                                     _mm256_cmp_pd(y, _mm256_set1_pd(rows), _CMP_LT_OQ));
  return _mm256_and_pd(low, high);
}

/*! int(y) * cols + int(x) per lane (truncating, as static_cast does). */
BEACON_LANDING_AVX2 inline __m128i cellIndex(__m256d x, __m256d y, int cols) {
  return _mm_add_epi32(_mm_mullo_epi32(_mm256_cvttpd_epi32(y), _mm_set1_epi32(cols)), _mm256_cvttpd_epi32(x));
}

/*! The lanes of \p index, for scalar loads. */
struct LaneIndices {
  alignas(16) int lane[kLanes];
};
BEACON_LANDING_AVX2 inline LaneIndices lanesOf(__m128i index) {
  LaneIndices l;
  _mm_store_si128(reinterpret_cast<__m128i*>(l.lane), index);
  return l;
}

/*! The low halves of the 64-bit lanes, as 32-bit lanes: a mask stays a mask, a small index an
 *  index. */
BEACON_LANDING_AVX2 inline __m128i narrow(__m256i lanes) {
  const __m256i even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(lanes, even));
}

/*! (u, v) of the lights \p index[k], as a u vector and a v vector: four 16-byte loads and a
 *  transpose. */
BEACON_LANDING_AVX2 inline void loadLights(const double* lights, const LaneIndices& index, __m256d* u, __m256d* v) {
  const __m256d l02 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lights + 2 * index.lane[0])),
                                           _mm_loadu_pd(lights + 2 * index.lane[2]), 1);
  const __m256d l13 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lights + 2 * index.lane[1])),
                                           _mm_loadu_pd(lights + 2 * index.lane[3]), 1);
  *u = _mm256_unpacklo_pd(l02, l13);
  *v = _mm256_unpackhi_pd(l02, l13);
}

/*! The squared distances from (\p u, \p v) to the lights \p index (lanes outside \p lanes read
 *  light 0). */
BEACON_LANDING_AVX2 inline __m256d squaredDistances(const double* lights, __m256i index, __m256i lanes, __m256d u,
                                                    __m256d v) {
  __m256d lu, lv;
  loadLights(lights, lanesOf(narrow(_mm256_and_si256(index, lanes))), &lu, &lv);
  lu = _mm256_sub_pd(lu, u);
  lv = _mm256_sub_pd(lv, v);
  return _mm256_add_pd(_mm256_mul_pd(lu, lu), _mm256_mul_pd(lv, lv));
}

/*! CameraModel::idealIsInImage() of the lanes in \p candidates. */
BEACON_LANDING_AVX2 inline __m256d inImage(const CameraModel::VisibilityGrid& grid, __m256d candidates, __m256d u,
                                           __m256d v) {
  const __m256d inv_cell = _mm256_set1_pd(grid.inv_cell);
  const __m256d gx = _mm256_mul_pd(_mm256_sub_pd(u, _mm256_set1_pd(grid.origin_u)), inv_cell);
  const __m256d gy = _mm256_mul_pd(_mm256_sub_pd(v, _mm256_set1_pd(grid.origin_v)), inv_cell);
  const __m256d on_grid = _mm256_and_pd(candidates, inRectangle(gx, gy, grid.cols, grid.rows));
  // Lanes in the grid's inner rectangle are in the image without a look-up.
  const __m256d inner = _mm256_and_pd(
      _mm256_and_pd(_mm256_cmp_pd(gx, _mm256_set1_pd(grid.first_col), _CMP_GE_OQ),
                    _mm256_cmp_pd(gx, _mm256_set1_pd(grid.end_col), _CMP_LT_OQ)),
      _mm256_and_pd(_mm256_cmp_pd(gy, _mm256_set1_pd(grid.first_row), _CMP_GE_OQ),
                    _mm256_cmp_pd(gy, _mm256_set1_pd(grid.end_row), _CMP_LT_OQ)));
  if (_mm256_movemask_pd(_mm256_andnot_pd(inner, on_grid)) == 0) return on_grid;
  // Lanes off the grid read cell 0, which exists: some lane is on it.
  const LaneIndices cell = lanesOf(_mm_and_si128(cellIndex(gx, gy, grid.cols), narrow(_mm256_castpd_si256(on_grid))));
  const __m256i inside = _mm256_setr_epi64x(grid.cells[cell.lane[0]], grid.cells[cell.lane[1]],
                                            grid.cells[cell.lane[2]], grid.cells[cell.lane[3]]);
  return _mm256_andnot_pd(_mm256_castsi256_pd(_mm256_cmpeq_epi64(inside, _mm256_setzero_si256())), on_grid);
}

/*! The FineCell of each lane and the two bytes after it (the padding cell's, at the end), as
 *  64-bit words. */
BEACON_LANDING_AVX2 inline __m256i loadFineCells(const NearestLightField::FineCell* fine, const LaneIndices& index) {
  static_assert(sizeof(NearestLightField::FineCell) == 6, "a FineCell is bytes 0..5 of its word");
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(fine);
  long long word[kLanes];
  for (int k = 0; k < kLanes; ++k) std::memcpy(&word[k], bytes + 6 * static_cast<size_t>(index.lane[k]), 8);
  return _mm256_setr_epi64x(word[0], word[1], word[2], word[3]);
}

/*! NearestLightField::nearestSquared() of the lanes in \p queried, the rest at the cap. */
BEACON_LANDING_AVX2 LaneQuery nearestLights(const NearestLightField& field, const NearestLightField::MemoView& memo,
                                            __m256d queried, __m256d u, __m256d v) {
  const __m256d cap_sq = _mm256_set1_pd(memo.cap_sq);
  const __m256d inv_cell = _mm256_set1_pd(memo.inv_cell);
  const __m256d fu = _mm256_mul_pd(_mm256_sub_pd(u, _mm256_set1_pd(memo.u0)), inv_cell);
  const __m256d fv = _mm256_mul_pd(_mm256_sub_pd(v, _mm256_set1_pd(memo.v0)), inv_cell);
  queried = _mm256_and_pd(queried, inRectangle(fu, fv, memo.cols, memo.rows));
  LaneQuery result{cap_sq, _mm256_set1_epi64x(-1)};
  if (_mm256_movemask_pd(queried) == 0) return result;
  __m256d settled = _mm256_setzero_pd();  // lanes the memo answers
  if (memo.enabled) {
    // Lanes not queried read fine cell 0 and the light 0, which exist: some lane is queried,
    // and a cell with lights has them.
    const __m256d fine_per_cell = _mm256_set1_pd(NearestLightField::kFinePerCell);
    const __m128i fine = cellIndex(_mm256_mul_pd(fu, fine_per_cell), _mm256_mul_pd(fv, fine_per_cell), memo.fine_cols);
    const __m256i cell = loadFineCells(memo.fine, lanesOf(_mm_and_si128(fine, narrow(_mm256_castpd_si256(queried)))));
    const __m256i low16 = _mm256_set1_epi64x(0xFFFF);
    const __m256i current = _mm256_cmpeq_epi64(_mm256_and_si256(cell, low16), _mm256_set1_epi64x(memo.epoch));
    const __m256i light = _mm256_and_si256(_mm256_srli_epi64(cell, 16), low16);
    const __m256i other = _mm256_and_si256(_mm256_srli_epi64(cell, 32), low16);
    // As unsigned 16-bit numbers the light indices lie below 0x8000, the two markers above.
    const __m256i has_lights = _mm256_and_si256(current, _mm256_cmpgt_epi64(_mm256_set1_epi64x(0x8000), light));
    const __m256i no_light = _mm256_and_si256(
        current, _mm256_cmpeq_epi64(light, _mm256_set1_epi64x(static_cast<std::uint16_t>(NearestLightField::kNoLight))));
    settled = _mm256_castsi256_pd(_mm256_or_si256(has_lights, no_light));
    const __m256d lit = _mm256_and_pd(queried, _mm256_castsi256_pd(has_lights));
    if (_mm256_movemask_pd(lit) != 0) {
      const __m256i lit_mask = _mm256_castpd_si256(lit);
      __m256d d2 = squaredDistances(memo.lights, light, lit_mask, u, v);
      __m256i nearer = light;
      // Most fine cells have one light, stored twice: the second candidate only where a lane
      // has two, with the same select as the portable code's.
      const __m256i pair = _mm256_andnot_si256(_mm256_cmpeq_epi64(light, other), lit_mask);
      if (_mm256_movemask_pd(_mm256_castsi256_pd(pair)) != 0) {
        const __m256d b2 = squaredDistances(memo.lights, other, lit_mask, u, v);
        const __m256d b_nearer = _mm256_cmp_pd(b2, d2, _CMP_LT_OQ);
        d2 = _mm256_blendv_pd(d2, b2, b_nearer);
        nearer = _mm256_blendv_epi8(light, other, _mm256_castpd_si256(b_nearer));
      }
      const __m256d within = _mm256_and_pd(lit, _mm256_cmp_pd(d2, cap_sq, _CMP_LT_OQ));
      result.d_sq = _mm256_blendv_pd(cap_sq, d2, within);
      result.light = _mm256_blendv_epi8(result.light, nearer, _mm256_castpd_si256(within));
    }
  }
  const int fallback = _mm256_movemask_pd(_mm256_andnot_pd(settled, queried));
  if (fallback != 0) {
    alignas(32) double lane_u[kLanes], lane_v[kLanes], d_sq[kLanes];
    alignas(32) long long light[kLanes];
    _mm256_store_pd(lane_u, u);
    _mm256_store_pd(lane_v, v);
    _mm256_store_pd(d_sq, result.d_sq);
    _mm256_store_si256(reinterpret_cast<__m256i*>(light), result.light);
    for (int k = 0; k < kLanes; ++k) {
      if (!(fallback & (1 << k))) continue;
      int index;
      d_sq[k] = field.nearestSquared(lane_u[k], lane_v[k], &index);
      light[k] = index;
    }
    result.d_sq = _mm256_load_pd(d_sq);
    result.light = _mm256_load_si256(reinterpret_cast<const __m256i*>(light));
  }
  return result;
}

/*! The robust cost of the distances sqrt(\p d_sq), per lane. */
BEACON_LANDING_AVX2 inline __m256d laneCost(__m256d d_sq, double p, double q) {
  const __m256d d = _mm256_sqrt_pd(d_sq);
  if (q == 1.0) return _mm256_div_pd(d, _mm256_add_pd(d, _mm256_set1_pd(p)));
  alignas(32) double lane[kLanes];
  _mm256_store_pd(lane, d);
  for (double& c : lane) c = robustCost(c, p, q);  // std::pow has no vector twin with the same bits
  return _mm256_load_pd(lane);
}

}  // namespace

BEACON_LANDING_AVX2 void scoreParticlesAvx2(const ScoringInputs& in, ParticleSet* particles) {
  const NearestLightField& field = *in.field;
  const NearestLightField::MemoView memo = field.memoView();
  const CameraModel::VisibilityGrid grid = in.camera->visibilityGrid();
  const LikelihoodParameters& lp = *in.parameters;
  // As in the portable loop (beacon_likelihood.cpp), which explains these.
  const int claimable = std::min(field.lightCount(), 64);
  const __m256d radius_sq = _mm256_set1_pd(lp.match_radius_px * lp.match_radius_px);
  const __m256d min_depth = _mm256_set1_pd(kMinDepthM);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256i bit = _mm256_set1_epi64x(1);
  const int n = particles->size();
  for (int first = 0; first < n; first += kLanes) {
    // The four homographies in one loop over the lanes, which the compiler vectorises: the same
    // operations per lane as the portable kernel's, so the same bits.
    alignas(32) double x[kLanes], y[kLanes], z[kLanes], yaw[kLanes], roll[kLanes], pitch[kLanes];
    for (int k = 0; k < kLanes; ++k) {
      const int i = std::min(first + k, n - 1);  // a short last group repeats its last particle
      x[k] = particles->x[i];
      y[k] = particles->y[i];
      z[k] = particles->z[i];
      yaw[k] = particles->yaw[i];
      roll[k] = particles->roll_offset[i];
      pitch[k] = particles->pitch_offset[i];
    }
    alignas(32) double h[9][kLanes];
    for (int k = 0; k < kLanes; ++k)
      particleHomography(*in.basis, x[k], y[k], z[k], yaw[k], roll[k], pitch[k], &h[0][k], kLanes);
    __m256d hv[9];
    for (int e = 0; e < 9; ++e) hv[e] = _mm256_load_pd(h[e]);
    __m256d total = _mm256_setzero_pd();
    __m256i claimed = _mm256_setzero_si256();
    for (int chunk = 0; chunk < in.beacon_count; chunk += kChunk) {
      const int count = std::min(kChunk, in.beacon_count - chunk);
      const double* beacon_x = in.beacon_x + chunk;
      const double* beacon_y = in.beacon_y + chunk;
      // Three stages, as in the portable loop: a beacon's chain from its projection through its
      // lookup to its cost is longer than the reorder buffer can overlap, the stages' are not.
      __m256d w[kChunk], u[kChunk], v[kChunk];
      for (int b = 0; b < count; ++b) {
        const __m256d bx = _mm256_set1_pd(beacon_x[b]), by = _mm256_set1_pd(beacon_y[b]);
        w[b] = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(hv[6], bx), _mm256_mul_pd(hv[7], by)), hv[8]);
        const __m256d inv_w = _mm256_div_pd(one, w[b]);
        u[b] = _mm256_mul_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(hv[0], bx), _mm256_mul_pd(hv[1], by)), hv[2]),
                             inv_w);
        v[b] = _mm256_mul_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(hv[3], bx), _mm256_mul_pd(hv[4], by)), hv[5]),
                             inv_w);
      }
      LaneQuery query[kChunk];
      for (int b = 0; b < count; ++b) {
        const __m256d visible = inImage(grid, _mm256_cmp_pd(w[b], min_depth, _CMP_GE_OQ), u[b], v[b]);
        query[b] = nearestLights(field, memo, visible, u[b], v[b]);
      }
      for (int b = 0; b < count; ++b) {
        // A shift by 64 or more (light -1 or beyond the 64 claimable lights) gives no bit.
        const __m256d claims = _mm256_cmp_pd(query[b].d_sq, radius_sq, _CMP_LE_OQ);
        claimed = _mm256_or_si256(
            claimed, _mm256_and_si256(_mm256_sllv_epi64(bit, query[b].light), _mm256_castpd_si256(claims)));
        total = _mm256_add_pd(total, laneCost(query[b].d_sq, lp.p_px, lp.q));
      }
    }
    alignas(32) double lane_total[kLanes];
    alignas(32) std::uint64_t lane_claimed[kLanes];
    _mm256_store_pd(lane_total, total);
    _mm256_store_si256(reinterpret_cast<__m256i*>(lane_claimed), claimed);
    for (int k = 0; k < kLanes && first + k < n; ++k) {
      const int unexplained = claimable - bitCount(lane_claimed[k]);
      particles->log_weight[first + k] -= lp.gain * (lane_total[k] + lp.unexplained_light_cost * unexplained);
    }
  }
}

}  // namespace scoring
}  // namespace beacon_landing

#endif  // BEACON_LANDING_HAS_AVX2_KERNEL
