#pragma once
/*! \file beacon_detector.hpp
 *  The paper's light-source detector (its Fig. 3): local maxima standing more than k local
 *  standard deviations above their neighbourhood, with an absolute contrast floor, sub-pixel
 *  centroids and a cap on the count so clutter cannot blow up the time per frame.
 *
 *  Cost is one pass over the image for block statistics and one thresholded pass for maxima;
 *  everything after that scales with the number of candidates, which the cap bounds.
 */

#include <cstdint>
#include <type_traits>
#include <vector>

#include "beacon_landing/core/estimator_config.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

struct Detection {
  double u = 0.0, v = 0.0;   // sub-pixel centroid, raw image pixels (pixel centres at integers)
  float peak = 0.0f;         // peak intensity, fraction of full scale
  float contrast = 0.0f;     // (peak - local mean) / local std
  float amplitude = 0.0f;    // peak - local mean, fraction of full scale; the ranking key
  int area_px = 0;           // pixels in the centroid region
  // Weighted second moments of the centroid region about the centroid, px^2: a point source's
  // blob is round, two lights merged into one blob are drawn out along the line between them.
  float spread_uu = 0.0f, spread_uv = 0.0f, spread_vv = 0.0f;
  bool saturated = false;    // the peak is at the encoding's maximum
};

/*! Saturation statistics of a frame, for exposure control. */
struct SaturationStats {
  int saturated_pixels = 0;
  int largest_saturated_blob_px = 0;  // among detections' centroid regions
};

class BeaconDetector {
 public:
  explicit BeaconDetector(const DetectorConfig& config);

  /*! Sizes the internal buffers for frames up to this size, so detect() does not allocate. */
  void reserve(int width, int height);

  /*! Finds the lights in a grey frame; \p detections is cleared first, sorted strongest first. */
  void detect(const GreyImageView& image, std::vector<Detection>* detections);

  const SaturationStats& saturation() const { return saturation_; }
  const DetectorConfig& config() const { return config_; }

 private:
  template <typename Pixel>
  void detectTyped(const GreyImageView& image, std::vector<Detection>* detections);

  DetectorConfig config_;
  SaturationStats saturation_;
  // Per-block statistics and the threshold derived from them (one entry per block).
  std::vector<float> block_mean_, block_std_, block_threshold_, robust_mean_, robust_std_;
  std::vector<double> block_sum_, block_sum_sq_;
  std::vector<std::uint16_t> block_max_;
  std::vector<float> neighbour_rows_;  // the nine neighbours of every block, nine rows
  std::vector<float> padded_blocks_;   // one block statistic with its border replicated
  /*! Per image column, pass 1's sums, squares, maximum and saturated count down one block row.
   *  A block has at most 170 rows (window_px <= 512): the sum of 8-bit pixels fits 16 bits and
   *  that of their squares 32 (16-bit pixels need twice as many), the saturated count 8. */
  template <typename Pixel>
  struct ColumnScratch {
    using Square = std::conditional_t<sizeof(Pixel) == 1, std::uint16_t, std::uint32_t>;  // also the column sum
    using SquareSum = std::conditional_t<sizeof(Pixel) == 1, std::uint32_t, std::uint64_t>;
    std::vector<Square> sum;
    std::vector<SquareSum> sum_sq;
    std::vector<Pixel> max;
    std::vector<std::uint8_t> saturated;
    std::vector<Pixel> level;  // pass 2: per column, the lowest value that reaches its block's threshold
    void resize(int width) {
      const size_t n = static_cast<size_t>(width);
      sum.resize(n);
      sum_sq.resize(n);
      max.resize(n);
      saturated.resize(n);
      level.resize(n);
    }
  };
  ColumnScratch<std::uint8_t> columns8_;
  ColumnScratch<std::uint16_t> columns16_;
  std::vector<std::uint8_t> peak_flags_;  // pass 2: local-maximum flags of a run, per column (+8 padding)
  struct ColumnRun {
    int begin, end;
  };
  std::vector<ColumnRun> hot_runs_;  // pass 2: runs of adjacent blocks of a block row that reach their threshold
  struct Candidate {
    float amplitude;
    int x, y;
  };
  std::vector<Candidate> candidates_;
  struct PixelXY {
    int x, y;
  };
  std::vector<PixelXY> region_stack_;  // coordinates, not indices: no division per pixel
  std::vector<std::uint32_t> visited_list_;  // pixel indices (frames below 2^32 pixels)
  std::vector<std::uint8_t> region_visited_;
};

}  // namespace beacon_landing
