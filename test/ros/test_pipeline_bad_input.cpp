// Issue 6's bad input at the pipeline level, while the estimator tracks the synthetic approach:
// every case must end as a count (and a reported reason), never a crash, and the estimator must
// be TRACKING again once good data returns. The message and diagnostics plumbing of the same
// counts is the rostest bad_input.test.
#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "pipeline_test_fixture.hpp"

namespace beacon_landing {
namespace {

using test::kStampOffset;
using test::PipelineTest;
using test::testConfig;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class PipelineBadInputTest : public PipelineTest {
 protected:
  /*! Feeds the approach until the estimator tracks; t_ is the scene time reached. */
  void startTracking() {
    makePipeline();
    feed(0.0, 6.0);
    t_ = 6.0;
    ASSERT_EQ(result_.state, EstimatorState::kTracking);
    ASSERT_EQ(pipeline_->rejections().total, 0u);
  }

  /*! Feeds \p seconds more of the scene. */
  int feedFor(double seconds) {
    const int processed = feed(t_, t_ + seconds);
    t_ += seconds;
    return processed;
  }

  /*! Good data again: TRACKING within \p seconds. */
  void expectTrackingAgainWithin(double seconds) {
    states_.clear();
    spoil_image_ = nullptr;
    imu_on_ = true;
    feedFor(seconds);
    EXPECT_EQ(result_.state, EstimatorState::kTracking);
  }

  bool contains(EstimatorState state) const {
    return std::find(states_.begin(), states_.end(), state) != states_.end();
  }

  bool messageMentions(const std::string& text) const {
    return std::any_of(messages_.begin(), messages_.end(),
                       [&](const std::string& m) { return m.find(text) != std::string::npos; });
  }

  ros::Time stampAt(double t) const { return ros::Time(kStampOffset + t); }

  double t_ = 0.0;
};

TEST_F(PipelineBadInputTest, ImuSilenceCoastsThenLosesThenTracksAgain) {
  startTracking();
  imu_on_ = false;
  states_.clear();
  const int processed = feedFor(2.0);
  EXPECT_EQ(processed, 20) << "frames go on without IMU (coasting on the last attitude)";
  ASSERT_EQ(states_.size(), 20u);
  EXPECT_EQ(states_.front(), EstimatorState::kTracking) << "a short gap is coasted through";
  EXPECT_EQ(states_.back(), EstimatorState::kLost) << "after filter/imu_timeout_s the estimator is LOST";
  EXPECT_GT(count("imu: silent for longer than filter/imu_timeout_s: coasting, then LOST"), 0u);
  expectTrackingAgainWithin(4.0);
}

TEST_F(PipelineBadInputTest, BlindingDarkAndSpeckledFramesAreSurvived) {
  startTracking();
  const int width = static_cast<int>(scene_.cameraInfo(stampAt(t_)).width);
  const int height = static_cast<int>(scene_.cameraInfo(stampAt(t_)).height);
  // The sun in the frame: every pixel at the maximum.
  spoil_image_ = [](sensor_msgs::Image* image) { std::fill(image->data.begin(), image->data.end(), 255); };
  EXPECT_EQ(feedFor(1.0), 10);
  // A dead sensor: all black.
  spoil_image_ = [](sensor_msgs::Image* image) { std::fill(image->data.begin(), image->data.end(), 0); };
  EXPECT_EQ(feedFor(1.0), 10);
  // 10000 bright speckles on top of the beacons.
  std::mt19937 rng(7);
  spoil_image_ = [&](sensor_msgs::Image* image) {
    std::uniform_int_distribution<int> column(0, width - 1), row(0, height - 1);
    for (int i = 0; i < 10000; ++i) image->data[row(rng) * image->step + column(rng)] = 255;
  };
  EXPECT_EQ(feedFor(1.0), 10);
  EXPECT_GT(count("image: none of the beacons in view found (blinded, dark or cluttered frame)"), 0u);
  EXPECT_TRUE(messageMentions("lights detected")) << "the report says what the detector saw";
  expectTrackingAgainWithin(6.0);
}

TEST_F(PipelineBadInputTest, ColourAndSixteenBitFramesAreProcessed) {
  startTracking();
  spoil_image_ = [](sensor_msgs::Image* image) {
    sensor_msgs::Image colour = *image;
    colour.encoding = sensor_msgs::image_encodings::BGR8;
    colour.step = image->width * 3;
    colour.data.resize(colour.step * image->height);
    for (size_t i = 0; i < image->data.size(); ++i) std::fill_n(&colour.data[3 * i], 3, image->data[i]);
    *image = colour;
  };
  EXPECT_EQ(feedFor(0.5), 5);
  spoil_image_ = [](sensor_msgs::Image* image) {
    sensor_msgs::Image deep = *image;
    deep.encoding = sensor_msgs::image_encodings::MONO16;
    deep.step = image->width * 2;
    deep.is_bigendian = 0;
    deep.data.resize(deep.step * image->height);
    for (size_t i = 0; i < image->data.size(); ++i) {
      const uint16_t value = static_cast<uint16_t>(image->data[i]) * 257;
      deep.data[2 * i] = value & 0xff;
      deep.data[2 * i + 1] = value >> 8;
    }
    *image = deep;
  };
  EXPECT_EQ(feedFor(0.5), 5);
  EXPECT_EQ(result_.state, EstimatorState::kTracking);
  EXPECT_EQ(pipeline_->rejections().total, 0u) << (messages_.empty() ? "" : messages_.front());
}

TEST_F(PipelineBadInputTest, MalformedFramesAreRejectedAndTrackingGoesOn) {
  startTracking();
  const std::vector<std::pair<std::string, std::function<void(sensor_msgs::Image*)>>> faults = {
      {"image: unsupported encoding (need mono8, mono16, rgb8 or bgr8)",
       [](sensor_msgs::Image* image) { image->encoding = "bayer_rggb8"; }},
      {"image: unsupported encoding (need mono8, mono16, rgb8 or bgr8)",
       [](sensor_msgs::Image* image) { image->encoding = "yuv422"; }},
      {"image: unsupported encoding (need mono8, mono16, rgb8 or bgr8)",
       [](sensor_msgs::Image* image) { image->encoding = ""; }},
      {"image: image size differs from camera_info", [](sensor_msgs::Image* image) { image->width /= 2; }},
      {"image: step shorter than a row", [](sensor_msgs::Image* image) { image->step = image->width - 1; }},
      {"image: data shorter than step x height",
       [](sensor_msgs::Image* image) { image->data.resize(image->data.size() / 2); }},
  };
  for (const auto& fault : faults) {
    spoil_image_ = fault.second;
    EXPECT_EQ(feedFor(0.2), 0) << fault.first;
    EXPECT_GT(count(fault.first), 0u) << fault.first;
  }
  expectTrackingAgainWithin(1.0);
}

TEST_F(PipelineBadInputTest, BadCameraInfoIsRejectedUntilAGoodOneComes) {
  startTracking();
  const ros::Time stamp = stampAt(t_);
  pipeline_->onImu(scene_.imu(t_, stamp));
  sensor_msgs::CameraInfo wrong_d = scene_.cameraInfo(stamp);
  wrong_d.D.resize(3);
  EXPECT_FALSE(pipeline_->onImage(scene_.image(t_, stamp), wrong_d, &result_));
  sensor_msgs::CameraInfo unknown_model = scene_.cameraInfo(stamp);
  unknown_model.distortion_model = "fisheye_of_my_own";
  EXPECT_FALSE(pipeline_->onImage(scene_.image(t_, stamp), unknown_model, &result_));
  EXPECT_EQ(count("camera_info: unknown distortion model"), 1u);
  EXPECT_EQ(pipeline_->rejections().total, 2u) << "the wrong D length is rejected too";
  EXPECT_TRUE(messageMentions("fisheye_of_my_own"));
  t_ += 0.01;
  expectTrackingAgainWithin(1.0);
}

TEST_F(PipelineBadInputTest, BadImuMessagesAreRejectedAndTrackingGoesOn) {
  startTracking();
  const std::vector<std::pair<std::string, std::function<void(sensor_msgs::Imu*)>>> faults = {
      {"imu: no orientation", [](sensor_msgs::Imu* imu) { imu->orientation_covariance[0] = -1.0; }},
      {"imu: non-finite value", [](sensor_msgs::Imu* imu) { imu->angular_velocity.y = kNaN; }},
      {"imu: non-finite value", [](sensor_msgs::Imu* imu) { imu->linear_acceleration.z = kInf; }},
      {"imu: non-finite value", [](sensor_msgs::Imu* imu) { imu->orientation_covariance[8] = kNaN; }},
      {"imu: orientation quaternion is not unit", [](sensor_msgs::Imu* imu) {
         imu->orientation.x = imu->orientation.y = imu->orientation.z = imu->orientation.w = 1e-6;
       }},
  };
  for (const auto& fault : faults) {
    const ros::Time stamp = stampAt(t_);
    sensor_msgs::Imu imu = scene_.imu(t_, stamp);
    fault.second(&imu);
    pipeline_->onImu(imu);
    t_ += 0.01;
    EXPECT_TRUE(messageMentions(fault.first)) << fault.first;
  }
  EXPECT_EQ(pipeline_->rejections().total, faults.size());
  // A quaternion slightly off unit length is normalised and taken.
  sensor_msgs::Imu scaled = scene_.imu(t_, stampAt(t_));
  scaled.orientation.x *= 1.001;
  scaled.orientation.y *= 1.001;
  scaled.orientation.z *= 1.001;
  scaled.orientation.w *= 1.001;
  pipeline_->onImu(scaled);
  t_ += 0.01;
  EXPECT_EQ(pipeline_->rejections().total, faults.size());
  expectTrackingAgainWithin(1.0);
}

TEST_F(PipelineBadInputTest, AltimeterAndMagnetometerFaultsAreCounted) {
  startTracking();
  for (const double range : {kNaN, kInf, -kInf, 1e6, -5.0}) {
    sensor_msgs::Range reading = scene_.altimeter(t_, stampAt(t_));
    reading.range = static_cast<float>(range);
    pipeline_->onRange(reading);
    t_ += 0.05;
  }
  EXPECT_EQ(count("altimeter: NaN range (invalid reading)"), 1u);
  const auto& ignored = pipeline_->rejections().ignored_by_reason;
  EXPECT_EQ(ignored.at("altimeter: +inf: nothing within range"), 1u);
  EXPECT_EQ(ignored.at("altimeter: -inf: too close to measure"), 1u);
  EXPECT_EQ(ignored.at("altimeter: outside [min_range, max_range]"), 2u);

  sensor_msgs::MagneticField field;
  field.header.frame_id = "base_link";
  field.magnetic_field.x = kNaN;
  field.header.stamp = stampAt(t_);
  pipeline_->onMagneticField(field);
  field.magnetic_field.x = 5e-3;  // 5000 uT: saturated, or not in tesla
  field.header.stamp = stampAt(t_ + 0.01);
  pipeline_->onMagneticField(field);
  EXPECT_EQ(count("magnetometer: non-finite field"), 1u);
  EXPECT_EQ(count("magnetometer: implausible magnitude (saturated, or not in tesla)"), 1u);
  t_ += 0.05;

  // One altimeter reading in ten an outlier (a bird, a tree, multipath): tracking holds.
  int reading_index = 0;
  const double end = t_ + 3.0;
  for (; t_ < end; t_ += 0.01) {
    const int tick = static_cast<int>(std::lround(t_ * 100));
    pipeline_->onImu(scene_.imu(t_, stampAt(t_)));
    if (tick % 5 == 0) {
      sensor_msgs::Range reading = scene_.altimeter(t_, stampAt(t_));
      if (++reading_index % 10 == 0) reading.range *= 0.3f;
      pipeline_->onRange(reading);
    }
    if (tick % 10 == 0) {
      ASSERT_TRUE(pipeline_->onImage(scene_.image(t_, stampAt(t_)), scene_.cameraInfo(stampAt(t_)), &result_));
      EXPECT_EQ(result_.state, EstimatorState::kTracking);
      const Eigen::Vector3d error = result_.pose.position - scene_.runwayToBase(t_).translation();
      EXPECT_LT(std::abs(error.z()), 2.0) << "at t = " << t_;
    }
  }
}

TEST_F(PipelineBadInputTest, InitialPoseWithNaNIsRejected) {
  startTracking();
  geometry_msgs::PoseWithCovarianceStamped initial_pose;
  initial_pose.header.frame_id = "runway";
  initial_pose.pose.pose.orientation.w = 1.0;
  initial_pose.pose.pose.position.x = kNaN;
  pipeline_->onInitialPose(initial_pose);
  EXPECT_EQ(count("initialpose: non-finite value"), 1u);
  EXPECT_EQ(pipeline_->estimator().state(), EstimatorState::kTracking) << "a rejected re-seed changes nothing";
  expectTrackingAgainWithin(0.5);
}

TEST_F(PipelineBadInputTest, ADetectorWindowLargerThanTheImageRefusesTheCameraUntilReconfigured) {
  // Case 12's window larger than the image: the image size comes with the first camera_info,
  // after the node started, so the camera is refused (naming the key) instead of the start.
  makePipeline();
  EstimatorConfig wide = testConfig();
  wide.detector.window_px = 500;  // the scene's frames are 640 x 480
  std::string error;
  ASSERT_TRUE(pipeline_->estimator().reconfigure(wide, &error)) << error;
  EXPECT_EQ(feed(0.0, 1.0), 0);
  EXPECT_EQ(count("camera_info: camera unusable with the estimator's parameters"), 10u) << "one per frame";
  EXPECT_TRUE(messageMentions("detector/window_px = 500 is larger than the 640x480 image"));
  EXPECT_FALSE(pipeline_->estimator().hasCamera());
  ASSERT_TRUE(pipeline_->estimator().reconfigure(testConfig(), &error)) << error;
  EXPECT_GT(feed(1.0, 7.0), 0);
  EXPECT_EQ(result_.state, EstimatorState::kTracking);
}

}  // namespace
}  // namespace beacon_landing
