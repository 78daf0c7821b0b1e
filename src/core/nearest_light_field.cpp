#include "beacon_landing/core/nearest_light_field.hpp"

#include <algorithm>
#include <cmath>

namespace beacon_landing {

namespace {
// Cells of a quarter of the cap hold one to three lights in practice; smaller cells cost more to
// build than they save per query.
constexpr double kCellsPerCap = 4.0;
constexpr double kMinCellPx = 4.0;
// A query point may sit this far outside its fine cell by rounding of the cell arithmetic; the
// sole-light test allows for it.
constexpr double kFineMarginPx = 1e-6;

/*! Squared distances from a point to the nearest and the farthest point of a rectangle. */
inline void rectangleDistances(double px, double py, double x_lo, double y_lo, double x_hi, double y_hi,
                               double* near_sq, double* far_sq) {
  const double near_dx = std::max(std::max(x_lo - px, 0.0), px - x_hi);
  const double near_dy = std::max(std::max(y_lo - py, 0.0), py - y_hi);
  const double far_dx = std::max(std::abs(px - x_lo), std::abs(px - x_hi));
  const double far_dy = std::max(std::abs(py - y_lo), std::abs(py - y_hi));
  *near_sq = near_dx * near_dx + near_dy * near_dy;
  *far_sq = far_dx * far_dx + far_dy * far_dy;
}
}  // namespace

void NearestLightField::build(const std::vector<Eigen::Vector2d>& lights, double u0, double v0,
                              double width, double height, double cap) {
  cap_ = cap;
  cap_sq_ = cap * cap;
  cell_ = std::max(kMinCellPx, cap / kCellsPerCap);
  inv_cell_ = 1.0 / cell_;
  u0_ = u0;
  v0_ = v0;
  cols_ = std::max(1, static_cast<int>(std::ceil(width / cell_)));
  rows_ = std::max(1, static_cast<int>(std::ceil(height / cell_)));
  lights_.assign(lights.begin(), lights.end());
  const size_t cells = static_cast<size_t>(cols_) * rows_;
  fine_cols_ = cols_ * kFinePerCell;
  fine_cell_ = cell_ / kFinePerCell;
  memo_enabled_ = lights_.size() <= static_cast<size_t>(INT16_MAX);
  const size_t fine_cells = cells * kFinePerCell * kFinePerCell;
  // A new epoch invalidates every fine cell at once; when the counter wraps, the stale stamps
  // are cleared so that none of them can pass for current.
  if (++epoch_ == 0 || fine_.size() != fine_cells) {
    fine_.assign(fine_cells, FineCell{0, kAmbiguous});
    epoch_ = 1;
  }
  bound_sq_.assign(cells, cap_sq_);
  cell_start_.assign(cells + 1, 0);

  // Cells a light can be nearest to lie within the cap of it.
  const int reach = static_cast<int>(std::ceil(cap_ / cell_)) + 1;
  auto for_cells_near = [&](const Eigen::Vector2d& p, auto&& visit) {
    const int cx = static_cast<int>(std::floor((p.x() - u0_) * inv_cell_));
    const int cy = static_cast<int>(std::floor((p.y() - v0_) * inv_cell_));
    for (int gy = std::max(0, cy - reach); gy <= std::min(rows_ - 1, cy + reach); ++gy) {
      for (int gx = std::max(0, cx - reach); gx <= std::min(cols_ - 1, cx + reach); ++gx) {
        const double x_lo = u0_ + gx * cell_, y_lo = v0_ + gy * cell_;
        double near_sq, far_sq;
        rectangleDistances(p.x(), p.y(), x_lo, y_lo, x_lo + cell_, y_lo + cell_, &near_sq, &far_sq);
        visit(static_cast<size_t>(gy) * cols_ + gx, near_sq, far_sq);
      }
    }
  };
  // 1) The nearest light of every point of a cell is no farther than the best "farthest corner".
  for (const auto& p : lights_) {
    for_cells_near(p, [&](size_t cell, double, double far_sq) {
      bound_sq_[cell] = std::min(bound_sq_[cell], far_sq);
    });
  }
  // 2) A light whose nearest point of the cell is beyond that bound can never be the nearest.
  auto relevant = [&](size_t cell, double near_sq) { return near_sq <= bound_sq_[cell] && near_sq < cap_sq_; };
  for (const auto& p : lights_) {
    for_cells_near(p, [&](size_t cell, double near_sq, double) {
      if (relevant(cell, near_sq)) ++cell_start_[cell + 1];
    });
  }
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_lights_.resize(static_cast<size_t>(cell_start_[cells]));
  std::vector<int>& cursor = fill_cursor_;  // next free slot of each cell
  cursor.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < lights_.size(); ++i) {
    for_cells_near(lights_[i], [&](size_t cell, double near_sq, double) {
      if (relevant(cell, near_sq))
        cell_lights_[static_cast<size_t>(cursor[cell]++)] =
            CellLight{lights_[i].x(), lights_[i].y(), near_sq, static_cast<int>(i)};
    });
  }
  // Nearest to the cell first, so that a query stops at the first light that cannot beat the
  // best so far. Lists are short: insertion sort, stable, no allocation.
  for (size_t c = 0; c < cells; ++c) {
    // Nothing to sort in a list of one; and with no lights at all the storage is null.
    if (cell_start_[c + 1] - cell_start_[c] < 2) continue;
    CellLight* first = cell_lights_.data() + cell_start_[c];
    CellLight* last = cell_lights_.data() + cell_start_[c + 1];
    for (CellLight* it = first + 1; it < last; ++it) {
      const CellLight moving = *it;
      CellLight* hole = it;
      for (; hole > first && (hole - 1)->near_sq > moving.near_sq; --hole) *hole = *(hole - 1);
      *hole = moving;
    }
  }
  // The same lists in blocks of four; padding lights sit so far away that they never win.
  block_start_.assign(cells + 1, 0);
  for (size_t c = 0; c < cells; ++c) {
    const int count = cell_start_[c + 1] - cell_start_[c];
    block_start_[c + 1] = block_start_[c] + (count + kBlockLights - 1) / kBlockLights;
  }
  constexpr double kNeverNearest = 1e150;  // squared it is still finite and above any cap
  blocks_.resize(static_cast<size_t>(block_start_[cells]));
  for (size_t c = 0; c < cells; ++c) {
    const CellLight* first = cell_lights_.data() + cell_start_[c];
    const int count = cell_start_[c + 1] - cell_start_[c];
    for (int k = 0; k < count; k += kBlockLights) {
      LightBlock& block = blocks_[static_cast<size_t>(block_start_[c] + k / kBlockLights)];
      block.first_near_sq = first[k].near_sq;
      for (int j = 0; j < kBlockLights; ++j) {
        const bool real = k + j < count;
        block.u[j] = real ? first[k + j].u : kNeverNearest;
        block.v[j] = real ? first[k + j].v : kNeverNearest;
        block.index[j] = real ? first[k + j].index : -1;
      }
    }
  }
}

void NearestLightField::resolveFineCell(int fine, FineCell* f) const {
  const int fx = fine % fine_cols_, fy = fine / fine_cols_;
  const int cell = (fy / kFinePerCell) * cols_ + fx / kFinePerCell;
  const double x_lo = u0_ + fx * fine_cell_ - kFineMarginPx, y_lo = v0_ + fy * fine_cell_ - kFineMarginPx;
  const double x_hi = x_lo + fine_cell_ + 2.0 * kFineMarginPx, y_hi = y_lo + fine_cell_ + 2.0 * kFineMarginPx;
  const double centre_x = 0.5 * (x_lo + x_hi), centre_y = 0.5 * (y_lo + y_hi);
  const CellLight* const first = cell_lights_.data() + cell_start_[cell];
  const CellLight* const last = cell_lights_.data() + cell_start_[cell + 1];
  f->epoch = epoch_;
  // The coarse list holds every light that can be nearest within the cap anywhere in the cell.
  const CellLight* winner = nullptr;
  double winner_sq = 0.0, min_near_sq = cap_sq_;
  for (const CellLight* c = first; c < last; ++c) {
    double near_sq, far_sq;
    rectangleDistances(c->u, c->v, x_lo, y_lo, x_hi, y_hi, &near_sq, &far_sq);
    min_near_sq = std::min(min_near_sq, near_sq);
    const double du = c->u - centre_x, dv = c->v - centre_y;
    if (winner == nullptr || du * du + dv * dv < winner_sq) {
      winner = c;
      winner_sq = du * du + dv * dv;
    }
  }
  if (!(min_near_sq < cap_sq_)) {
    f->light = kNoLight;
    return;
  }
  // The light nearest to the centre is nearest everywhere in the fine cell when the whole cell
  // lies on its side of the bisector with every other light; a half-plane holds a rectangle
  // when it holds its four corners.
  const double corner_x[4] = {x_lo, x_hi, x_lo, x_hi}, corner_y[4] = {y_lo, y_lo, y_hi, y_hi};
  bool sole = true;
  for (const CellLight* c = first; c < last && sole; ++c) {
    if (c == winner) continue;
    for (int k = 0; k < 4; ++k) {
      const double wu = winner->u - corner_x[k], wv = winner->v - corner_y[k];
      const double cu = c->u - corner_x[k], cv = c->v - corner_y[k];
      sole = sole && wu * wu + wv * wv < cu * cu + cv * cv;
    }
  }
  f->light = sole ? static_cast<std::int16_t>(winner->index) : kAmbiguous;
}

}  // namespace beacon_landing
