#include "beacon_landing/core/nearest_light_field.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

namespace beacon_landing {

namespace {
// Cells of a quarter of the cap hold one to three lights in practice; smaller cells cost more to
// build than they save per query.
constexpr double kCellsPerCap = 4.0;
constexpr double kMinCellPx = 4.0;
// The cells within the cap of a light along one axis number at most 2 cap / cell + 2, with
// cap / cell <= kCellsPerCap: never more than 2 kMaxReach + 1 (build()'s per-axis arrays,
// reserve()'s candidates).
constexpr int kMaxReach = static_cast<int>(kCellsPerCap) + 2;
// A query point may sit this far outside its fine cell by rounding of the cell arithmetic (the
// AVX2 particle kernel's is in single precision: below 1e-4 px within 2000 px of the origin);
// the sole-light test allows for it.
constexpr double kFineMarginPx = 1e-3;
// Cells beyond the cap by less than this are still visited by build(): rounding of the cell
// arithmetic must not drop a candidate.
constexpr double kReachMarginCells = 1e-6;

/*! Along one axis, squared distances from a coordinate to the nearest and the farthest point of
 *  an interval: a rectangle's squared distances are the sums of its two axes'. */
inline void intervalDistancesSq(double p, double lo, double hi, double* near_sq, double* far_sq) {
  const double near = std::max(std::max(lo - p, 0.0), p - hi);
  const double far = std::max(std::abs(p - lo), std::abs(p - hi));
  *near_sq = near * near;
  *far_sq = far * far;
}

/*! Squared distances from a point to the nearest and the farthest point of a rectangle. */
inline void rectangleDistances(double px, double py, double x_lo, double y_lo, double x_hi, double y_hi,
                               double* near_sq, double* far_sq) {
  double near_x_sq, far_x_sq, near_y_sq, far_y_sq;
  intervalDistancesSq(px, x_lo, x_hi, &near_x_sq, &far_x_sq);
  intervalDistancesSq(py, y_lo, y_hi, &near_y_sq, &far_y_sq);
  *near_sq = near_x_sq + near_y_sq;
  *far_sq = far_x_sq + far_y_sq;
}
}  // namespace

void NearestLightField::reserve(size_t max_lights) {
  // A light is a candidate of at most (2 kMaxReach + 1)^2 cells; every block holds at least one of
  // them.
  const size_t side = 2 * static_cast<size_t>(kMaxReach) + 1;
  const size_t max_candidates = max_lights * side * side;
  lights_.reserve(max_lights);
  single_lights_.reserve(2 * max_lights);
  if (candidates_.size() < max_candidates) candidates_.resize(max_candidates);
  blocks_.reserve(max_candidates);
}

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
  single_lights_.resize(2 * lights_.size());
  for (size_t i = 0; i < lights_.size(); ++i) {
    single_lights_[2 * i] = static_cast<float>(lights_[i].x());
    single_lights_[2 * i + 1] = static_cast<float>(lights_[i].y());
  }
  const size_t cells = static_cast<size_t>(cols_) * rows_;
  fine_cols_ = cols_ * kFinePerCell;
  fine_cell_ = cell_ / kFinePerCell;
  memo_enabled_ = lights_.size() <= static_cast<size_t>(INT16_MAX);
  const size_t fine_cells = cells * kFinePerCell * kFinePerCell;
  // A new epoch invalidates every fine cell at once; when the counter wraps, the stale stamps
  // are cleared so that none of them can pass for current.
  if (++epoch_ == 0 || fine_.size() != fine_cells) {
    fine_.assign(fine_cells, FineCell{0.0f, 0.0f, 0, kAmbiguous, kAmbiguous, 0});
    epoch_ = 1;
  }
  bound_sq_.assign(cells, cap_sq_);

  // One geometric pass. The cells a light can be nearest to lie within the cap of it; the
  // nearest light of every point of a cell is no farther than the best "farthest corner". The
  // squared distances to a cell's rectangle are sums of a column's and a row's part, each worked
  // out once per light.
  double near_x_sq[2 * kMaxReach + 1], far_x_sq[2 * kMaxReach + 1];
  double* const bound = bound_sq_.data();
  // Written through a pointer, field by field: push_back assembled each candidate on the stack
  // and copied it in one wide load, which stalled on the narrower stores (a third of build()).
  reserve(lights_.size());
  Candidate* const candidates = candidates_.data();
  const double cap_sq = cap_sq_;
  size_t candidate_count = 0;
  // Cells whose nearest point is a cap or more away along one axis are skipped: they hold no
  // candidate, and their bound (at most the cap's square already) would not change. The margin
  // keeps a cell that rounding puts right at the cap.
  const double reach_cells = cap_ * inv_cell_ + kReachMarginCells;
  for (size_t i = 0; i < lights_.size(); ++i) {
    const Eigen::Vector2d& p = lights_[i];
    const double fx = (p.x() - u0_) * inv_cell_, fy = (p.y() - v0_) * inv_cell_;
    const int gx_begin = std::max(0, static_cast<int>(std::floor(fx - reach_cells)));
    const int gx_end = std::min(cols_ - 1, static_cast<int>(std::floor(fx + reach_cells))) + 1;
    const int gy_begin = std::max(0, static_cast<int>(std::floor(fy - reach_cells)));
    const int gy_end = std::min(rows_ - 1, static_cast<int>(std::floor(fy + reach_cells))) + 1;
    for (int gx = gx_begin; gx < gx_end; ++gx) {
      const double x_lo = u0_ + gx * cell_;
      intervalDistancesSq(p.x(), x_lo, x_lo + cell_, &near_x_sq[gx - gx_begin], &far_x_sq[gx - gx_begin]);
    }
    for (int gy = gy_begin; gy < gy_end; ++gy) {
      const double y_lo = v0_ + gy * cell_;
      double near_y_sq, far_y_sq;
      intervalDistancesSq(p.y(), y_lo, y_lo + cell_, &near_y_sq, &far_y_sq);
      for (int gx = gx_begin; gx < gx_end; ++gx) {
        const double near_sq = near_x_sq[gx - gx_begin] + near_y_sq;
        const double far_sq = far_x_sq[gx - gx_begin] + far_y_sq;
        const int cell = gy * cols_ + gx;
        bound[cell] = std::min(bound[cell], far_sq);
        if (near_sq < cap_sq) {
          Candidate& c = candidates[candidate_count++];
          c.cell = cell;
          c.light = static_cast<int>(i);
          c.near_sq = near_sq;
        }
      }
    }
  }
  // A light whose nearest point of the cell is beyond that bound can never be the nearest.
  // The relevant candidates are moved to the front, in order, without a branch per candidate.
  fill_count_.assign(cells, 0);
  size_t relevant_count = 0;
  for (size_t k = 0; k < candidate_count; ++k) {
    const Candidate c = candidates[k];
    const bool relevant = c.near_sq <= bound[static_cast<size_t>(c.cell)];
    candidates[relevant_count] = c;
    relevant_count += relevant;
    fill_count_[static_cast<size_t>(c.cell)] += relevant;
  }
  const Candidate* const candidates_end = candidates + relevant_count;
  block_start_.assign(cells + 1, 0);
  for (size_t c = 0; c < cells; ++c)
    block_start_[c + 1] = block_start_[c] + (fill_count_[c] + kBlockLights - 1) / kBlockLights;
  // Every slot starts as padding, so far away that it never wins (squared still finite).
  constexpr double kNeverNearest = 1e150;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LightBlock padding;
  std::fill(std::begin(padding.u), std::end(padding.u), kNeverNearest);
  std::fill(std::begin(padding.v), std::end(padding.v), kNeverNearest);
  std::fill(std::begin(padding.index), std::end(padding.index), -1);
  std::fill(std::begin(padding.near_sq), std::end(padding.near_sq), kInf);
  blocks_.assign(static_cast<size_t>(block_start_[cells]), padding);
  // Insertion in light order, nearest to the cell first: a query stops at the first light that
  // cannot beat the best so far. Lists are short, the insertion is stable, nothing allocates.
  std::fill(fill_count_.begin(), fill_count_.end(), 0);
  for (const Candidate* candidate = candidates; candidate < candidates_end; ++candidate) {
    const Candidate& c = *candidate;
    LightBlock* list = blocks_.data() + block_start_[static_cast<size_t>(c.cell)];
    int hole = fill_count_[static_cast<size_t>(c.cell)]++;
    for (; hole > 0; --hole) {
      const LightBlock& from = list[(hole - 1) / kBlockLights];
      const int lane = (hole - 1) % kBlockLights;
      if (!(from.near_sq[lane] > c.near_sq)) break;
      LightBlock& to = list[hole / kBlockLights];
      to.u[hole % kBlockLights] = from.u[lane];
      to.v[hole % kBlockLights] = from.v[lane];
      to.index[hole % kBlockLights] = from.index[lane];
      to.near_sq[hole % kBlockLights] = from.near_sq[lane];
    }
    LightBlock& to = list[hole / kBlockLights];
    to.u[hole % kBlockLights] = lights_[static_cast<size_t>(c.light)].x();
    to.v[hole % kBlockLights] = lights_[static_cast<size_t>(c.light)].y();
    to.index[hole % kBlockLights] = c.light;
    to.near_sq[hole % kBlockLights] = c.near_sq;
  }
}

void NearestLightField::resolveFineCell(int fine, FineCell* f) const {
  const int fx = fine % fine_cols_, fy = fine / fine_cols_;
  const int cell = (fy / kFinePerCell) * cols_ + fx / kFinePerCell;
  const double x_lo = u0_ + fx * fine_cell_ - kFineMarginPx, y_lo = v0_ + fy * fine_cell_ - kFineMarginPx;
  const double x_hi = x_lo + fine_cell_ + 2.0 * kFineMarginPx, y_hi = y_lo + fine_cell_ + 2.0 * kFineMarginPx;
  const double centre_x = 0.5 * (x_lo + x_hi), centre_y = 0.5 * (y_lo + y_hi);
  const LightBlock* const first = blocks_.data() + block_start_[cell];
  const LightBlock* const last = blocks_.data() + block_start_[cell + 1];
  f->epoch = epoch_;
  // The coarse list holds every light that can be nearest within the cap anywhere in the cell.
  int winner = -1;
  double winner_u = 0.0, winner_v = 0.0, winner_sq = 0.0, min_near_sq = cap_sq_;
  for (const LightBlock* b = first; b < last; ++b) {
    for (int k = 0; k < kBlockLights && b->index[k] >= 0; ++k) {
      double near_sq, far_sq;
      rectangleDistances(b->u[k], b->v[k], x_lo, y_lo, x_hi, y_hi, &near_sq, &far_sq);
      min_near_sq = std::min(min_near_sq, near_sq);
      const double du = b->u[k] - centre_x, dv = b->v[k] - centre_y;
      if (winner < 0 || du * du + dv * dv < winner_sq) {
        winner = b->index[k];
        winner_u = b->u[k];
        winner_v = b->v[k];
        winner_sq = du * du + dv * dv;
      }
    }
  }
  if (!(min_near_sq < cap_sq_)) {
    f->light = f->other = kNoLight;
    return;
  }
  // The light nearest to the centre beats another everywhere in the fine cell when the whole
  // cell lies on its side of their bisector; a half-plane holds a rectangle when it holds its
  // four corners. Every light but one beaten so: only those two can be nearest in the cell.
  const double corner_x[4] = {x_lo, x_hi, x_lo, x_hi}, corner_y[4] = {y_lo, y_lo, y_hi, y_hi};
  int rival = -1;
  for (const LightBlock* b = first; b < last; ++b) {
    for (int k = 0; k < kBlockLights && b->index[k] >= 0; ++k) {
      if (b->index[k] == winner) continue;
      bool beaten = true;
      for (int c = 0; c < 4; ++c) {
        const double wu = winner_u - corner_x[c], wv = winner_v - corner_y[c];
        const double cu = b->u[k] - corner_x[c], cv = b->v[k] - corner_y[c];
        beaten = beaten && wu * wu + wv * wv < cu * cu + cv * cv;
      }
      if (beaten) continue;
      if (rival >= 0) {
        f->light = f->other = kAmbiguous;
        return;
      }
      rival = b->index[k];
    }
  }
  f->light = static_cast<std::int16_t>(winner);
  f->other = static_cast<std::int16_t>(rival >= 0 ? rival : winner);
  f->u = single_lights_[2 * static_cast<size_t>(winner)];
  f->v = single_lights_[2 * static_cast<size_t>(winner) + 1];
}

}  // namespace beacon_landing
