// The exposure law (ExposureController) and its input (SaturationAnalyzer) on synthetic data.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "beacon_landing/core/exposure_controller.hpp"
#include "beacon_landing/core/saturation_analyzer.hpp"

namespace beacon_landing {
namespace {

ExposureObservation lightsWithPeak(double peak) {
  ExposureObservation o;
  o.valid = true;
  o.lights = 8;
  o.brightest_peak = peak;
  return o;
}

ExposureObservation saturatedBlob(int area_px) {
  ExposureObservation o = lightsWithPeak(1.0);
  o.saturated_lights = 4;
  o.saturated_pixels = 4 * area_px;
  o.largest_saturated_blob_px = area_px;
  return o;
}

FrameResult tracking(double distance_m) {
  FrameResult r;
  r.state = EstimatorState::kTracking;
  r.distance_to_landing_point_m = distance_m;
  return r;
}

TEST(ExposureController, DefaultsAreValidAndBadParametersAreNamed) {
  std::string error;
  EXPECT_TRUE(ExposureConfig().validate(&error)) << error;
  ExposureConfig c;
  c.max = c.min;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("exposure/max"), std::string::npos) << error;
  c = ExposureConfig();
  c.gain = std::nan("");
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("exposure/gain"), std::string::npos) << error;
  c = ExposureConfig();
  c.unsaturated_target_peak = 0.9;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("exposure/unsaturated_target_peak"), std::string::npos) << error;
  c = ExposureConfig();
  c.near_distance_m = c.far_distance_m;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("exposure/far_distance_m"), std::string::npos) << error;
}

// Far away with faint lights, the law raises the exposure (step-limited) until they saturate.
TEST(ExposureController, RaisesFaintLightsTowardsSaturationAtTheStepLimit) {
  ExposureConfig config;
  ExposureController controller(config);
  const FrameResult far = tracking(1500.0);
  const double first = controller.update(lightsWithPeak(0.1), &far);
  EXPECT_EQ(controller.mode(), ExposureMode::kRaiseToSaturation);
  EXPECT_NEAR(std::log(first / config.initial), config.max_step_up, 1e-12);  // 0.5 * ln(15) is larger
  // Nearly at saturation the step is the proportional one: gain * ln(target / peak).
  ExposureController near_full(config);
  const double second = near_full.update(lightsWithPeak(1.4), &far);
  EXPECT_NEAR(std::log(second / config.initial), config.gain * std::log(config.unsaturated_target_peak / 1.4), 1e-12);
  // Many frames: up to the camera's limit, never beyond.
  double command = first;
  for (int i = 0; i < 100; ++i) command = controller.update(lightsWithPeak(0.1), &far);
  EXPECT_DOUBLE_EQ(command, config.max);
}

// Saturated, blobs smaller than the target: more exposure (more saturated pixels); a blob over
// the limit: less, at most max_step_down per frame.
TEST(ExposureController, GrowsSmallSaturatedBlobsAndCutsLargeOnes) {
  ExposureConfig config;
  const FrameResult far = tracking(1200.0);
  config.max_step_up = 1.0;  // the proportional step, not the clamp
  ExposureController grow(config);
  const double target = config.target_blob_fraction * config.far_max_blob_area_px;
  const double up = grow.update(saturatedBlob(2), &far);
  EXPECT_EQ(grow.mode(), ExposureMode::kBlobLimit);
  EXPECT_NEAR(std::log(up / config.initial), config.gain * (target - 2.0) / config.blob_area_per_log_exposure_px, 1e-12);
  EXPECT_GT(up, config.initial);

  ExposureController cut(config);
  const double down = cut.update(saturatedBlob(200), &far);
  EXPECT_NEAR(std::log(down / config.initial), -config.max_step_down, 1e-12);
  ExposureController slightly_over(config);
  const double over = slightly_over.update(saturatedBlob(static_cast<int>(config.far_max_blob_area_px) + 1), &far);
  EXPECT_LT(over, config.initial);
}

// At the blob target the command stands still: that is the law's fixed point.
TEST(ExposureController, HoldsAtTheBlobTarget) {
  ExposureConfig config;
  config.far_max_blob_area_px = 10.0;
  config.target_blob_fraction = 0.6;
  ExposureController controller(config);
  const FrameResult far = tracking(900.0);
  EXPECT_DOUBLE_EQ(controller.update(saturatedBlob(6), &far), config.initial);
}

// The blob limit grows from far to near, log-linear in the distance.
TEST(ExposureController, BlobLimitFollowsTheDistance) {
  ExposureConfig config;
  config.band_min_at_reference = 1e-6;  // the exposure band out of the way
  config.band_max_at_reference = 1e6;
  ExposureController controller(config);
  const FrameResult far = tracking(3000.0), near = tracking(20.0);
  const FrameResult middle = tracking(std::sqrt(config.far_distance_m * config.near_distance_m));
  EXPECT_DOUBLE_EQ(controller.limits(&far).max_blob_area_px, config.far_max_blob_area_px);
  EXPECT_DOUBLE_EQ(controller.limits(&near).max_blob_area_px, config.near_max_blob_area_px);
  EXPECT_NEAR(controller.limits(&middle).max_blob_area_px,
              0.5 * (config.far_max_blob_area_px + config.near_max_blob_area_px), 1e-9);
  // A blob the near limit allows is cut far away.
  ExposureController at_far(config), at_near(config);
  const ExposureObservation blob = saturatedBlob(15);
  EXPECT_LT(at_far.update(blob, &far), config.initial);
  EXPECT_GT(at_near.update(blob, &near), config.initial);
}

// While tracking, the exposure band scales with d^2 (floored at min_distance_m); without an
// estimate only the camera's range applies.
TEST(ExposureController, ExposureBandScalesWithTheSquareOfTheDistance) {
  ExposureConfig config;
  ExposureController controller(config);
  const FrameResult at_500 = tracking(500.0), at_10 = tracking(10.0), at_200 = tracking(200.0);
  EXPECT_NEAR(controller.limits(&at_500).min, config.band_min_at_reference * 0.25, 1e-12);
  EXPECT_NEAR(controller.limits(&at_500).max, config.max, 1e-12);  // 20 * 0.25 clipped at 5
  EXPECT_NEAR(controller.limits(&at_200).max, config.band_max_at_reference * 0.04, 1e-12);
  EXPECT_NEAR(controller.limits(&at_10).max, config.band_max_at_reference * 0.01, 1e-12);  // floored at 100 m
  EXPECT_NEAR(controller.limits(&at_10).min, config.band_min_at_reference * 0.01, 1e-12);
  FrameResult lost = at_10;
  lost.state = EstimatorState::kLost;
  EXPECT_DOUBLE_EQ(controller.limits(&lost).max, config.max);
  EXPECT_DOUBLE_EQ(controller.limits(nullptr).min, config.min);
  // Near the runway a lost light does not drive the command above the band.
  double command = 0.0;
  for (int i = 0; i < 50; ++i) command = controller.update(lightsWithPeak(0.05), &at_200);
  EXPECT_NEAR(command, config.band_max_at_reference * 0.04, 1e-12);
  // A non-finite distance is no estimate.
  FrameResult broken = at_200;
  broken.distance_to_landing_point_m = std::nan("");
  EXPECT_DOUBLE_EQ(controller.limits(&broken).max, config.max);
}

// Frames without lights: hold for search_after_frames, then sweep between the limits.
TEST(ExposureController, SearchesAfterFramesWithoutLights) {
  ExposureConfig config;
  config.search_after_frames = 3;
  ExposureController controller(config);
  ExposureObservation dark;
  dark.valid = true;
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(controller.update(dark, nullptr), config.initial);
    EXPECT_EQ(controller.mode(), ExposureMode::kHold);
  }
  double low = 1e9, high = 0.0;
  for (int i = 0; i < 400; ++i) {
    const double command = controller.update(dark, nullptr);
    EXPECT_EQ(controller.mode(), ExposureMode::kSearch);
    low = std::min(low, command);
    high = std::max(high, command);
  }
  EXPECT_DOUBLE_EQ(high, config.max);
  EXPECT_DOUBLE_EQ(low, config.min);
  // A light ends the search.
  controller.update(lightsWithPeak(0.5), nullptr);
  EXPECT_EQ(controller.mode(), ExposureMode::kRaiseToSaturation);
}

// Bad input: an empty frame holds the command; a zero or negative peak gives a finite step.
TEST(ExposureController, BadInputHoldsOrStaysFinite) {
  ExposureConfig config;
  ExposureController controller(config);
  EXPECT_DOUBLE_EQ(controller.update(ExposureObservation(), nullptr), config.initial);
  EXPECT_EQ(controller.mode(), ExposureMode::kHold);
  const double command = controller.update(lightsWithPeak(-3.0), nullptr);
  EXPECT_TRUE(std::isfinite(command));
  EXPECT_NEAR(std::log(command), config.max_step_up, 1e-12);
  controller.reset();
  EXPECT_DOUBLE_EQ(controller.command(), config.initial);
}

// --- SaturationAnalyzer -------------------------------------------------------------------------

struct TestImage {
  int width = 40, height = 30;
  std::vector<std::uint8_t> pixels = std::vector<std::uint8_t>(static_cast<size_t>(40 * 30), 20);
  void fill(int x0, int y0, int x1, int y1, std::uint8_t value) {
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) pixels[static_cast<size_t>(y * width + x)] = value;
  }
  GreyImageView view() const {
    GreyImageView v;
    v.data = pixels.data();
    v.width = width;
    v.height = height;
    v.step = static_cast<size_t>(width);
    return v;
  }
};

Detection saturatedLightAt(double u, double v) {
  Detection d;
  d.u = u;
  d.v = v;
  d.peak = 1.0f;
  d.saturated = true;
  return d;
}

TEST(SaturationAnalyzer, MeasuresTheSaturatedComponentsOfTheLightsOnly) {
  TestImage image;
  image.fill(5, 5, 7, 7, 255);     // a 3x3 saturated light
  image.fill(20, 2, 20, 25, 255);  // a bloom streak of 24 px, its light detected off-centre
  image.fill(30, 20, 38, 28, 255); // saturated glare that no light belongs to
  Detection faint;
  faint.u = 12;
  faint.v = 12;
  faint.peak = 0.4f;
  const std::vector<Detection> lights = {saturatedLightAt(6.2, 5.9), saturatedLightAt(21.4, 14.0), faint};
  SaturationAnalyzer analyzer;
  const ExposureObservation o = analyzer.analyze(image.view(), lights, 0);
  EXPECT_TRUE(o.valid);
  EXPECT_EQ(o.lights, 3);
  EXPECT_EQ(o.saturated_lights, 2);
  EXPECT_EQ(o.saturated_pixels, 9 + 24);
  EXPECT_EQ(o.largest_saturated_blob_px, 24);
  EXPECT_DOUBLE_EQ(o.brightest_peak, 1.0);
  // Two detections on one component count it once; the mask is clean for the next frame.
  const std::vector<Detection> twice = {saturatedLightAt(20, 5), saturatedLightAt(20, 20)};
  const ExposureObservation again = analyzer.analyze(image.view(), twice, 0);
  EXPECT_EQ(again.saturated_lights, 1);
  EXPECT_EQ(again.saturated_pixels, 24);
}

TEST(SaturationAnalyzer, BoundsTheFloodFillAndRejectsBadInput) {
  TestImage image;
  image.fill(0, 0, 39, 29, 255);  // everything saturated (the sun)
  SaturationAnalyzer analyzer(100);
  const ExposureObservation o = analyzer.analyze(image.view(), {saturatedLightAt(10, 10)}, 0);
  EXPECT_EQ(o.largest_saturated_blob_px, 100);
  // No pixels: not a frame. Non-finite or out-of-image centroids do not crash.
  EXPECT_FALSE(analyzer.analyze(GreyImageView(), {saturatedLightAt(1, 1)}, 0).valid);
  Detection broken = saturatedLightAt(std::nan(""), 5);
  const ExposureObservation odd = analyzer.analyze(image.view(), {broken, saturatedLightAt(-50, 1e9)}, 0);
  EXPECT_EQ(odd.saturated_lights, 1);  // the far-off one is clamped onto the saturated edge
}

TEST(SaturationAnalyzer, SixteenBitFramesUseTheSignificantBits) {
  std::vector<std::uint16_t> pixels(static_cast<size_t>(10 * 10), 100);
  pixels[55] = pixels[56] = 4095;  // 12-bit full scale
  GreyImageView v;
  v.data = reinterpret_cast<const std::uint8_t*>(pixels.data());
  v.width = v.height = 10;
  v.step = 10 * sizeof(std::uint16_t);
  v.bits_per_pixel = 16;
  SaturationAnalyzer analyzer;
  EXPECT_EQ(analyzer.analyze(v, {saturatedLightAt(5, 5)}, 12).largest_saturated_blob_px, 2);
  EXPECT_EQ(analyzer.analyze(v, {saturatedLightAt(5, 5)}, 0).saturated_lights, 0);  // 16 bits: 65535
}

}  // namespace
}  // namespace beacon_landing
