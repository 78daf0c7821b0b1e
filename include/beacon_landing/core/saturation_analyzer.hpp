#pragma once
/*! \file saturation_analyzer.hpp
 *  The saturation statistics exposure control needs, measured only around the detected lights:
 *  each saturated light's connected component of saturated pixels is flood-filled (bounded), so
 *  the cost scales with the lights' area, not the frame's. Sun glare or a saturated sky away from
 *  every light does not count: the law is about the beacons.
 */

#include <cstdint>
#include <vector>

#include "beacon_landing/core/beacon_detector.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

/*! One frame as exposure control sees it. */
struct ExposureObservation {
  bool valid = false;                 // a frame with pixels was analysed
  int lights = 0;                     // detections in the frame
  int saturated_lights = 0;           // detections whose saturated component was found
  int saturated_pixels = 0;           // in those components, each counted once
  int largest_saturated_blob_px = 0;  // the largest of them (capped at the analyser's bound)
  double brightest_peak = 0.0;        // highest detection peak, fraction of full scale
};

class SaturationAnalyzer {
 public:
  /*! \p max_component_px bounds each flood fill: a component that reaches it is reported at
   *  this size, which is already far beyond any sensible blob limit. */
  explicit SaturationAnalyzer(int max_component_px = 4096);

  /*! \p significant_bits as the detector's (0: all bits of the pixel type) sets the saturated
   *  value. An image without pixels gives an observation with valid = false. */
  ExposureObservation analyze(const GreyImageView& image, const std::vector<Detection>& detections,
                              int significant_bits);

 private:
  template <typename Pixel>
  void analyzeTyped(const GreyImageView& image, const std::vector<Detection>& detections, unsigned saturated_value,
                    ExposureObservation* observation);

  int max_component_px_;
  std::vector<std::uint8_t> visited_;  // per pixel; cleared through touched_ after each frame
  std::vector<int> touched_;
  std::vector<int> stack_;
};

}  // namespace beacon_landing
