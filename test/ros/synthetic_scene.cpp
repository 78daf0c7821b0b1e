#include "synthetic_scene.hpp"

#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>

#include <opencv2/imgproc.hpp>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace test {

namespace {

// The approach: starts at the estimator's default prior and descends at 3 degrees.
const Eigen::Vector3d kStart(-1000.0, 0.0, 52.0);
constexpr double kSpeedMps = 25.0;
constexpr double kGlideDeg = 3.0;
constexpr int kWidth = 640;
constexpr int kHeight = 480;

Eigen::Isometry3d isometry(const Eigen::Vector3d& translation, const Eigen::Matrix3d& rotation) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  pose.translation() = translation;
  return pose;
}

}  // namespace

SyntheticScene::SyntheticScene(const RunwayModel& runway, const std::string& base_frame)
    : runway_(runway), base_frame_(base_frame) {
  Eigen::Matrix3d k;
  k << 600, 0, 320, 0, 600, 240, 0, 0, 1;
  std::string error;
  CameraModel::create(kWidth, kHeight, k, DistortionModel::kPlumbBob, {-0.05, 0.01, 0, 0, 0}, &camera_,
                      &error);
  // Forward-looking optical frame (z forward, x right, y down), pitched 3 degrees down.
  base_to_camera_ = isometry(Eigen::Vector3d(0.5, 0.0, -0.1),
                             rotationFromYawPitchRoll(0.0, degToRad(kGlideDeg), 0.0) *
                                 rotationFromYawPitchRoll(degToRad(-90), 0.0, degToRad(-90)));
  base_to_imu_ = isometry(Eigen::Vector3d(0.1, 0.0, 0.0), rotationFromYawPitchRoll(0.0, 0.0, kPi));
  base_to_altimeter_ = isometry(Eigen::Vector3d::Zero(), rotationFromYawPitchRoll(0.0, kPi / 2, 0.0));
}

Eigen::Isometry3d SyntheticScene::runwayToBase(double t) const {
  const double glide = degToRad(kGlideDeg);
  const Eigen::Vector3d position =
      kStart + t * kSpeedMps * Eigen::Vector3d(std::cos(glide), 0.0, -std::sin(glide));
  return isometry(position, Eigen::Matrix3d::Identity());  // wings level, nose on the horizon
}

std::vector<geometry_msgs::TransformStamped> SyntheticScene::staticTransforms() const {
  std::vector<geometry_msgs::TransformStamped> transforms;
  const std::pair<const char*, const Eigen::Isometry3d*> mountings[] = {
      {kCameraFrame, &base_to_camera_}, {kImuFrame, &base_to_imu_}, {kAltimeterFrame, &base_to_altimeter_}};
  for (const auto& mounting : mountings) {
    geometry_msgs::TransformStamped transform = tf2::eigenToTransform(*mounting.second);
    transform.header.frame_id = base_frame_;
    transform.child_frame_id = mounting.first;
    transforms.push_back(transform);
  }
  return transforms;
}

sensor_msgs::CameraInfo SyntheticScene::cameraInfo(const ros::Time& stamp) const {
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = kCameraFrame;
  info.width = kWidth;
  info.height = kHeight;
  info.distortion_model = "plumb_bob";
  info.D = camera_.distortion();
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(info.K.data()) = camera_.K();
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> p(info.P.data());
  p.setZero();
  p.leftCols<3>() = camera_.K();
  return info;
}

sensor_msgs::Imu SyntheticScene::imu(double t, const ros::Time& stamp) const {
  const Eigen::Matrix3d enu_to_runway = enuToRunwayRotation(runway_.azimuth_rad);
  const Eigen::Matrix3d enu_to_base = enu_to_runway.transpose() * runwayToBase(t).linear();
  const Eigen::Quaterniond enu_to_imu(enu_to_base * base_to_imu_.linear());
  sensor_msgs::Imu msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = kImuFrame;
  msg.orientation = tf2::toMsg(enu_to_imu);
  msg.orientation_covariance = {1e-5, 0, 0, 0, 1e-5, 0, 0, 0, 1e-3};
  msg.angular_velocity_covariance = {1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1e-6};
  msg.linear_acceleration.z = -9.81;  // the IMU is upside down
  msg.linear_acceleration_covariance = {1e-2, 0, 0, 0, 1e-2, 0, 0, 0, 1e-2};
  return msg;
}

sensor_msgs::Range SyntheticScene::altimeter(double t, const ros::Time& stamp) const {
  sensor_msgs::Range msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = kAltimeterFrame;
  msg.radiation_type = sensor_msgs::Range::INFRARED;
  msg.field_of_view = 0.05f;
  msg.min_range = 0.3f;
  msg.max_range = 100.0f;
  msg.range = static_cast<float>(runwayToBase(t).translation().z());
  return msg;
}

std::vector<Eigen::Vector2d> SyntheticScene::projectedBeacons(double t) const {
  const Eigen::Isometry3d camera_to_runway = (runwayToBase(t) * base_to_camera_).inverse();
  std::vector<Eigen::Vector2d> pixels;
  for (const Eigen::Vector2d& beacon : runway_.beacons) {
    const Eigen::Vector3d in_camera = camera_to_runway * Eigen::Vector3d(beacon.x(), beacon.y(), 0.0);
    if (in_camera.z() <= 1.0) continue;
    const Eigen::Vector2d pixel = camera_.projectToPixel(in_camera);
    if (pixel.x() >= 2 && pixel.y() >= 2 && pixel.x() < kWidth - 2 && pixel.y() < kHeight - 2) {
      pixels.push_back(pixel);
    }
  }
  return pixels;
}

int SyntheticScene::visibleBeacons(double t) const { return static_cast<int>(projectedBeacons(t).size()); }

sensor_msgs::Image SyntheticScene::image(double t, const ros::Time& stamp) const {
  cv::Mat frame(kHeight, kWidth, CV_8UC1, cv::Scalar(12));
  cv::RNG noise(static_cast<uint64_t>(stamp.toNSec()) | 1u);
  cv::Mat grain(kHeight, kWidth, CV_8UC1);
  noise.fill(grain, cv::RNG::UNIFORM, 0, 6);
  frame += grain;
  for (const Eigen::Vector2d& pixel : projectedBeacons(t)) {
    // 4 bits of sub-pixel precision so the dot's centroid is where the beacon projects.
    cv::circle(frame, cv::Point(cvRound(pixel.x() * 16), cvRound(pixel.y() * 16)), 2 * 16, cv::Scalar(230),
               cv::FILLED, cv::LINE_AA, 4);
  }
  cv::GaussianBlur(frame, frame, cv::Size(5, 5), 1.0);

  sensor_msgs::Image msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = kCameraFrame;
  msg.encoding = sensor_msgs::image_encodings::MONO8;
  msg.width = kWidth;
  msg.height = kHeight;
  msg.step = kWidth;
  msg.data.assign(frame.data, frame.data + frame.total());
  return msg;
}

}  // namespace test
}  // namespace beacon_landing
