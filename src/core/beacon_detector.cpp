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

/*! Median of nine by the classic 19-exchange network (Paeth): branch-free, several times
 *  cheaper than nth_element on a run of nine. */
float median9(float* p) {
  auto sort2 = [p](int a, int b) {
    const float lo = std::min(p[a], p[b]), hi = std::max(p[a], p[b]);
    p[a] = lo;
    p[b] = hi;
  };
  sort2(1, 2); sort2(4, 5); sort2(7, 8); sort2(0, 1); sort2(3, 4); sort2(6, 7);
  sort2(1, 2); sort2(4, 5); sort2(7, 8); sort2(0, 3); sort2(5, 8); sort2(4, 7);
  sort2(3, 6); sort2(1, 4); sort2(2, 5); sort2(4, 7); sort2(4, 2); sort2(6, 4);
  sort2(4, 2);
  return p[4];
}

/*! Accumulator wide enough for a block of pixels and their squares: 32 bits hold the squares of
 *  the largest block (window_px <= 512, so 170 x 170 pixels) of 8-bit data and let the compiler
 *  vectorise; 16-bit data needs 64. */
template <typename Pixel>
using BlockAccumulator = std::conditional_t<sizeof(Pixel) == 1, std::uint32_t, std::uint64_t>;

/*! Pass 1's inner loop: one image row added to the column sums, squares, maxima and saturated
 *  counts of its block row. */
template <typename Pixel, typename Accumulator>
BEACON_LANDING_VECTOR_CLONES void addRowToColumns(const Pixel* row, int width, Pixel saturated_value,
                                                  Accumulator* sum, Accumulator* sum_sq, Pixel* max,
                                                  std::uint32_t* saturated) {
  for (int x = 0; x < width; ++x) {
    const Accumulator v = row[x];
    sum[x] += v;
    sum_sq[x] += v * v;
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

}  // namespace

BeaconDetector::BeaconDetector(const DetectorConfig& config) : config_(config) {
  candidates_.reserve(static_cast<size_t>(config_.max_detections) * 4);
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
  columns8_.resize(width);
  columns16_.resize(width);
  peak_flags_.resize(static_cast<size_t>(width) + 8);
  hot_runs_.reserve(static_cast<size_t>((width + block - 1) / block));
  const size_t pixels = static_cast<size_t>(width) * height;
  if (region_visited_.size() < pixels) region_visited_.assign(pixels, 0);
  // Never more than the frame holds: the product of the largest blob and detection counts that
  // validate() accepts would be 64 GB (found by test/fuzz/fuzz_detector).
  const size_t blob = static_cast<size_t>(config_.max_blob_area_px);
  region_stack_.reserve(std::min(blob, pixels) * 4 + 16);
  visited_list_.reserve(std::min(blob * config_.max_detections * 4, pixels) + 64);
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
  using Accumulator = BlockAccumulator<Pixel>;
  ColumnScratch<Accumulator, Pixel>& columns = [this]() -> ColumnScratch<Accumulator, Pixel>& {
    if constexpr (sizeof(Pixel) == 1) return columns8_; else return columns16_;
  }();
  Accumulator* const col_sum = columns.sum.data();
  Accumulator* const col_sum_sq = columns.sum_sq.data();
  Pixel* const col_max = columns.max.data();
  std::uint32_t* const col_saturated = columns.saturated.data();
  int saturated = 0;
  for (int by = 0; by < bh; ++by) {
    std::fill(col_sum, col_sum + w, Accumulator{0});
    std::fill(col_sum_sq, col_sum_sq + w, Accumulator{0});
    std::fill(col_max, col_max + w, Pixel{0});
    std::fill(col_saturated, col_saturated + w, 0u);
    for (int y = by * block; y < std::min(h, (by + 1) * block); ++y)
      addRowToColumns(row(y), w, saturated_value, col_sum, col_sum_sq, col_max, col_saturated);
    for (int bx = 0; bx < bw; ++bx) {
      const int x_end = std::min(w, (bx + 1) * block);
      Accumulator s = 0, s2 = 0;
      Pixel m = 0;
      for (int x = bx * block; x < x_end; ++x) {
        s += col_sum[x];
        s2 += col_sum_sq[x];
        m = std::max(m, col_max[x]);
        saturated += static_cast<int>(col_saturated[x]);
      }
      const size_t i = static_cast<size_t>(by) * bw + bx;
      block_sum_[i] = static_cast<double>(s);
      block_sum_sq_[i] = static_cast<double>(s2);
      block_max_[i] = m;
    }
  }
  saturation_.saturated_pixels = saturated;
  for (int by = 0; by < bh; ++by) {
    const int rows = std::min(h, (by + 1) * block) - by * block;
    for (int bx = 0; bx < bw; ++bx) {
      const int cols = std::min(w, (bx + 1) * block) - bx * block;
      const size_t i = static_cast<size_t>(by) * bw + bx;
      const double n = static_cast<double>(rows) * cols;
      const double mean = block_sum_[i] / n;
      const double var = std::max(0.0, block_sum_sq_[i] / n - mean * mean);
      block_mean_[i] = static_cast<float>(mean / full_scale);
      block_std_[i] = static_cast<float>(std::sqrt(var) / full_scale);
    }
  }
  // Robust neighbourhood statistics and the per-block detection threshold.
  for (int by = 0; by < bh; ++by) {
    for (int bx = 0; bx < bw; ++bx) {
      float means[9], stds[9];
      int k = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = std::clamp(bx + dx, 0, bw - 1), ny = std::clamp(by + dy, 0, bh - 1);
          means[k] = block_mean_[static_cast<size_t>(ny) * bw + nx];
          stds[k] = block_std_[static_cast<size_t>(ny) * bw + nx];
          ++k;
        }
      }
      const size_t i = static_cast<size_t>(by) * bw + bx;
      robust_mean_[i] = median9(means);
      robust_std_[i] = std::max(median9(stds), static_cast<float>(kStdFloor));
      const double margin = std::max(config_.k_sigma * robust_std_[i], config_.min_contrast);
      block_threshold_[i] = static_cast<float>(std::min(full_scale, (robust_mean_[i] + margin) * full_scale));
    }
  }

  // Pass 2: local maxima above the threshold. Blocks whose maximum is below it are skipped
  // without a second look at their pixels; raster order is kept, so ties keep their winner.
  // Within a block the local-maximum test is branch-free over a run (vectorised), so clutter
  // costs a branch per maximum, not per bright pixel. A bounded min-heap keeps the strongest,
  // so ten thousand speckles cost a comparison each, not a growing list.
  const size_t keep = static_cast<size_t>(config_.max_detections) * 4;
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
          const double support = (up[x] - background) + (down[x] - background) + (r[x - 1] - background) +
                                 (r[x + 1] - background);
          if (support < config_.min_support * excess) continue;
          const Candidate c{static_cast<float>(excess / full_scale), x, y};
          if (candidates_.size() < keep) {
            candidates_.push_back(c);
            std::push_heap(candidates_.begin(), candidates_.end(), weaker);
          } else if (c.amplitude > candidates_.front().amplitude) {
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
  visited_list_.clear();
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
    double sum_w = 0.0, sum_wx = 0.0, sum_wy = 0.0;
    int area = 0;
    bool saturated_blob = false;
    region_stack_.clear();
    region_stack_.push_back(PixelXY{c.x, c.y});
    region_visited_[seed] = 1;
    visited_list_.push_back(static_cast<int>(seed));
    while (!region_stack_.empty() && area < config_.max_blob_area_px) {
      const int px = region_stack_.back().x, py = region_stack_.back().y;
      region_stack_.pop_back();
      const double v = row(py)[px];
      const double weight_v = v - background;
      sum_w += weight_v;
      sum_wx += weight_v * px;
      sum_wy += weight_v * py;
      saturated_blob |= (row(py)[px] >= saturated_value);
      ++area;
      const int nx[4] = {px - 1, px + 1, px, px};
      const int ny[4] = {py, py, py - 1, py + 1};
      for (int k = 0; k < 4; ++k) {
        if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
        const size_t n_idx = static_cast<size_t>(ny[k]) * w + nx[k];
        if (region_visited_[n_idx] || row(ny[k])[nx[k]] < region_floor) continue;
        region_visited_[n_idx] = 1;
        visited_list_.push_back(static_cast<int>(n_idx));
        region_stack_.push_back(PixelXY{nx[k], ny[k]});
      }
    }
    // A small region's centroid is refined over its 5x5 surroundings: the half-maximum region of
    // a sub-pixel PSF is lopsided, its weighted neighbourhood is not.
    if (area <= 4) {
      sum_w = sum_wx = sum_wy = 0.0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int px = std::clamp(c.x + dx, 0, w - 1), py = std::clamp(c.y + dy, 0, h - 1);
          const double weight_v = std::max(0.0, row(py)[px] - background);
          sum_w += weight_v;
          sum_wx += weight_v * px;
          sum_wy += weight_v * py;
        }
      }
    }
    if (!(sum_w > 0.0)) continue;
    Detection d;
    d.u = sum_wx / sum_w;
    d.v = sum_wy / sum_w;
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
  for (int idx : visited_list_) region_visited_[static_cast<size_t>(idx)] = 0;
}

template void BeaconDetector::detectTyped<std::uint8_t>(const GreyImageView&, std::vector<Detection>*);
template void BeaconDetector::detectTyped<std::uint16_t>(const GreyImageView&, std::vector<Detection>*);

}  // namespace beacon_landing
