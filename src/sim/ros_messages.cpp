#include "beacon_landing/sim/ros_messages.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cstring>

namespace beacon_landing {
namespace sim {

namespace {

std_msgs::Header header(const ros::Time& stamp, const char* frame) {
  std_msgs::Header h;
  h.stamp = stamp;
  h.frame_id = frame;
  return h;
}

geometry_msgs::Quaternion toMessage(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  m.w = q.w();
  return m;
}

template <typename Vector3Message>
Vector3Message toVector3(const Eigen::Vector3d& v) {
  Vector3Message m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

}  // namespace

sensor_msgs::Image toImageMessage(const ros::Time& stamp, const cv::Mat& image) {
  sensor_msgs::Image msg;
  msg.header = header(stamp, FrameNames::kCamera);
  msg.height = static_cast<std::uint32_t>(image.rows);
  msg.width = static_cast<std::uint32_t>(image.cols);
  msg.encoding = image.depth() == CV_8U ? sensor_msgs::image_encodings::MONO8 : sensor_msgs::image_encodings::MONO16;
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(image.cols * image.elemSize());
  msg.data.resize(static_cast<size_t>(msg.step) * msg.height);
  for (int row = 0; row < image.rows; ++row) {
    std::memcpy(&msg.data[static_cast<size_t>(row) * msg.step], image.ptr(row), msg.step);
  }
  return msg;
}

sensor_msgs::CameraInfo toCameraInfoMessage(const ros::Time& stamp, const CameraModel& camera) {
  sensor_msgs::CameraInfo msg;
  msg.header = header(stamp, FrameNames::kCamera);
  msg.width = static_cast<std::uint32_t>(camera.width());
  msg.height = static_cast<std::uint32_t>(camera.height());
  switch (camera.distortionModel()) {
    case DistortionModel::kRationalPolynomial:
      msg.distortion_model = "rational_polynomial";
      break;
    default:
      msg.distortion_model = "plumb_bob";  // with all-zero D when there is no distortion
      break;
  }
  msg.D = camera.distortion();
  const size_t coefficients = msg.distortion_model == "rational_polynomial" ? 8 : 5;
  msg.D.resize(coefficients, 0.0);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      msg.K[3 * r + c] = camera.K()(r, c);
      msg.R[3 * r + c] = r == c ? 1.0 : 0.0;
      msg.P[4 * r + c] = camera.K()(r, c);
    }
  }
  return msg;
}

sensor_msgs::Imu toImuMessage(const ros::Time& stamp, const ImuReading& reading) {
  sensor_msgs::Imu msg;
  msg.header = header(stamp, FrameNames::kImu);
  msg.orientation = toMessage(reading.orientation_enu);
  msg.angular_velocity = toVector3<geometry_msgs::Vector3>(reading.angular_velocity);
  msg.linear_acceleration = toVector3<geometry_msgs::Vector3>(reading.linear_acceleration);
  for (int i = 0; i < 3; ++i) {
    msg.orientation_covariance[4 * i] = reading.orientation_variance[i];
    msg.angular_velocity_covariance[4 * i] = reading.angular_velocity_variance;
    msg.linear_acceleration_covariance[4 * i] = reading.linear_acceleration_variance;
  }
  return msg;
}

sensor_msgs::Range toRangeMessage(const ros::Time& stamp, const RangeReading& reading) {
  sensor_msgs::Range msg;
  msg.header = header(stamp, FrameNames::kAltimeter);
  msg.radiation_type = sensor_msgs::Range::INFRARED;
  msg.field_of_view = static_cast<float>(reading.field_of_view);
  msg.min_range = static_cast<float>(reading.min_range);
  msg.max_range = static_cast<float>(reading.max_range);
  msg.range = static_cast<float>(reading.range);
  return msg;
}

sensor_msgs::MagneticField toMagneticFieldMessage(const ros::Time& stamp, const MagneticReading& reading) {
  sensor_msgs::MagneticField msg;
  msg.header = header(stamp, FrameNames::kMagnetometer);
  msg.magnetic_field = toVector3<geometry_msgs::Vector3>(reading.field_t);
  for (int i = 0; i < 3; ++i) msg.magnetic_field_covariance[4 * i] = reading.variance;
  return msg;
}

geometry_msgs::PoseStamped toGroundTruthMessage(const ros::Time& stamp, const TrajectoryState& truth) {
  geometry_msgs::PoseStamped msg;
  msg.header = header(stamp, FrameNames::kRunway);
  msg.pose.position = toVector3<geometry_msgs::Point>(truth.position);
  msg.pose.orientation = toMessage(truth.orientation);
  return msg;
}

tf2_msgs::TFMessage toStaticTransformMessage(const ros::Time& stamp, const std::vector<StaticTransform>& transforms) {
  tf2_msgs::TFMessage msg;
  for (const StaticTransform& t : transforms) {
    geometry_msgs::TransformStamped ts;
    ts.header = header(stamp, FrameNames::kBase);
    ts.child_frame_id = t.child_frame;
    ts.transform.translation = toVector3<geometry_msgs::Vector3>(t.base_from_child.translation());
    ts.transform.rotation = toMessage(Eigen::Quaterniond(t.base_from_child.linear()).normalized());
    msg.transforms.push_back(ts);
  }
  return msg;
}

}  // namespace sim
}  // namespace beacon_landing
