// libFuzzer harness (issue 6, "Fuzzing and sanitizers"): arbitrary bytes as a grey image of
// arbitrary size (up to 1280 x 1280), bit depth (8/16) and row step, run through
// BeaconDetector::detect with a DetectorConfig inside the ranges EstimatorConfig::validate()
// accepts, then the detections through a CameraModel with arbitrary K/D (what
// cameraModelFromInfo would pass on) into NearestLightField, and queries on the field.
// Build and run: scripts/run_fuzz.sh
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "beacon_landing/core/beacon_detector.hpp"
#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/nearest_light_field.hpp"

using namespace beacon_landing;

namespace {

// A double that is usually sane but may be anything a CameraInfo can hold (finite or not).
double wildDouble(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 7)) {
    case 0: return in.ConsumeFloatingPoint<double>();             // any value, incl. huge
    case 1: return 0.0;
    case 2: return -in.ConsumeFloatingPointInRange<double>(lo, hi);
    default: return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

DetectorConfig detectorConfig(FuzzedDataProvider& in) {
  DetectorConfig c;
  switch (in.ConsumeIntegralInRange<int>(0, 4)) {
    case 0: break;  // defaults (config/landing_estimator.yaml's values)
    case 1:         // the extremes validate() still accepts
      c.k_sigma = 0.5; c.window_px = 6; c.min_contrast = 0.0; c.min_support = 0.0;
      c.max_detections = 4096; c.min_separation_px = 0.0; c.max_blob_area_px = 1 << 20;
      break;
    case 2:
      c.k_sigma = 50.0; c.window_px = 512; c.min_contrast = 1.0; c.min_support = 4.0;
      c.max_detections = 1; c.min_separation_px = 100.0; c.max_blob_area_px = 1;
      break;
    case 3: c.significant_bits = 12; break;  // mono16 with values above 12 bits
    default:  // anything validate() accepts
      c.k_sigma = in.ConsumeFloatingPointInRange<double>(0.5, 50.0);
      c.window_px = in.ConsumeIntegralInRange<int>(6, 512);
      c.min_contrast = in.ConsumeFloatingPointInRange<double>(0.0, 1.0);
      c.min_support = in.ConsumeFloatingPointInRange<double>(0.0, 4.0);
      c.max_detections = in.ConsumeIntegralInRange<int>(1, 4096);
      c.min_separation_px = in.ConsumeFloatingPointInRange<double>(0.0, 100.0);
      c.max_blob_area_px = in.ConsumeIntegralInRange<int>(1, 1 << 20);
      c.significant_bits = in.ConsumeBool() ? 0 : in.ConsumeIntegralInRange<int>(8, 16);
  }
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const int bits = in.ConsumeBool() ? 16 : 8;
  // Mostly small frames (thousands of executions a second), rarely up to 1280 x 1024: the cost
  // of an execution grows with the area, and large-frame bugs show on small frames too.
  const int max_side = in.ConsumeIntegralInRange<int>(0, 63) == 0 ? 1280 : 128;
  const int width = in.ConsumeIntegralInRange<int>(0, max_side);
  const int height = in.ConsumeIntegralInRange<int>(0, max_side);
  const std::size_t row_bytes = static_cast<std::size_t>(width) * (bits / 8);
  std::size_t step = row_bytes + in.ConsumeIntegralInRange<std::size_t>(0, 64);
  if (bits == 16) step &= ~static_cast<std::size_t>(1);  // greyViewFromImage rejects odd steps
  const DetectorConfig config = detectorConfig(in);
  const int fill_mode = in.ConsumeIntegralInRange<int>(0, 3);

  // The remaining bytes are the pixels, tiled over the frame (a short input still makes a
  // large frame with structure); mode 1 adds a saturated frame, mode 2 an all-black one.
  const std::vector<std::uint8_t> pixels = in.ConsumeBytes<std::uint8_t>(in.remaining_bytes() / 2 + 1);
  std::vector<std::uint8_t> frame(step * static_cast<std::size_t>(height) + 1, fill_mode == 1 ? 0xff : 0);
  if (fill_mode != 1 && fill_mode != 2 && !pixels.empty()) {  // whole copies: fast when instrumented
    for (std::size_t at = 0; at < frame.size(); at += pixels.size())
      std::copy_n(pixels.begin(), std::min(pixels.size(), frame.size() - at), frame.begin() + at);
  }

  GreyImageView view;
  view.data = frame.data();
  view.width = width;
  view.height = height;
  view.step = step;
  view.bits_per_pixel = bits;
  BeaconDetector detector(config);
  std::vector<Detection> detections;
  detector.detect(view, &detections);
  // A second frame through the same detector (buffers reused, possibly smaller).
  if (in.ConsumeBool() && height > 1) {
    view.height = height / 2;
    detector.detect(view, &detections);
  }
  for (const Detection& d : detections) {
    if (!std::isfinite(d.u) || !std::isfinite(d.v) || d.u < -0.5 || d.v < -0.5 || d.u > width || d.v > height)
      std::abort();  // a centroid outside the frame is a detector bug
  }
  if (static_cast<int>(detections.size()) > config.max_detections) std::abort();

  // Camera with arbitrary intrinsics, as cameraModelFromInfo would build it.
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = wildDouble(in, 1.0, 5000.0);
  k(1, 1) = wildDouble(in, 1.0, 5000.0);
  k(0, 1) = in.ConsumeBool() ? 0.0 : wildDouble(in, 0.0, 10.0);
  k(0, 2) = wildDouble(in, 0.0, 2.0 * width);
  k(1, 2) = wildDouble(in, 0.0, 2.0 * height);
  const DistortionModel model = static_cast<DistortionModel>(in.ConsumeIntegralInRange<int>(0, 2));
  std::vector<double> d(in.ConsumeIntegralInRange<int>(0, 9));
  for (double& c : d) c = in.ConsumeBool() ? wildDouble(in, 0.0, 1.0) : wildDouble(in, 0.0, 0.01);
  CameraModel camera;
  std::string error;
  if (!CameraModel::create(std::max(width, 1), std::max(height, 1), k, model, d, &camera, &error)) return 0;

  std::vector<Eigen::Vector2d> ideal;
  for (const Detection& det : detections) ideal.push_back(camera.pixelToIdeal({det.u, det.v}));
  NearestLightField field;
  const double cap = in.ConsumeFloatingPointInRange<double>(1.0, 1000.0);  // filter/max_distance_px
  field.build(ideal, camera.idealBoundsMin().x(), camera.idealBoundsMin().y(), camera.idealBoundsSize().x(),
              camera.idealBoundsSize().y(), cap);
  for (int q = 0; q < 16 && in.remaining_bytes() > 0; ++q) {
    const double u = wildDouble(in, -100.0, 3000.0), v = wildDouble(in, -100.0, 3000.0);
    int index = 0;
    const double dist = field.nearest(u, v, &index);
    if (index >= static_cast<int>(ideal.size()) || !(dist <= cap) || dist < 0.0) std::abort();
    (void)camera.idealIsInImage(u, v);
    (void)camera.idealToPixel({u, v});
  }
  return 0;
}
