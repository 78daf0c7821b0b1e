// The message adapters against issue 6's bad-input cases 1-3, 5, 7 and 11: each rejected with a
// reason, good messages converted correctly.
#include <gtest/gtest.h>
#include <sensor_msgs/image_encodings.h>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/ros/message_adapters.hpp"

namespace beacon_landing {
namespace {

using Kind = AdapterVerdict::Kind;

void expectRejected(const AdapterVerdict& verdict, const std::string& mentions) {
  EXPECT_EQ(verdict.kind, Kind::kRejected) << verdict.message();
  EXPECT_NE(verdict.message().find(mentions), std::string::npos)
      << "'" << verdict.message() << "' does not mention '" << mentions << "'";
}

// --- Images (cases 1 and 2) --------------------------------------------------------------------

sensor_msgs::Image makeImage(const std::string& encoding, int width, int height, int bytes_per_pixel) {
  sensor_msgs::Image image;
  image.header.stamp = ros::Time(10.0);
  image.encoding = encoding;
  image.width = width;
  image.height = height;
  image.step = width * bytes_per_pixel;
  image.data.assign(image.step * height, 0);
  return image;
}

TEST(ImageAdapter, Mono8AndMono16AreViewedInPlace) {
  cv::Mat buffer;
  GreyImageView view;
  const sensor_msgs::Image mono8 = makeImage("mono8", 8, 4, 1);
  ASSERT_TRUE(greyViewFromImage(mono8, 8, 4, &buffer, &view).accepted());
  EXPECT_EQ(view.data, mono8.data.data());
  EXPECT_EQ(view.bits_per_pixel, 8);
  EXPECT_EQ(view.step, 8u);
  EXPECT_DOUBLE_EQ(view.stamp, 10.0);

  const sensor_msgs::Image mono16 = makeImage("mono16", 8, 4, 2);
  ASSERT_TRUE(greyViewFromImage(mono16, 8, 4, &buffer, &view).accepted());
  EXPECT_EQ(view.data, mono16.data.data());
  EXPECT_EQ(view.bits_per_pixel, 16);
  EXPECT_TRUE(buffer.empty()) << "no copy for the host's byte order";
}

TEST(ImageAdapter, Mono16OfTheOtherByteOrderIsSwapped) {
  sensor_msgs::Image image = makeImage("mono16", 2, 1, 2);
  image.is_bigendian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__ ? 0 : 1;
  image.data = {0x12, 0x34, 0xAB, 0xCD};
  cv::Mat buffer;
  GreyImageView view;
  ASSERT_TRUE(greyViewFromImage(image, 2, 1, &buffer, &view).accepted());
  const auto* pixels = reinterpret_cast<const std::uint16_t*>(view.data);
  EXPECT_EQ(pixels[0], 0x1234);
  EXPECT_EQ(pixels[1], 0xABCD);
  EXPECT_EQ(view.bits_per_pixel, 16);
}

TEST(ImageAdapter, ColourIsConvertedToGreyWithItsChannelOrder) {
  cv::Mat buffer;
  GreyImageView view;
  sensor_msgs::Image rgb = makeImage("rgb8", 2, 2, 3);
  rgb.data[0] = 255;  // first pixel pure red in rgb8
  ASSERT_TRUE(greyViewFromImage(rgb, 2, 2, &buffer, &view).accepted());
  EXPECT_EQ(view.bits_per_pixel, 8);
  EXPECT_NEAR(view.data[0], 76, 1);  // 0.299 * 255
  EXPECT_EQ(view.data[1], 0);

  sensor_msgs::Image bgr = rgb;
  bgr.encoding = "bgr8";  // the same byte is now blue
  const std::uint8_t* previous_buffer = buffer.data;
  ASSERT_TRUE(greyViewFromImage(bgr, 2, 2, &buffer, &view).accepted());
  EXPECT_NEAR(view.data[0], 29, 1);  // 0.114 * 255
  EXPECT_EQ(buffer.data, previous_buffer) << "the conversion buffer is reused";
}

TEST(ImageAdapter, OtherEncodingsAreRejectedByName) {
  cv::Mat buffer;
  GreyImageView view;
  for (const std::string encoding : {"32FC1", "bayer_rggb8", "yuv422", "rgba8", ""}) {
    expectRejected(greyViewFromImage(makeImage(encoding, 4, 4, 4), 4, 4, &buffer, &view),
                   "'" + encoding + "'");
  }
}

TEST(ImageAdapter, InconsistentGeometryIsRejected) {
  cv::Mat buffer;
  GreyImageView view;
  expectRejected(greyViewFromImage(makeImage("mono8", 8, 4, 1), 640, 480, &buffer, &view),
                 "size differs from camera_info");

  sensor_msgs::Image short_step = makeImage("mono16", 8, 4, 2);
  short_step.step = 8;  // one byte per pixel for a 16-bit image
  expectRejected(greyViewFromImage(short_step, 8, 4, &buffer, &view), "step");

  sensor_msgs::Image short_data = makeImage("rgb8", 8, 4, 3);
  short_data.data.resize(short_data.data.size() - 1);
  expectRejected(greyViewFromImage(short_data, 8, 4, &buffer, &view), "data shorter");

  sensor_msgs::Image odd_step = makeImage("mono16", 8, 4, 2);
  odd_step.step = 17;
  odd_step.data.resize(17 * 4);
  expectRejected(greyViewFromImage(odd_step, 8, 4, &buffer, &view), "odd step");
}

// --- CameraInfo (case 3) ---------------------------------------------------------------------

sensor_msgs::CameraInfo makeInfo() {
  sensor_msgs::CameraInfo info;
  info.width = 640;
  info.height = 480;
  info.K = {500, 0, 320, 0, 500, 240, 0, 0, 1};
  info.distortion_model = "plumb_bob";
  info.D = {-0.1, 0.01, 0.0, 0.0, 0.0};
  return info;
}

TEST(CameraInfoAdapter, AcceptsACalibratedCamera) {
  CameraModel camera;
  ASSERT_TRUE(cameraModelFromInfo(makeInfo(), &camera).accepted());
  EXPECT_EQ(camera.width(), 640);
  EXPECT_DOUBLE_EQ(camera.fx(), 500.0);
  EXPECT_EQ(camera.distortionModel(), DistortionModel::kPlumbBob);
  sensor_msgs::CameraInfo rational = makeInfo();
  rational.distortion_model = "rational_polynomial";
  rational.D = {-0.1, 0.01, 0, 0, 0, 0.001, 0, 0};
  EXPECT_TRUE(cameraModelFromInfo(rational, &camera).accepted());
}

TEST(CameraInfoAdapter, RejectsUncalibratedUnknownModelAndWrongD) {
  CameraModel camera;
  sensor_msgs::CameraInfo uncalibrated = makeInfo();
  uncalibrated.K.fill(0.0);
  expectRejected(cameraModelFromInfo(uncalibrated, &camera), "uncalibrated");

  sensor_msgs::CameraInfo unknown = makeInfo();
  unknown.distortion_model = "equidistant";
  expectRejected(cameraModelFromInfo(unknown, &camera), "'equidistant'");

  sensor_msgs::CameraInfo wrong_d = makeInfo();
  wrong_d.D = {-0.1, 0.01, 0.0, 0.0};
  expectRejected(cameraModelFromInfo(wrong_d, &camera), "D");

  sensor_msgs::CameraInfo binned = makeInfo();
  binned.binning_x = 2;
  expectRejected(cameraModelFromInfo(binned, &camera), "binning");
}

TEST(CameraInfoAdapter, SameCalibrationIgnoresTheHeader) {
  sensor_msgs::CameraInfo a = makeInfo();
  sensor_msgs::CameraInfo b = makeInfo();
  b.header.stamp = ros::Time(99.0);
  EXPECT_TRUE(sameCalibration(a, b));
  b.K[2] = 321;
  EXPECT_FALSE(sameCalibration(a, b));
}

// --- IMU (case 5) ------------------------------------------------------------------------------

geometry_msgs::Quaternion toMsg(const Eigen::Quaterniond& q, double scale = 1.0) {
  geometry_msgs::Quaternion msg;
  msg.w = q.w() * scale;
  msg.x = q.x() * scale;
  msg.y = q.y() * scale;
  msg.z = q.z() * scale;
  return msg;
}

sensor_msgs::Imu makeImu() {
  sensor_msgs::Imu imu;
  imu.header.stamp = ros::Time(5.0);
  imu.orientation.w = 1.0;
  imu.orientation_covariance = {1e-4, 0, 0, 0, 3e-4, 0, 0, 0, 1e-2};
  return imu;
}

TEST(ImuAdapter, RotatesTheImuMountingIntoTheBaseFrame) {
  // The IMU sits yawed +90 degrees in the base frame; it reports its own yaw of 30 degrees in ENU.
  const Eigen::Quaterniond base_to_imu(Eigen::AngleAxisd(degToRad(90), Eigen::Vector3d::UnitZ()));
  sensor_msgs::Imu imu = makeImu();
  imu.orientation = toMsg(Eigen::Quaterniond(Eigen::AngleAxisd(degToRad(30), Eigen::Vector3d::UnitZ())));
  imu.angular_velocity.x = 0.2;  // about the IMU's x, which is the base's y
  imu.angular_velocity_covariance = {1e-6, 0, 0, 0, 4e-6, 0, 0, 0, 9e-6};
  ImuSample sample;
  Eigen::Matrix3d rate_covariance;
  ASSERT_TRUE(imuToSample(imu, base_to_imu, &sample, &rate_covariance).accepted());
  const YawPitchRoll attitude = yawPitchRollFromRotation(sample.orientation_enu_base.toRotationMatrix());
  EXPECT_NEAR(radToDeg(attitude.yaw), -60.0, 1e-9);
  EXPECT_NEAR(attitude.pitch, 0.0, 1e-12);
  EXPECT_TRUE(sample.angular_velocity_base.isApprox(Eigen::Vector3d(0, 0.2, 0), 1e-12))
      << sample.angular_velocity_base.transpose();
  EXPECT_NEAR(rate_covariance(0, 0), 4e-6, 1e-15);  // base x is the IMU's -y
  EXPECT_NEAR(rate_covariance(1, 1), 1e-6, 1e-15);
  EXPECT_DOUBLE_EQ(sample.roll_pitch_variance, 2e-4);
  EXPECT_DOUBLE_EQ(sample.stamp, 5.0);
}

// The specific force turns with the mounting like the rates; covariance[0] == -1 (REP 145: no
// acceleration) leaves the sample without one, and the estimator's smoother without the aid.
TEST(ImuAdapter, CarriesTheSpecificForceUnlessTheImuHasNone) {
  const Eigen::Quaterniond base_to_imu(Eigen::AngleAxisd(degToRad(90), Eigen::Vector3d::UnitZ()));
  sensor_msgs::Imu imu = makeImu();
  imu.linear_acceleration.x = 1.5;  // along the IMU's x, the base's y
  imu.linear_acceleration.z = 9.8;
  ImuSample sample;
  Eigen::Matrix3d rate_covariance;
  ASSERT_TRUE(imuToSample(imu, base_to_imu, &sample, &rate_covariance).accepted());
  EXPECT_TRUE(sample.has_specific_force);
  EXPECT_TRUE(sample.specific_force_base.isApprox(Eigen::Vector3d(0, 1.5, 9.8), 1e-12))
      << sample.specific_force_base.transpose();
  imu.linear_acceleration_covariance[0] = -1;
  ASSERT_TRUE(imuToSample(imu, base_to_imu, &sample, &rate_covariance).accepted());
  EXPECT_FALSE(sample.has_specific_force);
}

TEST(ImuAdapter, PitchOfAMountedImuBecomesTheBasePitch) {
  // IMU pitched nose-down by 10 degrees relative to the base; the aircraft is level.
  const Eigen::Quaterniond base_to_imu(Eigen::AngleAxisd(degToRad(10), Eigen::Vector3d::UnitY()));
  sensor_msgs::Imu imu = makeImu();
  imu.orientation = toMsg(base_to_imu);  // ENU == base for a level aircraft facing east
  ImuSample sample;
  Eigen::Matrix3d rate_covariance;
  ASSERT_TRUE(imuToSample(imu, base_to_imu, &sample, &rate_covariance).accepted());
  EXPECT_TRUE(sample.orientation_enu_base.isApprox(Eigen::Quaterniond::Identity(), 1e-12));
}

TEST(ImuAdapter, RejectsMissingOrientationAndNonFiniteValues) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  ImuSample sample;
  Eigen::Matrix3d rate_covariance;
  sensor_msgs::Imu no_orientation = makeImu();
  no_orientation.orientation_covariance[0] = -1;
  expectRejected(imuToSample(no_orientation, identity, &sample, &rate_covariance),
                 "orientation_covariance[0] == -1");

  sensor_msgs::Imu nan_orientation = makeImu();
  nan_orientation.orientation.x = std::nan("");
  expectRejected(imuToSample(nan_orientation, identity, &sample, &rate_covariance), "non-finite");
  sensor_msgs::Imu inf_rate = makeImu();
  inf_rate.angular_velocity.z = INFINITY;
  expectRejected(imuToSample(inf_rate, identity, &sample, &rate_covariance), "non-finite");
  sensor_msgs::Imu nan_acceleration = makeImu();
  nan_acceleration.linear_acceleration.y = std::nan("");
  expectRejected(imuToSample(nan_acceleration, identity, &sample, &rate_covariance), "non-finite");
  sensor_msgs::Imu nan_covariance = makeImu();
  nan_covariance.angular_velocity_covariance[4] = std::nan("");
  expectRejected(imuToSample(nan_covariance, identity, &sample, &rate_covariance), "non-finite");
}

TEST(ImuAdapter, NormalisesNearlyUnitQuaternionsAndRejectsOthers) {
  const Eigen::Quaterniond identity = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond yawed(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  ImuSample sample;
  Eigen::Matrix3d rate_covariance;
  sensor_msgs::Imu nearly_unit = makeImu();
  nearly_unit.orientation = toMsg(yawed, 1.005);
  ASSERT_TRUE(imuToSample(nearly_unit, identity, &sample, &rate_covariance).accepted());
  EXPECT_NEAR(sample.orientation_enu_base.norm(), 1.0, 1e-12);
  EXPECT_TRUE(sample.orientation_enu_base.isApprox(yawed, 1e-12));

  for (double scale : {0.0, 1e-6, 0.5, 2.0}) {
    sensor_msgs::Imu bad = makeImu();
    bad.orientation = toMsg(yawed, scale);
    expectRejected(imuToSample(bad, identity, &sample, &rate_covariance), "not unit");
  }
}

// --- Altimeter and magnetometer (case 7) -------------------------------------------------------

sensor_msgs::Range makeRange(float range) {
  sensor_msgs::Range msg;
  msg.header.stamp = ros::Time(7.0);
  msg.min_range = 0.2f;
  msg.max_range = 100.0f;
  msg.range = range;
  return msg;
}

TEST(RangeAdapter, FollowsRep117) {
  Eigen::Isometry3d base_to_sensor = Eigen::Isometry3d::Identity();
  base_to_sensor.translation() = Eigen::Vector3d(0.3, 0, -0.1);
  RangeSample sample;
  ASSERT_TRUE(rangeToSample(makeRange(42.5f), base_to_sensor, &sample).accepted());
  EXPECT_DOUBLE_EQ(sample.range, 42.5);
  EXPECT_DOUBLE_EQ(sample.stamp, 7.0);
  EXPECT_TRUE(sample.base_to_sensor.isApprox(base_to_sensor));

  EXPECT_EQ(rangeToSample(makeRange(INFINITY), base_to_sensor, &sample).kind, Kind::kIgnored);
  EXPECT_EQ(rangeToSample(makeRange(-INFINITY), base_to_sensor, &sample).kind, Kind::kIgnored);
  EXPECT_EQ(rangeToSample(makeRange(150.0f), base_to_sensor, &sample).kind, Kind::kIgnored);
  EXPECT_EQ(rangeToSample(makeRange(0.1f), base_to_sensor, &sample).kind, Kind::kIgnored);
  expectRejected(rangeToSample(makeRange(NAN), base_to_sensor, &sample), "NaN");
  sensor_msgs::Range bad_limits = makeRange(10.0f);
  bad_limits.max_range = NAN;
  expectRejected(rangeToSample(bad_limits, base_to_sensor, &sample), "min_range/max_range");
}

TEST(MagneticFieldAdapter, RotatesGoodFieldsAndRejectsBadOnes) {
  const Eigen::Quaterniond base_to_sensor(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()));
  sensor_msgs::MagneticField msg;
  msg.header.stamp = ros::Time(3.0);
  msg.magnetic_field.x = 2e-5;
  msg.magnetic_field.z = 4e-5;
  MagneticSample sample;
  ASSERT_TRUE(magneticFieldToSample(msg, base_to_sensor, &sample).accepted());
  EXPECT_TRUE(sample.field_base.isApprox(Eigen::Vector3d(2e-5, 0, -4e-5), 1e-9)) << sample.field_base;

  sensor_msgs::MagneticField nan_field = msg;
  nan_field.magnetic_field.y = std::nan("");
  expectRejected(magneticFieldToSample(nan_field, base_to_sensor, &sample), "non-finite");
  sensor_msgs::MagneticField zero;
  expectRejected(magneticFieldToSample(zero, base_to_sensor, &sample), "all-zero");
  sensor_msgs::MagneticField saturated = msg;
  saturated.magnetic_field.x = 0.5;  // gauss passed off as tesla, or a railed sensor
  expectRejected(magneticFieldToSample(saturated, base_to_sensor, &sample), "implausible magnitude");
}

// --- initialpose (case 11) ---------------------------------------------------------------------

geometry_msgs::PoseWithCovarianceStamped makeInitialPose(const std::string& frame) {
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.frame_id = frame;
  msg.pose.pose.position.x = -600;
  msg.pose.pose.position.y = 12;
  msg.pose.pose.position.z = 30;
  msg.pose.pose.orientation = toMsg(Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ())));
  msg.pose.covariance[0] = 25.0;   // x: 5 m
  msg.pose.covariance[7] = 0.25;   // y: 0.5 m, below the floor
  msg.pose.covariance[14] = 0.0;   // z: rviz sends none
  msg.pose.covariance[35] = 0.01;  // yaw: 0.1 rad
  return msg;
}

TEST(InitialPoseAdapter, ConvertsWithSigmaFloors) {
  ReseedRequest request;
  ASSERT_TRUE(initialPoseToReseed(makeInitialPose("/runway"), "runway", &request).accepted());
  EXPECT_TRUE(request.position.isApprox(Eigen::Vector3d(-600, 12, 30)));
  EXPECT_NEAR(request.yaw_rad, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(request.sigma[0], 5.0);
  EXPECT_DOUBLE_EQ(request.sigma[1], kReseedMinSigmaXy);
  EXPECT_DOUBLE_EQ(request.sigma[2], kReseedMinSigmaZ);
  EXPECT_NEAR(request.sigma[3], 0.1, 1e-12);
}

TEST(InitialPoseAdapter, RejectsOtherFramesAndNonFiniteValues) {
  ReseedRequest request;
  expectRejected(initialPoseToReseed(makeInitialPose("map"), "runway", &request), "'map'");
  geometry_msgs::PoseWithCovarianceStamped nan_pose = makeInitialPose("runway");
  nan_pose.pose.pose.position.y = std::nan("");
  expectRejected(initialPoseToReseed(nan_pose, "runway", &request), "non-finite");
  geometry_msgs::PoseWithCovarianceStamped nan_covariance = makeInitialPose("runway");
  nan_covariance.pose.covariance[35] = INFINITY;
  expectRejected(initialPoseToReseed(nan_covariance, "runway", &request), "non-finite");
  geometry_msgs::PoseWithCovarianceStamped zero_quaternion = makeInitialPose("runway");
  zero_quaternion.pose.pose.orientation = geometry_msgs::Quaternion();
  zero_quaternion.pose.pose.orientation.w = 0.0;
  expectRejected(initialPoseToReseed(zero_quaternion, "runway", &request), "quaternion");
}

}  // namespace
}  // namespace beacon_landing
