#pragma once
/*! \file nearest_light_field.hpp
 *  The paper's distance transform, computed exactly but only where it is read: for any point,
 *  the distance to the nearest detected light, saturated at a cap. A coarse grid stores, per
 *  cell, the few lights that can be nearest to some point of the cell, sorted by their distance
 *  to the cell, so a query costs a cell lookup and the distances (four at a time) until no
 *  later light can win, and building it costs O(lights x cells within the cap) instead of a
 *  pass over every pixel.
 *
 *  The particles of a tracking filter put each beacon into the same few pixels, so queries
 *  repeat: a finer grid remembers, per fine cell and from its first query of the frame on,
 *  the one or two lights that can be nearest anywhere in it (or that none is within the cap).
 *  Most queries then cost one or two distances; fine cells where three Voronoi regions meet
 *  take the lists. Queries modify that memo: one field must not be queried from two threads
 *  at once.
 */

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace beacon_landing {

class NearestLightField {
 public:
  /*! Sizes the buffers for up to \p max_lights lights, so that build() allocates only when the
   *  rectangle changes or more lights come. */
  void reserve(size_t max_lights);

  /*! Rebuilds the field over the rectangle [u0, u0 + width) x [v0, v0 + height). Allocates only
   *  when the rectangle or the number of lights grows past what was reserved or seen before. */
  void build(const std::vector<Eigen::Vector2d>& lights, double u0, double v0, double width,
             double height, double cap);

  /*! Distance to the nearest light, at most the cap (also outside the rectangle); \p index
   *  receives that light's index, or -1 when none is within the cap. */
  double nearest(double u, double v, int* index) const { return std::sqrt(nearestSquared(u, v, index)); }

  /*! The square of nearest(): callers that compare against a radius need no square root. */
  double nearestSquared(double u, double v, int* index) const {
    *index = -1;
    const double fu = (u - u0_) * inv_cell_, fv = (v - v0_) * inv_cell_;
    if (!(fu >= 0.0 && fv >= 0.0 && fu < cols_ && fv < rows_)) return cap_sq_;
    const int cell = static_cast<int>(fv) * cols_ + static_cast<int>(fu);
    if (memo_enabled_) {
      const int fine = static_cast<int>(fv * kFinePerCell) * fine_cols_ + static_cast<int>(fu * kFinePerCell);
      FineCell& f = fine_[static_cast<size_t>(fine)];
      if (f.epoch != epoch_) resolveFineCell(fine, &f);
      if (f.light >= 0) {
        // A sole light is stored twice: both candidates are taken without a branch, and which
        // of two is nearer is data-dependent (a select, not a jump).
        const Eigen::Vector2d& a = lights_[static_cast<size_t>(f.light)];
        const Eigen::Vector2d& b = lights_[static_cast<size_t>(f.other)];
        const double au = a.x() - u, av = a.y() - v, bu = b.x() - u, bv = b.y() - v;
        const double a2 = au * au + av * av, b2 = bu * bu + bv * bv;
        const bool b_nearer = b2 < a2;
        const double d2 = b_nearer ? b2 : a2;
        if (!(d2 < cap_sq_)) return cap_sq_;
        *index = b_nearer ? f.other : f.light;
        return d2;
      }
      if (f.light == kNoLight) return cap_sq_;
    }
    return walkCell(cell, u, v, index);
  }

  double distance(double u, double v) const {
    int unused;
    return nearest(u, v, &unused);
  }

  double cap() const { return cap_; }
  int lightCount() const { return static_cast<int>(lights_.size()); }

  /*! Per fine cell: the build it was resolved in, and the lights (indices into the lights) that
   *  can be nearest in it, other == light when one is; light is kNoLight when every point of
   *  the cell is beyond the cap, kAmbiguous when more than two lights can be nearest. A cell
   *  with lights also holds light's coordinates from singleLights(): the AVX2 particle kernel
   *  takes everything the common case needs in one 16-byte load. */
  struct alignas(16) FineCell {
    float u, v;
    std::uint16_t epoch;
    std::int16_t light, other;
    std::uint16_t unused;
  };
  static constexpr int kFinePerCell = 12;  // per coarse cell and axis: 1 px at the default cap
  static constexpr std::int16_t kNoLight = -1, kAmbiguous = -2;

  /*! The memo and the lights in plain form, for vectorised callers (particle_scoring.hpp):
   *  they answer the queries that a current fine cell with one or two lights, or none, settles
   *  exactly as nearestSquared() does, and pass every other query to nearestSquared(). */
  struct MemoView {
    double u0, v0, inv_cell, cap_sq;
    int cols, rows, fine_cols;
    bool enabled;
    std::uint16_t epoch;
    const FineCell* fine;
    const float* lights;  // singleLights()
  };
  MemoView memoView() const {
    return {u0_, v0_, inv_cell_, cap_sq_, cols_, rows_, fine_cols_, memo_enabled_, epoch_, fine_.data(), singleLights()};
  }
  /*! The lights' coordinates in single precision, u and v of each in turn: the particle kernels
   *  take their distances from these (particle_scoring.hpp). */
  const float* singleLights() const { return single_lights_.data(); }

 private:
  /*! The exact query over a cell's lists. */
  double walkCell(int cell, double u, double v, int* index) const {
    double best = cap_sq_;
    int best_index = -1;
    const LightBlock* const end = blocks_.data() + block_start_[cell + 1];
    for (const LightBlock* b = blocks_.data() + block_start_[cell]; b < end; ++b) {
      // Sorted by the distance to the cell: no light of this block or a later one can come
      // nearer than the block's first bound. Within a block all four distances are taken
      // without a branch (the compiler vectorises them), so the exit mispredicts once per
      // query, not once per light.
      if (b->near_sq[0] >= best) break;
      double d2[kBlockLights];
      for (int k = 0; k < kBlockLights; ++k) {
        const double du = b->u[k] - u, dv = b->v[k] - v;
        d2[k] = du * du + dv * dv;
      }
      for (int k = 0; k < kBlockLights; ++k) {
        // Masks, not a branch (which the compiler makes of a plain select): which light wins
        // is data-dependent and would mispredict.
        const int nearer = -static_cast<int>(d2[k] < best);
        best = std::min(best, d2[k]);
        best_index = (b->index[k] & nearer) | (best_index & ~nearer);
      }
    }
    *index = best_index;
    return best;
  }

  double u0_ = 0.0, v0_ = 0.0, inv_cell_ = 1.0, cell_ = 1.0, cap_ = 0.0, cap_sq_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<Eigen::Vector2d> lights_;
  std::vector<float> single_lights_;  // singleLights()
  std::vector<double> bound_sq_;   // per cell: squared upper bound of the nearest distance
  /*! A light within the cap of a cell, found by the build's one geometric pass; near_sq is its
   *  squared distance to the cell's rectangle. */
  struct Candidate {
    int cell, light;
    double near_sq;
  };
  std::vector<Candidate> candidates_;  // sized for the most lights seen; build() counts the ones in use
  static constexpr int kBlockLights = 4;
  /*! Four consecutive lights of a cell's list (the lights that can be nearest somewhere in the
   *  cell, nearest to the cell first), coordinates side by side so that a query takes their
   *  distances in one vectorised step. A list is padded to whole blocks with lights too far
   *  away to ever win (index -1). */
  struct LightBlock {
    double u[kBlockLights], v[kBlockLights];
    int index[kBlockLights];
    double near_sq[kBlockLights];  // to the cell's rectangle
  };
  std::vector<int> block_start_;    // CSR offsets into blocks_, cols * rows + 1 entries
  std::vector<LightBlock> blocks_;  // every cell's list, the one layout of build and queries
  std::vector<int> fill_count_;     // per cell: lights placed so far

  int fine_cols_ = 0;
  double fine_cell_ = 1.0;
  std::uint16_t epoch_ = 0;
  bool memo_enabled_ = false;  // light indices must fit a FineCell
  mutable std::vector<FineCell> fine_;  // row-major

  /*! Works out a fine cell's lights from its coarse cell's list (see the file comment). */
  void resolveFineCell(int fine, FineCell* f) const;
};

}  // namespace beacon_landing
