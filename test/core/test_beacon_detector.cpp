#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "beacon_landing/core/beacon_detector.hpp"

using namespace beacon_landing;

namespace {

GreyImageView view(const cv::Mat& m) {
  GreyImageView v;
  v.data = m.data;
  v.width = m.cols;
  v.height = m.rows;
  v.step = m.step;
  v.bits_per_pixel = m.depth() == CV_16U ? 16 : 8;
  return v;
}

/*! Gaussian spots with pixel-integrated intensity on a noisy, sloped background. */
cv::Mat spots(const std::vector<cv::Point2d>& centres, double amplitude, double sigma, double noise,
              std::mt19937* rng, int depth = CV_8U) {
  const double full = depth == CV_8U ? 255.0 : 65535.0;
  cv::Mat image(512, 640, depth);
  std::normal_distribution<double> n(0.0, noise);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      double v = full * (0.1 + 0.05 * x / image.cols);
      for (const auto& c : centres) {
        const double dx = x - c.x, dy = y - c.y;
        if (std::abs(dx) < 6 && std::abs(dy) < 6) v += full * amplitude * std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      }
      v = std::clamp(v + full * n(*rng), 0.0, full);
      if (depth == CV_8U) image.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(v));
      else image.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(v));
    }
  }
  return image;
}

std::vector<cv::Point2d> grid() {
  std::vector<cv::Point2d> c;
  for (int i = 0; i < 16; ++i) c.emplace_back(40.3 + 37.17 * i, 60.7 + 23.41 * i);
  return c;
}

void expectFound(const std::vector<Detection>& found, const std::vector<cv::Point2d>& truth, double tolerance) {
  for (const auto& t : truth) {
    double best = 1e9;
    for (const auto& d : found) best = std::min(best, std::hypot(d.u - t.x, d.v - t.y));
    EXPECT_LT(best, tolerance) << "spot at " << t.x << ", " << t.y;
  }
}

}  // namespace

TEST(BeaconDetector, FindsEverySpotWithSubPixelAccuracy) {
  std::mt19937 rng(1);
  const auto truth = grid();
  const cv::Mat image = spots(truth, 0.5, 0.9, 0.005, &rng);
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  EXPECT_EQ(found.size(), truth.size());
  expectFound(found, truth, 0.1);
}

TEST(BeaconDetector, Mono16WithTwelveSignificantBits) {
  std::mt19937 rng(2);
  const auto truth = grid();
  cv::Mat image = spots(truth, 0.5, 0.9, 0.005, &rng, CV_16U);
  image /= 16;  // 12-bit data in a 16-bit container
  DetectorConfig config;
  config.significant_bits = 12;
  BeaconDetector detector(config);
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  EXPECT_EQ(found.size(), truth.size());
  expectFound(found, truth, 0.1);
}

TEST(BeaconDetector, RejectsNoiseAndIsolatedHotPixels) {
  std::mt19937 rng(3);
  cv::Mat image = spots({}, 0.0, 1.0, 0.004, &rng);
  std::uniform_int_distribution<int> x(5, 634), y(5, 506);
  for (int i = 0; i < 300; ++i) image.at<std::uint8_t>(y(rng), x(rng)) = 250;  // hot pixels
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  EXPECT_TRUE(found.empty()) << found.size() << " detections in pure noise";
}

TEST(BeaconDetector, SaturatedBlobIsOneDetectionAtItsCentre) {
  cv::Mat image(512, 640, CV_8U, cv::Scalar(30));
  cv::circle(image, cv::Point(300, 200), 12, cv::Scalar(255), cv::FILLED);
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_TRUE(found[0].saturated);
  EXPECT_NEAR(found[0].u, 300.0, 0.05);
  EXPECT_NEAR(found[0].v, 200.0, 0.05);
  EXPECT_GT(detector.saturation().largest_saturated_blob_px, 400);
}

TEST(BeaconDetector, CapKeepsTheStrongest) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int> x(5, 634), y(5, 506);
  cv::Mat image(512, 640, CV_8U, cv::Scalar(20));
  for (int i = 0; i < 10000; ++i) {  // speckles of two by two pixels
    const cv::Point p(x(rng), y(rng));
    cv::rectangle(image, p, p + cv::Point(1, 1), cv::Scalar(90), cv::FILLED);
  }
  const std::vector<cv::Point> strong = {{100, 100}, {400, 300}, {600, 50}};
  for (const auto& p : strong) cv::circle(image, p, 1, cv::Scalar(250), cv::FILLED);
  DetectorConfig config;
  config.max_detections = 16;
  BeaconDetector detector(config);
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  ASSERT_EQ(static_cast<int>(found.size()), config.max_detections);
  for (size_t i = 0; i < strong.size(); ++i) {
    EXPECT_NEAR(found[i].peak, 250.0 / 255.0, 1e-6);  // strongest first
  }
}
