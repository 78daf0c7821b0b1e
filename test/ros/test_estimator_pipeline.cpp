// EstimatorPipeline with a tf2::BufferCore and the real core, no master: a consistent synthetic
// approach is processed frame by frame, and the time, tf and camera cases of issue 6 (8, 9 and
// parts of 1-3) end as counted rejections or resets.
#include <gtest/gtest.h>
#include <tf2_eigen/tf2_eigen.h>

#include "pipeline_test_fixture.hpp"

namespace beacon_landing {
namespace {

using test::kStampOffset;
using test::PipelineTest;
using test::SyntheticScene;

TEST_F(PipelineTest, ProcessesEveryFrameOfAConsistentApproach) {
  makePipeline();
  const int processed = feed(0.0, 6.0);
  EXPECT_EQ(processed, frames_fed_);
  EXPECT_EQ(pipeline_->rejections().total, 0u) << (messages_.empty() ? "" : messages_.front());
  EXPECT_EQ(pipeline_->rejections().ignored_by_reason.size(), 0u);
  EXPECT_TRUE(pipeline_->estimator().baseToCamera().isApprox(
      tf2::transformToEigen(scene_.staticTransforms()[0]), 1e-9));

  // The adapters' conventions (IMU mounting, runway azimuth, camera extrinsics) must all agree
  // for the filter to lock on from the offset prior; a wrong one costs far more than these bounds.
  // Along the track the range is the weakest direction this far out, so it gets the widest bound.
  const Eigen::Isometry3d truth = scene_.runwayToBase(5.9);
  const Eigen::Vector3d error = result_.pose.position - truth.translation();
  EXPECT_LT(std::abs(error.x()), 50.0) << error.transpose();
  EXPECT_LT(std::abs(error.y()), 5.0) << error.transpose();
  EXPECT_LT(std::abs(error.z()), 5.0) << error.transpose();
  const YawPitchRoll attitude = yawPitchRollFromRotation(result_.pose.orientation.toRotationMatrix());
  EXPECT_LT(std::abs(radToDeg(attitude.yaw)), 2.0);
  // Roll is the one the lights tell least this far out (both rows are near the image centre),
  // and the filter admits filter/attitude_sigma_deg of IMU error: within a degree.
  EXPECT_LT(std::abs(radToDeg(attitude.roll)), 1.0);
  EXPECT_LT(std::abs(radToDeg(attitude.pitch)), 0.5);
  EXPECT_EQ(result_.state, EstimatorState::kTracking);
}

TEST_F(PipelineTest, TimeJumpBackResetsOnceAndContinues) {
  makePipeline();
  feed(0.0, 2.0);
  EXPECT_EQ(pipeline_->timeJumpResets(), 0u);
  // A looping bag: the clock starts over 2 s of message time earlier.
  const double new_loop = kStampOffset - 1.0;
  int processed = feed(0.0, 0.5, new_loop);
  EXPECT_EQ(pipeline_->timeJumpResets(), 1u);
  // Messages of the old loop still queued elsewhere arrive after the reset: ignored, no new jump.
  const ros::Time old_loop(kStampOffset + 1.95);
  EXPECT_FALSE(pipeline_->onImage(scene_.image(1.95, old_loop), scene_.cameraInfo(old_loop), &result_));
  pipeline_->onImu(scene_.imu(1.99, ros::Time(kStampOffset + 1.99)));
  pipeline_->onRange(scene_.altimeter(1.99, ros::Time(kStampOffset + 1.99)));
  processed += feed(0.5, 1.5, new_loop);
  EXPECT_EQ(pipeline_->timeJumpResets(), 1u) << "one jump, one reset";
  EXPECT_EQ(processed, 15);
  const auto& ignored = pipeline_->rejections().ignored_by_reason;
  for (const char* input : {"image", "imu", "altimeter"}) {
    const auto found = ignored.find(std::string(input) + ": sent before the last time jump");
    ASSERT_NE(found, ignored.end()) << input;
    EXPECT_EQ(found->second, 1u) << input;
  }
  ASSERT_EQ(notices_.size(), 1u);
  EXPECT_NE(notices_[0].find("time jumped back"), std::string::npos) << notices_[0];
  EXPECT_EQ(pipeline_->rejections().total, 0u) << (messages_.empty() ? "" : messages_.front());

  // Past the straggler window, a second loop resets again.
  feed(1.5, 7.0, new_loop);
  feed(0.0, 0.5, new_loop - 10.0);
  EXPECT_EQ(pipeline_->timeJumpResets(), 2u);
}

TEST_F(PipelineTest, AnInputLaggingBehindTheOthersIsNoTimeJump) {
  makePipeline();
  feed(0.0, 3.0);
  // A magnetometer whose subscription queue lags 2 s behind the IMU and camera (a loaded CPU).
  sensor_msgs::MagneticField field;
  field.header.frame_id = "base_link";
  field.magnetic_field.x = 2e-5;
  field.magnetic_field.z = -4e-5;
  for (const double t : {1.0, 1.05, 1.1}) {
    field.header.stamp = ros::Time(kStampOffset + t);
    pipeline_->onMagneticField(field);
  }
  EXPECT_EQ(pipeline_->timeJumpResets(), 0u);
  EXPECT_EQ(pipeline_->rejections().total, 0u) << (messages_.empty() ? "" : messages_.front());
  EXPECT_EQ(feed(3.0, 4.0), 10);
}

TEST_F(PipelineTest, OutOfOrderDuplicateAndFutureStampsAreRejected) {
  makePipeline();
  feed(0.0, 1.0);
  pipeline_->onImu(scene_.imu(0.95, ros::Time(kStampOffset + 0.95)));  // older than the newest
  pipeline_->onImu(scene_.imu(0.99, ros::Time(kStampOffset + 0.99)));  // the newest again
  EXPECT_EQ(count("imu: out-of-order or duplicate stamp"), 2u);
  const ros::Time future(kStampOffset + 5.0);
  EXPECT_FALSE(pipeline_->onImage(scene_.image(5.0, future), scene_.cameraInfo(future), &result_));
  EXPECT_EQ(count("image: stamped far ahead of the other inputs"), 1u);
  EXPECT_EQ(pipeline_->timeJumpResets(), 0u) << "a rejected future stamp must not move the clock";
  EXPECT_EQ(feed(1.0, 1.5), 5) << "good data after the bad";
}

TEST_F(PipelineTest, BadImagesAndCameraInfoAreCountedAndReported) {
  makePipeline();
  feed(0.0, 0.5);
  const ros::Time stamp(kStampOffset + 0.55);
  pipeline_->onImu(scene_.imu(0.55, stamp));
  sensor_msgs::Image float_image = scene_.image(0.55, stamp);
  float_image.encoding = "32FC1";
  EXPECT_FALSE(pipeline_->onImage(float_image, scene_.cameraInfo(stamp), &result_));
  EXPECT_EQ(count("image: unsupported encoding (need mono8, mono16, rgb8 or bgr8)"), 1u);
  ASSERT_FALSE(messages_.empty());
  EXPECT_NE(messages_.back().find("'32FC1'"), std::string::npos) << messages_.back();

  sensor_msgs::CameraInfo uncalibrated = scene_.cameraInfo(stamp);
  uncalibrated.K.fill(0.0);
  for (int i = 0; i < 3; ++i)
    EXPECT_FALSE(pipeline_->onImage(scene_.image(0.55, stamp), uncalibrated, &result_));
  EXPECT_EQ(count("camera_info: uncalibrated camera (K is all zero)"), 3u);
  EXPECT_EQ(feed(0.6, 1.0), 4) << "a good camera_info afterwards is taken again";
}

TEST_F(PipelineTest, InitialPoseInAnotherFrameIsRejectedAndInTheRunwayFrameReseeds) {
  makePipeline();
  feed(0.0, 0.5);
  geometry_msgs::PoseWithCovarianceStamped initial_pose;
  initial_pose.header.frame_id = "map";
  initial_pose.pose.pose.orientation.w = 1.0;
  pipeline_->onInitialPose(initial_pose);
  EXPECT_EQ(count("initialpose: not in the runway frame"), 1u);
  initial_pose.header.frame_id = "runway";
  initial_pose.pose.pose.position.x = -990;
  initial_pose.pose.pose.position.z = 52;
  pipeline_->onInitialPose(initial_pose);
  EXPECT_EQ(pipeline_->rejections().total, 1u);
  EXPECT_EQ(pipeline_->estimator().state(), EstimatorState::kInitializing);
}

TEST_F(PipelineTest, MessagesWithoutExtrinsicsAreIgnoredAtStartThenRejected) {
  makePipeline();
  sensor_msgs::Imu imu = scene_.imu(0.0, ros::Time(kStampOffset));
  imu.header.frame_id = "unknown_imu";
  pipeline_->onImu(imu);  // tf may not have it yet, right after start
  EXPECT_EQ(pipeline_->rejections().ignored_by_reason.at("imu: waiting for tf at start"), 1u);
  EXPECT_EQ(pipeline_->rejections().total, 0u);
  feed(0.0, 2.5);
  imu = scene_.imu(2.5, ros::Time(kStampOffset + 2.5));
  imu.header.frame_id = "unknown_imu";
  pipeline_->onImu(imu);
  EXPECT_EQ(count("imu: no extrinsics from tf"), 1u);
  imu.header.frame_id = "";
  pipeline_->onImu(imu);
  EXPECT_EQ(count("imu: no extrinsics from tf"), 2u);
  EXPECT_NE(messages_.back().find("empty header.frame_id"), std::string::npos) << messages_.back();
}

TEST_F(PipelineTest, TimeJumpCallsItsHandlerAndExtrinsicsOutliveAClearedTfBuffer) {
  makePipeline();
  int jumps = 0;
  pipeline_->setTimeJumpHandler([&] {
    ++jumps;
    tf_->clear();  // as the node does with its tf2_ros buffer: /tf_static is gone until re-sent
  });
  feed(0.0, 3.0);
  const int processed = feed(0.0, 3.0, kStampOffset - 10.0);
  EXPECT_EQ(jumps, 1);
  EXPECT_EQ(processed, 30) << "the sensors' last known extrinsics stand in for the cleared tf";
  EXPECT_EQ(pipeline_->rejections().total, 0u) << (messages_.empty() ? "" : messages_.front());
}

class PipelineWithoutCameraTfTest : public PipelineTest {
 protected:
  PipelineWithoutCameraTfTest() : PipelineTest(false) {}
};

TEST_F(PipelineWithoutCameraTfTest, WaitsThenUsesTheFallbackOnce) {
  PipelineOptions options;
  options.camera_tf_wait_s = 0.5;
  options.has_camera_fallback = true;
  options.camera_fallback = tf2::transformToEigen(scene_.staticTransforms()[0]);
  makePipeline(options);
  const int processed = feed(0.0, 2.0);
  EXPECT_EQ(count("image: waiting for the camera's tf"), 5u);
  EXPECT_EQ(processed, frames_fed_ - 5);
  ASSERT_EQ(notices_.size(), 1u);
  EXPECT_NE(notices_[0].find("camera_fallback"), std::string::npos) << notices_[0];
}

TEST_F(PipelineWithoutCameraTfTest, WithoutAFallbackFramesAreRejected) {
  PipelineOptions options;
  options.camera_tf_wait_s = 0.5;
  makePipeline(options);
  EXPECT_EQ(feed(0.0, 1.0), 0);
  EXPECT_EQ(count("image: waiting for the camera's tf"), 5u);
  EXPECT_EQ(count("image: no camera extrinsics from tf and no camera_fallback parameters"), 5u);
}

}  // namespace
}  // namespace beacon_landing
