#pragma once
/*! \file nearest_light_field.hpp
 *  The paper's distance transform, computed exactly but only where it is read: for any point,
 *  the distance to the nearest detected light, saturated at a cap. A coarse grid stores, per
 *  cell, the few lights that can be nearest to some point of the cell, sorted by their distance
 *  to the cell, so a query costs a cell lookup and the distances until no later light can win,
 *  and building it costs O(lights x cells within the cap) instead of a pass over every pixel.
 */

#include <Eigen/Core>
#include <cmath>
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
    double best = cap_sq_;
    int best_index = -1;
    const CellLight* const end = cell_lights_.data() + cell_start_[cell + 1];
    for (const CellLight* c = cell_lights_.data() + cell_start_[cell]; c < end; ++c) {
      // Sorted by the distance to the cell: no later light can come nearer than this one's bound.
      if (c->near_sq >= best) break;
      const double du = c->u - u, dv = c->v - v;
      const double d2 = du * du + dv * dv;
      // Selects, not a branch: which light wins is data-dependent and would mispredict.
      const bool nearer = d2 < best;
      best = nearer ? d2 : best;
      best_index = nearer ? c->index : best_index;
    }
    *index = best_index;
    return best;
  }

  double distance(double u, double v) const {
    int unused;
    return nearest(u, v, &unused);
  }

  double cap() const { return cap_; }
  int lightCount() const { return static_cast<int>(lights_.size()); }

 private:
  double u0_ = 0.0, v0_ = 0.0, inv_cell_ = 1.0, cell_ = 1.0, cap_ = 0.0, cap_sq_ = 0.0;
  int cols_ = 0, rows_ = 0;
  std::vector<Eigen::Vector2d> lights_;
  std::vector<double> bound_sq_;   // per cell: squared upper bound of the nearest distance
  /*! A light that can be nearest somewhere in a cell, stored inline so that a query reads one
   *  contiguous run; near_sq is its squared distance to the cell's rectangle. */
  struct CellLight {
    double u, v, near_sq;
    int index;
  };
  std::vector<int> cell_start_;    // CSR offsets into cell_lights_, cols * rows + 1 entries
  std::vector<CellLight> cell_lights_;  // per cell, nearest to the cell first
  std::vector<int> fill_cursor_;
};

}  // namespace beacon_landing
