/*! \file exposure_benchmark.cpp
 *  Exposure control's share of the frame budget (target: well under 0.05 ms at 640x512): the
 *  saturation analysis and one step of the law on a near-runway worst case, 64 saturated lights
 *  (detector/max_detections) of 40 px each and 4 of them blooming along 300 px columns, and on a
 *  closed-loop case, 16 saturated lights of 5 px (the blob target near the runway).
 *  Registered into beacon_landing_benchmarks (its main() runs every registered benchmark).
 */

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "beacon_landing/core/exposure_controller.hpp"
#include "beacon_landing/core/saturation_analyzer.hpp"

namespace {

using namespace beacon_landing;

constexpr int kWidth = 640, kHeight = 512;
constexpr int kLights = 64;
constexpr int kBloomingLights = 4;
constexpr int kBloomLengthPx = 300;

struct SaturatedFrame {
  std::vector<std::uint8_t> pixels = std::vector<std::uint8_t>(static_cast<size_t>(kWidth) * kHeight, 40);
  std::vector<Detection> lights;

  /*! Discs of radius^2 <= \p radius_sq; the first \p blooming ones with a streak below. */
  SaturatedFrame(int count, int radius_sq, int blooming) {
    for (int i = 0; i < count; ++i) {
      const int cx = 20 + (i % 16) * 38, cy = 40 + (i / 16) * 110;
      for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx)
          if (dx * dx + dy * dy <= radius_sq) pixels[static_cast<size_t>(cy + dy) * kWidth + cx + dx] = 255;
      if (i < blooming) {
        for (int y = cy; y < cy + kBloomLengthPx && y < kHeight; ++y) pixels[static_cast<size_t>(y) * kWidth + cx] = 255;
      }
      Detection d;
      d.u = cx + 0.3;
      d.v = cy - 0.2;
      d.peak = 1.0f;
      d.saturated = true;
      lights.push_back(d);
    }
  }
  GreyImageView view() const {
    GreyImageView v;
    v.data = pixels.data();
    v.width = kWidth;
    v.height = kHeight;
    v.step = kWidth;
    return v;
  }
};

void BM_ExposureControlPerFrame(benchmark::State& state) {
  const bool worst_case = state.range(0) == 1;
  const SaturatedFrame frame = worst_case ? SaturatedFrame(kLights, 12, kBloomingLights) : SaturatedFrame(16, 1, 0);
  SaturationAnalyzer analyzer;
  ExposureController controller{ExposureConfig()};
  FrameResult estimate;
  estimate.state = EstimatorState::kTracking;
  estimate.distance_to_landing_point_m = 60.0;
  int saturated_pixels = 0;
  for (auto _ : state) {
    const ExposureObservation observation = analyzer.analyze(frame.view(), frame.lights, 0);
    benchmark::DoNotOptimize(controller.update(observation, &estimate));
    saturated_pixels = observation.saturated_pixels;
  }
  state.counters["saturated_px"] = saturated_pixels;
}
// Argument 1: the worst case; 0: the closed-loop case.
BENCHMARK(BM_ExposureControlPerFrame)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
