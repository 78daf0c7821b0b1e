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
 *  the one light that is nearest everywhere in it (or that none is within the cap). Most
 *  queries then cost one distance; fine cells that a Voronoi edge crosses take the lists.
 *  Queries modify that memo: one field must not be queried from two threads at once.
 */

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace beacon_landing {

class NearestLightField {
 public:
  /*! Rebuilds the field over the rectangle [u0, u0 + width) x [v0, v0 + height). Allocates only
   *  when the rectangle or the number of lights grows past what was seen before. */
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
        const Eigen::Vector2d& p = lights_[static_cast<size_t>(f.light)];
        const double du = p.x() - u, dv = p.y() - v;
        const double d2 = du * du + dv * dv;
        if (!(d2 < cap_sq_)) return cap_sq_;
        *index = f.light;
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
      if (b->first_near_sq >= best) break;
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
  std::vector<double> bound_sq_;   // per cell: squared upper bound of the nearest distance
  /*! A light that can be nearest somewhere in a cell; near_sq is its squared distance to the
   *  cell's rectangle. */
  struct CellLight {
    double u, v, near_sq;
    int index;
  };
  static constexpr int kBlockLights = 4;
  /*! Four consecutive lights of a cell's list, coordinates side by side so that a query takes
   *  their distances in one vectorised step. A list is padded to whole blocks with lights too
   *  far away to ever win. */
  struct LightBlock {
    double u[kBlockLights], v[kBlockLights];
    int index[kBlockLights];
    double first_near_sq;
  };
  std::vector<int> cell_start_;         // CSR offsets into cell_lights_, cols * rows + 1 entries
  std::vector<CellLight> cell_lights_;  // per cell, nearest to the cell first
  std::vector<int> block_start_;        // CSR offsets into blocks_, cols * rows + 1 entries
  std::vector<LightBlock> blocks_;      // cell_lights_ regrouped in blocks, for the queries
  std::vector<int> fill_cursor_;

  /*! Per fine cell: the build it was resolved in, and its sole light (an index into lights_),
   *  kNoLight when every point of it is beyond the cap, or kAmbiguous. */
  struct FineCell {
    std::uint16_t epoch;
    std::int16_t light;
  };
  static constexpr int kFinePerCell = 12;  // per coarse cell and axis: 1 px at the default cap
  static constexpr std::int16_t kNoLight = -1, kAmbiguous = -2;
  int fine_cols_ = 0;
  double fine_cell_ = 1.0;
  std::uint16_t epoch_ = 0;
  bool memo_enabled_ = false;  // light indices must fit a FineCell
  mutable std::vector<FineCell> fine_;

  /*! Works out a fine cell's sole light from its coarse cell's list (see the file comment). */
  void resolveFineCell(int fine, FineCell* f) const;
};

}  // namespace beacon_landing
