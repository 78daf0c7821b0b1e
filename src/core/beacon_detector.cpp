#include "beacon_landing/core/beacon_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "beacon_landing/core/vector_clones.hpp"

namespace beacon_landing {

namespace {

// The neighbourhood is 3x3 blocks; block statistics are the median of the 3x3 block means and
// standard deviations around a block, so a bright blob filling one block does not inflate the
// spread that it is measured against (a plain window's std grows with the blob itself).
constexpr int kNeighbourBlocks = 3;
// Below this the std of a block is quantisation noise, not texture; full scale fraction.
constexpr double kStdFloor = 1.0 / 1024.0;
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "pass 2 reads its peak flags as little-endian words");

/*! Candidates pass 2 keeps for pass 3: four per detection wanted, for the ones that turn out to
 *  be parts of a stronger light. */
size_t candidatesKept(const DetectorConfig& config) { return static_cast<size_t>(config.max_detections) * 4; }

/*! Medians of nine, elementwise over nine rows of \p n values (row k at rows + k * n), by the
 *  classic 19-exchange network (Paeth); afterwards row 4 holds the medians. An exchange is a
 *  min and a max down two whole rows, so every step is one vectorised loop. */
BEACON_LANDING_VECTOR_CLONES void median9Rows(float* rows, int n) {
  auto sort2 = [rows, n](int a, int b) {
    float* const ra = rows + static_cast<std::ptrdiff_t>(a) * n;
    float* const rb = rows + static_cast<std::ptrdiff_t>(b) * n;
    for (int i = 0; i < n; ++i) {
      const float lo = std::min(ra[i], rb[i]), hi = std::max(ra[i], rb[i]);
      ra[i] = lo;
      rb[i] = hi;
    }
  };
  sort2(1, 2); sort2(4, 5); sort2(7, 8); sort2(0, 1); sort2(3, 4); sort2(6, 7);
  sort2(1, 2); sort2(4, 5); sort2(7, 8); sort2(0, 3); sort2(5, 8); sort2(4, 7);
  sort2(3, 6); sort2(1, 4); sort2(2, 5); sort2(4, 7); sort2(4, 2); sort2(6, 4);
  sort2(4, 2);
}

/*! The 3x3 neighbourhoods of all bw x bh blocks as nine rows of bw * bh values (neighbour k of
 *  block i at out[k * bw * bh + i]), clamped at the borders: the values are first copied into
 *  \p padded, (bw + 2) x (bh + 2) with the border replicated, so that each neighbour row is a
 *  run of plain copies. */
void gatherNeighbours(const float* values, int bw, int bh, float* padded, float* out) {
  const int pw = bw + 2;
  for (int py = 0; py < bh + 2; ++py) {
    const float* const source = values + static_cast<size_t>(std::clamp(py - 1, 0, bh - 1)) * bw;
    float* const target = padded + static_cast<size_t>(py) * pw;
    target[0] = source[0];
    std::copy(source, source + bw, target + 1);
    target[bw + 1] = source[bw - 1];
  }
  const size_t blocks = static_cast<size_t>(bw) * bh;
  int k = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx, ++k) {
      for (int by = 0; by < bh; ++by) {
        const float* const source = padded + static_cast<size_t>(by + 1 + dy) * pw + 1 + dx;
        std::copy(source, source + bw, out + k * blocks + static_cast<size_t>(by) * bw);
      }
    }
  }
}

/*! Mean and standard deviation, fractions of \p full_scale, of \p count blocks of \p pixels
 *  pixels each from their sums and sums of squares. */
BEACON_LANDING_VECTOR_CLONES void blockMoments(const double* sum, const double* sum_sq, int count, double pixels,
                                               double full_scale, float* mean_out, float* std_out) {
  for (int i = 0; i < count; ++i) {
    const double mean = sum[i] / pixels;
    const double var = std::max(0.0, sum_sq[i] / pixels - mean * mean);
    mean_out[i] = static_cast<float>(mean / full_scale);
    std_out[i] = static_cast<float>(std::sqrt(var) / full_scale);
  }
}

/*! Each block's detection threshold, in pixel units: k robust standard deviations (floored) but
 *  at least the contrast floor above the robust mean, at most full scale. */
BEACON_LANDING_VECTOR_CLONES void blockThresholds(const float* robust_mean, const float* median_std, int count,
                                                  const DetectorConfig& config, double full_scale,
                                                  float* robust_std, float* threshold) {
  const float std_floor = static_cast<float>(kStdFloor);
  const double k_sigma = config.k_sigma, min_contrast = config.min_contrast;
  for (int i = 0; i < count; ++i) {
    robust_std[i] = std::max(median_std[i], std_floor);
    const double margin = std::max(k_sigma * robust_std[i], min_contrast);
    threshold[i] = static_cast<float>(std::min(full_scale, (robust_mean[i] + margin) * full_scale));
  }
}

/*! Pass 1's inner loop: one image row added to the column sums, squares, maxima and saturated
 *  counts of its block row. A pixel's square is taken in the narrow type (an 8-bit square fits
 *  16 bits), which vectorises to a plain multiply instead of a widening one. */
template <typename Pixel, typename Columns>
BEACON_LANDING_VECTOR_CLONES void addRowToColumns(const Pixel* row, int width, Pixel saturated_value,
                                                  typename Columns::Square* sum,
                                                  typename Columns::SquareSum* sum_sq, Pixel* max,
                                                  std::uint8_t* saturated) {
  using Square = typename Columns::Square;
  for (int x = 0; x < width; ++x) {
    const Square v = row[x];
    sum[x] += v;
    sum_sq[x] += static_cast<Square>(v * v);
    max[x] = std::max(max[x], row[x]);
    saturated[x] += row[x] >= saturated_value;
  }
}

/*! Pass 2's inner loop: flags the local maxima at or above their column's \p level in [x_begin, x_end) of
 *  \p row, branch-free. Strict against earlier neighbours in raster order, non-strict against
 *  later ones: exactly one pixel of a flat plateau (a saturated blob) survives. */
template <typename Pixel>
BEACON_LANDING_VECTOR_CLONES void flagPeaks(const Pixel* up, const Pixel* row, const Pixel* down, int x_begin,
                                            int x_end, const Pixel* level, std::uint8_t* is_peak) {
  for (int x = x_begin; x < x_end; ++x) {
    const Pixel v = row[x];
    is_peak[x] = (v >= level[x]) & (v > up[x - 1]) & (v > up[x]) & (v > up[x + 1]) & (v > row[x - 1]) &
                 (v >= row[x + 1]) & (v >= down[x - 1]) & (v >= down[x]) & (v >= down[x + 1]);
  }
}

/*! Weighted sums over a light's pixels: its centroid and the second moments about it. */
struct RegionMoments {
  double w = 0.0, wx = 0.0, wy = 0.0, wxx = 0.0, wxy = 0.0, wyy = 0.0;

  void add(double weight, double x, double y) {
    w += weight;
    wx += weight * x;
    wy += weight * y;
    wxx += weight * x * x;
    wxy += weight * x * y;
    wyy += weight * y * y;
  }

  /*! Sets the centroid and the spread of \p d; needs w > 0. */
  void describe(Detection* d) const {
    d->u = wx / w;
    d->v = wy / w;
    d->spread_uu = static_cast<float>(std::max(0.0, wxx / w - d->u * d->u));
    d->spread_uv = static_cast<float>(wxy / w - d->u * d->v);
    d->spread_vv = static_cast<float>(std::max(0.0, wyy / w - d->v * d->v));
  }
};

}  // namespace

BeaconDetector::BeaconDetector(const DetectorConfig& config) : config_(config) {
  candidates_.reserve(candidatesKept(config_));
}

void BeaconDetector::reserve(int width, int height) {
  const int block = std::max(2, config_.window_px / kNeighbourBlocks);
  const size_t blocks =
      static_cast<size_t>((width + block - 1) / block) * static_cast<size_t>((height + block - 1) / block);
  for (auto* v : {&block_mean_, &block_std_, &block_threshold_, &robust_mean_, &robust_std_})
    v->resize(blocks);
  block_sum_.resize(blocks);
  block_sum_sq_.resize(blocks);
  block_max_.resize(blocks);
  neighbour_rows_.resize(9 * blocks);
  padded_blocks_.resize(static_cast<size_t>((width + block - 1) / block + 2) * ((height + block - 1) / block + 2));
  columns8_.resize(width);
  columns16_.resize(width);
  peak_flags_.resize(static_cast<size_t>(width) + 8);
  hot_runs_.reserve(static_cast<size_t>((width + block - 1) / block));
  const size_t pixels = static_cast<size_t>(width) * height;
  if (region_visited_.size() < pixels) region_visited_.assign(pixels, 0);
  // Never more than the frame holds: the product of the largest blob and detection counts that
  // validate() accepts would be 64 GB (found by test/fuzz/fuzz_detector).
  const size_t blob = static_cast<size_t>(config_.max_blob_area_px);
  // Sized, not reserved: pass 3 writes one entry past each list's end before it knows whether the
  // entry counts. A region pops at most max_blob_area_px pixels and pushes at most four each (so
  // marks at most 3 blob + 2 visited), and a pixel is visited at most once a frame.
  region_stack_.resize(std::min(blob, pixels) * 4 + 16);
  visited_list_.resize(std::min(candidatesKept(config_) * (3 * blob + 2), pixels) + 1);
}

void BeaconDetector::detect(const GreyImageView& image, std::vector<Detection>* detections) {
  detections->clear();
  saturation_ = SaturationStats();
  if (image.data == nullptr || image.width < 3 || image.height < 3) return;
  reserve(image.width, image.height);
  if (image.bits_per_pixel == 16) {
    detectTyped<std::uint16_t>(image, detections);
  } else {
    detectTyped<std::uint8_t>(image, detections);
  }
}

template <typename Pixel>
void BeaconDetector::detectTyped(const GreyImageView& image, std::vector<Detection>* detections) {
  const int w = image.width, h = image.height;
  const int block = std::max(2, config_.window_px / kNeighbourBlocks);
  const int bw = (w + block - 1) / block, bh = (h + block - 1) / block;
  const int bits = sizeof(Pixel) == 1 ? 8 : (config_.significant_bits > 0 ? config_.significant_bits : 16);
  const double full_scale = static_cast<double>((1u << bits) - 1u);
  const Pixel saturated_value = static_cast<Pixel>(full_scale);
  auto row = [&image](int y) {
    return reinterpret_cast<const Pixel*>(image.data + static_cast<size_t>(y) * image.step);
  };

  // Pass 1: per-block sums, maxima and the saturated pixel count for exposure control. Each
  // block row is first summed down the columns, whole image rows at a time (one vectorised loop
  // with no block structure), then across each block's columns.
  using Columns = ColumnScratch<Pixel>;
  using Accumulator = typename Columns::SquareSum;
  Columns& columns = [this]() -> Columns& {
    if constexpr (sizeof(Pixel) == 1) return columns8_; else return columns16_;
  }();
  typename Columns::Square* const col_sum = columns.sum.data();
  Accumulator* const col_sum_sq = columns.sum_sq.data();
  Pixel* const col_max = columns.max.data();
  std::uint8_t* const col_saturated = columns.saturated.data();
  int saturated = 0;
  for (int by = 0; by < bh; ++by) {
    std::fill(col_sum, col_sum + w, 0);
    std::fill(col_sum_sq, col_sum_sq + w, Accumulator{0});
    std::fill(col_max, col_max + w, Pixel{0});
    std::fill(col_saturated, col_saturated + w, 0);
    for (int y = by * block; y < std::min(h, (by + 1) * block); ++y)
      addRowToColumns<Pixel, Columns>(row(y), w, saturated_value, col_sum, col_sum_sq, col_max, col_saturated);
    for (int bx = 0; bx < bw; ++bx) {
      const int x_end = std::min(w, (bx + 1) * block);
      Accumulator s = 0, s2 = 0;
      Pixel m = 0;
      for (int x = bx * block; x < x_end; ++x) {
        s += col_sum[x];
        s2 += col_sum_sq[x];
        m = std::max(m, col_max[x]);
        saturated += col_saturated[x];
      }
      const size_t i = static_cast<size_t>(by) * bw + bx;
      block_sum_[i] = static_cast<double>(s);
      block_sum_sq_[i] = static_cast<double>(s2);
      block_max_[i] = m;
    }
  }
  saturation_.saturated_pixels = saturated;
  for (int by = 0; by < bh; ++by) {
    const size_t first = static_cast<size_t>(by) * bw;
    const double rows = std::min(h, (by + 1) * block) - by * block;
    const int last_cols = w - (bw - 1) * block;  // the last block column may be narrower
    blockMoments(&block_sum_[first], &block_sum_sq_[first], bw - 1, rows * block, full_scale, &block_mean_[first],
                 &block_std_[first]);
    blockMoments(&block_sum_[first + bw - 1], &block_sum_sq_[first + bw - 1], 1, rows * last_cols, full_scale,
                 &block_mean_[first + bw - 1], &block_std_[first + bw - 1]);
  }
  // Robust neighbourhood statistics and the per-block detection threshold.
  const int blocks = bw * bh;
  float* const neighbours = neighbour_rows_.data();
  gatherNeighbours(block_mean_.data(), bw, bh, padded_blocks_.data(), neighbours);
  median9Rows(neighbours, blocks);
  std::copy(neighbours + 4 * blocks, neighbours + 5 * blocks, robust_mean_.begin());
  gatherNeighbours(block_std_.data(), bw, bh, padded_blocks_.data(), neighbours);
  median9Rows(neighbours, blocks);
  blockThresholds(robust_mean_.data(), neighbours + 4 * blocks, blocks, config_, full_scale, robust_std_.data(),
                  block_threshold_.data());

  // Pass 2: local maxima above the threshold. Blocks whose maximum is below it are skipped
  // without a second look at their pixels; raster order is kept, so ties keep their winner.
  // Within a block the local-maximum test is branch-free over a run (vectorised), so clutter
  // costs a branch per maximum, not per bright pixel. A bounded min-heap keeps the strongest,
  // so ten thousand speckles cost a comparison each, not a growing list.
  const size_t keep = candidatesKept(config_);
  candidates_.clear();
  auto weaker = [](const Candidate& a, const Candidate& b) { return a.amplitude > b.amplitude; };
  std::uint8_t* const is_peak = peak_flags_.data();
  Pixel* const level = columns.level.data();
  int hot_row = -1;  // the block row hot_runs_ lists the runs of
  for (int y = 1; y < h - 1; ++y) {
    const Pixel* up = row(y - 1);
    const Pixel* r = row(y);
    const Pixel* down = row(y + 1);
    const int by = y / block;
    if (by != hot_row) {
      // Once per block row: the hot blocks, merged into runs so that the peak test sweeps each
      // run in one loop, and each column's level (an integer pixel is at or above the threshold
      // exactly when it reaches its ceiling).
      hot_row = by;
      hot_runs_.clear();
      for (int bx = 0; bx < bw; ++bx) {
        const size_t bi = static_cast<size_t>(by) * bw + bx;
        if (!(block_max_[bi] >= block_threshold_[bi])) continue;
        const int x_begin = std::max(1, bx * block), x_end = std::min(w - 1, (bx + 1) * block);
        if (x_begin >= x_end) continue;
        std::fill(level + x_begin, level + x_end, static_cast<Pixel>(std::ceil(block_threshold_[bi])));
        if (!hot_runs_.empty() && hot_runs_.back().end == x_begin) {
          hot_runs_.back().end = x_end;
        } else {
          hot_runs_.push_back(ColumnRun{x_begin, x_end});
        }
      }
    }
    for (const ColumnRun& run : hot_runs_) {
      flagPeaks(up, r, down, run.begin, run.end, level, is_peak);
      // Peaks are rare: the flags are read eight at a time (little-endian: flag k is byte k), and
      // only set ones are looked at.
      for (int x8 = run.begin; x8 < run.end; x8 += 8) {
        std::uint64_t flags;
        std::memcpy(&flags, is_peak + x8, sizeof flags);
        if (run.end - x8 < 8) flags &= (std::uint64_t{1} << (8 * (run.end - x8))) - 1;  // beyond the run: stale
        while (flags != 0) {
          const int x = x8 + (__builtin_ctzll(flags) >> 3);
          flags &= flags - 1;  // each flag is 0 or 1: this clears the lowest set one
          const size_t bi = static_cast<size_t>(by) * bw + x / block;
          const double background = robust_mean_[bi] * full_scale;
          // A light spreads over its neighbours (a PSF is wider than a pixel); a lone hot pixel
          // or a noise spike does not.
          const double excess = r[x] - background;
          const Candidate c{static_cast<float>(excess / full_scale), x, y};
          const bool full = candidates_.size() >= keep;
          if (full && !(c.amplitude > candidates_.front().amplitude)) continue;  // weaker than all kept
          const double support = (up[x] - background) + (down[x] - background) + (r[x - 1] - background) +
                                 (r[x + 1] - background);
          if (support < config_.min_support * excess) continue;
          if (!full) {
            candidates_.push_back(c);
            std::push_heap(candidates_.begin(), candidates_.end(), weaker);
          } else {
            std::pop_heap(candidates_.begin(), candidates_.end(), weaker);
            candidates_.back() = c;
            std::push_heap(candidates_.begin(), candidates_.end(), weaker);
          }
        }
      }
    }
  }
  std::sort(candidates_.begin(), candidates_.end(),
            [](const Candidate& a, const Candidate& b) { return a.amplitude > b.amplitude; });

  // Pass 3: centroid region of each candidate, strongest first; a candidate inside an earlier
  // one's region, or too close to an accepted light, is the same light.
  size_t visited_count = 0;
  const double min_sep_sq = config_.min_separation_px * config_.min_separation_px;
  for (const Candidate& c : candidates_) {
    if (static_cast<int>(detections->size()) >= config_.max_detections) break;
    const size_t seed = static_cast<size_t>(c.y) * w + c.x;
    if (region_visited_[seed]) continue;
    const size_t bi = static_cast<size_t>(c.y / block) * bw + c.x / block;
    const double background = robust_mean_[bi] * full_scale;
    const double peak = row(c.y)[c.x];
    // Pixels above half of the peak's height belong to the light (half maximum of the PSF).
    const double region_floor = background + 0.5 * (peak - background);
    RegionMoments moments;
    int area = 0;
    bool saturated_blob = false;
    size_t stack_size = 0;
    region_stack_[stack_size++] = PixelXY{c.x, c.y};
    region_visited_[seed] = 1;
    visited_list_[visited_count++] = static_cast<std::uint32_t>(seed);
    // The flood fill is branch-free per neighbour (whether it joins the region is unpredictable):
    // a neighbour beyond the border is clamped onto the pixel itself, which is already visited,
    // and the stacks' tops advance by whether it joined.
    while (stack_size > 0 && area < config_.max_blob_area_px) {
      const PixelXY p = region_stack_[--stack_size];
      const Pixel value = row(p.y)[p.x];
      moments.add(static_cast<double>(value) - background, p.x, p.y);
      saturated_blob |= (value >= saturated_value);
      ++area;
      const PixelXY neighbours[4] = {{std::max(p.x - 1, 0), p.y},
                                     {std::min(p.x + 1, w - 1), p.y},
                                     {p.x, std::max(p.y - 1, 0)},
                                     {p.x, std::min(p.y + 1, h - 1)}};
      for (const PixelXY& n : neighbours) {
        const size_t n_idx = static_cast<size_t>(n.y) * w + n.x;
        const double neighbour_value = row(n.y)[n.x];
        const bool joins = (region_visited_[n_idx] == 0) & (neighbour_value >= region_floor);
        region_visited_[n_idx] |= static_cast<std::uint8_t>(joins);
        visited_list_[visited_count] = static_cast<std::uint32_t>(n_idx);
        visited_count += joins;
        region_stack_[stack_size] = n;
        stack_size += joins;
      }
    }
    // A small region's centroid is refined over its 5x5 surroundings: the half-maximum region of
    // a sub-pixel PSF is lopsided, its weighted neighbourhood is not.
    if (area <= 4) {
      moments = RegionMoments();
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int px = std::clamp(c.x + dx, 0, w - 1), py = std::clamp(c.y + dy, 0, h - 1);
          moments.add(std::max(0.0, row(py)[px] - background), px, py);
        }
      }
    }
    if (!(moments.w > 0.0)) continue;
    Detection d;
    moments.describe(&d);
    bool duplicate = false;
    for (const Detection& other : *detections) {
      const double du = other.u - d.u, dv = other.v - d.v;
      if (du * du + dv * dv < min_sep_sq) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) continue;
    d.peak = static_cast<float>(peak / full_scale);
    d.amplitude = c.amplitude;
    d.contrast = c.amplitude / robust_std_[bi];
    d.area_px = area;
    d.saturated = saturated_blob;
    if (saturated_blob) saturation_.largest_saturated_blob_px = std::max(saturation_.largest_saturated_blob_px, area);
    detections->push_back(d);
  }
  // Leave the visited mask clean for the next frame at the cost of what was touched.
  for (size_t i = 0; i < visited_count; ++i) region_visited_[visited_list_[i]] = 0;
}

template void BeaconDetector::detectTyped<std::uint8_t>(const GreyImageView&, std::vector<Detection>*);
template void BeaconDetector::detectTyped<std::uint16_t>(const GreyImageView&, std::vector<Detection>*);

}  // namespace beacon_landing
