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

// The region's second moments: a saturated disc's are round (a uniform disc of radius r has
// r^2/4 per axis); a second disc merged into it on the diagonal draws them out along it.
TEST(BeaconDetector, BlobSpreadIsRoundForOneLightAndDrawnOutForTwoMerged) {
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  cv::Mat image(512, 640, CV_8U, cv::Scalar(30));
  cv::circle(image, cv::Point(300, 200), 6, cv::Scalar(255), cv::FILLED);
  detector.detect(view(image), &found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].spread_uu, 36.0 / 4.0, 1.5);
  EXPECT_NEAR(found[0].spread_vv, found[0].spread_uu, 0.05);
  EXPECT_NEAR(found[0].spread_uv, 0.0, 0.05);

  cv::circle(image, cv::Point(306, 206), 4, cv::Scalar(255), cv::FILLED);
  detector.detect(view(image), &found);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_GT(found[0].spread_uv, 3.0) << "the merged pair lies along the diagonal";
  EXPECT_GT(found[0].spread_uu + found[0].spread_vv, 2.0 * 36.0 / 4.0 + 4.0);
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

TEST(BeaconDetector, CountsEverySaturatedPixel) {
  // Discs across block borders, in 8-bit and in 12-bit data whose container holds values above
  // the significant bits' full scale (counted as saturated too).
  cv::Mat image8(512, 640, CV_8U, cv::Scalar(30));
  cv::circle(image8, cv::Point(16, 16), 9, cv::Scalar(255), cv::FILLED);
  cv::circle(image8, cv::Point(330, 207), 5, cv::Scalar(255), cv::FILLED);
  cv::circle(image8, cv::Point(639, 511), 7, cv::Scalar(255), cv::FILLED);
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  detector.detect(view(image8), &found);
  EXPECT_EQ(detector.saturation().saturated_pixels, cv::countNonZero(image8 >= 255));

  cv::Mat image12(512, 640, CV_16U, cv::Scalar(300));
  cv::circle(image12, cv::Point(100, 90), 6, cv::Scalar(4095), cv::FILLED);
  cv::circle(image12, cv::Point(500, 400), 4, cv::Scalar(4600), cv::FILLED);
  DetectorConfig config;
  config.significant_bits = 12;
  BeaconDetector detector12(config);
  detector12.detect(view(image12), &found);
  EXPECT_EQ(detector12.saturation().saturated_pixels, cv::countNonZero(image12 >= 4095));
  EXPECT_GT(detector12.saturation().saturated_pixels, 100);
}

TEST(BeaconDetector, FindsLightsCutByTheFrameBorder) {
  // The centroid region grows up to the border and stops there; its centroid is that of the
  // visible part. (A plateau cut by the top or the left border is not found: its first pixel in
  // raster order, the one the plateau rule keeps, lies on the border, which pass 2 skips.)
  cv::Mat image(512, 640, CV_8U, cv::Scalar(30));
  cv::circle(image, cv::Point(639, 511), 6, cv::Scalar(255), cv::FILLED);
  cv::circle(image, cv::Point(639, 300), 5, cv::Scalar(255), cv::FILLED);
  cv::circle(image, cv::Point(320, 511), 5, cv::Scalar(255), cv::FILLED);
  // Across the left border from the light on the right one, a row further on in memory: a region
  // that ran off the end of a row would come back in here.
  cv::circle(image, cv::Point(0, 301), 5, cv::Scalar(255), cv::FILLED);
  BeaconDetector detector{DetectorConfig()};
  std::vector<Detection> found;
  detector.detect(view(image), &found);
  ASSERT_EQ(found.size(), 3u);
  for (const cv::Point expected : {cv::Point(639, 511), cv::Point(639, 300), cv::Point(320, 511)}) {
    cv::Mat visible = cv::Mat::zeros(image.size(), CV_8U);
    cv::circle(visible, expected, expected.y == 511 && expected.x == 639 ? 6 : 5, cv::Scalar(1), cv::FILLED);
    const cv::Moments m = cv::moments(visible, true);
    const double u = m.m10 / m.m00, v = m.m01 / m.m00;
    double best = 1e9;
    int area = 0;
    for (const Detection& d : found) {
      if (std::hypot(d.u - u, d.v - v) < best) {
        best = std::hypot(d.u - u, d.v - v);
        area = d.area_px;
      }
    }
    EXPECT_LT(best, 0.05) << "light at " << expected;
    EXPECT_EQ(area, cv::countNonZero(visible)) << "light at " << expected;
  }
}

TEST(BeaconDetector, LargestWindowOnABrightFrame) {
  // Blocks of 170 x 170 bright pixels: the narrow column sums of pass 1 must still hold them.
  const auto truth = grid();
  for (const int depth : {CV_8U, CV_16U}) {
    std::mt19937 rng(5);
    cv::Mat image = spots(truth, 0.15, 0.9, 0.003, &rng, depth);
    image += depth == CV_8U ? cv::Scalar(170) : cv::Scalar(44000);  // background near 0.8 of full scale
    DetectorConfig config;
    config.window_px = 512;
    BeaconDetector detector(config);
    std::vector<Detection> found;
    detector.detect(view(image), &found);
    EXPECT_EQ(found.size(), truth.size()) << "depth " << depth;
    expectFound(found, truth, 0.15);
  }
}
