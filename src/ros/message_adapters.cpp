#include "beacon_landing/ros/message_adapters.hpp"

#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {

// A quaternion this close to unit norm is a rounding matter and is normalised; further off it
// means the driver sends something else (or garbage).
constexpr double kQuaternionNormTolerance = 1e-2;
// The Earth's field is 25-65 uT; far outside this a magnetometer is saturated or not in tesla.
constexpr double kMinFieldTesla = 1e-6;
constexpr double kMaxFieldTesla = 1e-3;

template <typename T>
std::string str(const T& value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

template <size_t N>
bool allFinite(const boost::array<double, N>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool finite(const geometry_msgs::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool finite(const geometry_msgs::Quaternion& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Matrix3d toMatrix3(const boost::array<double, 9>& row_major) {
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(row_major.data());
}

/*! Normalises a quaternion that is close to unit; false (with the norm in \p detail) otherwise. */
bool unitQuaternion(const geometry_msgs::Quaternion& msg, Eigen::Quaterniond* q, std::string* detail) {
  const Eigen::Quaterniond raw(msg.w, msg.x, msg.y, msg.z);
  const double norm = raw.norm();
  if (std::abs(norm - 1.0) > kQuaternionNormTolerance) {
    *detail = "norm " + str(norm);
    return false;
  }
  *q = raw.normalized();
  return true;
}

bool hostIsBigEndian() { return __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__; }

}  // namespace

std::string normalizedFrameId(const std::string& frame_id) {
  const size_t first = frame_id.find_first_not_of('/');
  return first == std::string::npos ? std::string() : frame_id.substr(first);
}

AdapterVerdict imuToSample(const sensor_msgs::Imu& msg, const Eigen::Quaterniond& base_to_imu,
                           ImuSample* sample, Eigen::Matrix3d* angular_velocity_covariance) {
  if (msg.orientation_covariance[0] == -1.0) {
    return AdapterVerdict::reject(
        "no orientation (orientation_covariance[0] == -1); this estimator needs an IMU that "
        "provides roll and pitch");
  }
  if (!finite(msg.orientation) || !finite(msg.angular_velocity) || !finite(msg.linear_acceleration) ||
      !allFinite(msg.orientation_covariance) || !allFinite(msg.angular_velocity_covariance) ||
      !allFinite(msg.linear_acceleration_covariance)) {
    return AdapterVerdict::reject("non-finite value");
  }
  Eigen::Quaterniond enu_to_imu;
  std::string detail;
  if (!unitQuaternion(msg.orientation, &enu_to_imu, &detail)) {
    return AdapterVerdict::reject("orientation quaternion is not unit", detail);
  }
  const double roll_variance = msg.orientation_covariance[0];
  const double pitch_variance = msg.orientation_covariance[4];
  if (roll_variance < 0.0 || pitch_variance < 0.0) {
    return AdapterVerdict::reject("negative orientation variance");
  }

  ImuSample converted;
  converted.stamp = msg.header.stamp.toSec();
  // The IMU frame's attitude composed with the inverse mounting gives the base frame's attitude.
  converted.orientation_enu_base = (enu_to_imu * base_to_imu.inverse()).normalized();
  converted.angular_velocity_base = base_to_imu * toEigen(msg.angular_velocity);
  // Zero means "unknown" in sensor_msgs; the core's default then stands.
  if (roll_variance > 0.0 || pitch_variance > 0.0) {
    converted.roll_pitch_variance = 0.5 * (roll_variance + pitch_variance);
  }
  // -1 in the first element: the IMU gives no acceleration (REP 145).
  converted.has_specific_force = msg.linear_acceleration_covariance[0] != -1.0;
  converted.specific_force_base = base_to_imu * toEigen(msg.linear_acceleration);
  const Eigen::Matrix3d rotation = base_to_imu.toRotationMatrix();
  *angular_velocity_covariance = rotation * toMatrix3(msg.angular_velocity_covariance) * rotation.transpose();
  *sample = converted;
  return AdapterVerdict::accept();
}

AdapterVerdict rangeToSample(const sensor_msgs::Range& msg, const Eigen::Isometry3d& base_to_sensor,
                             RangeSample* sample) {
  const double range = msg.range;
  if (std::isnan(range)) return AdapterVerdict::reject("NaN range (invalid reading)");
  if (!std::isfinite(msg.min_range) || !std::isfinite(msg.max_range) || msg.min_range < 0.0f ||
      msg.min_range >= msg.max_range) {
    return AdapterVerdict::reject("inconsistent min_range/max_range",
                                  "[" + str(msg.min_range) + ", " + str(msg.max_range) + "]");
  }
  if (range == INFINITY) return AdapterVerdict::ignore("+inf: nothing within range");
  if (range == -INFINITY) return AdapterVerdict::ignore("-inf: too close to measure");
  if (range < msg.min_range || range > msg.max_range) {
    return AdapterVerdict::ignore("outside [min_range, max_range]", str(range));
  }
  sample->stamp = msg.header.stamp.toSec();
  sample->range = range;
  sample->base_to_sensor = base_to_sensor;
  return AdapterVerdict::accept();
}

AdapterVerdict magneticFieldToSample(const sensor_msgs::MagneticField& msg,
                                     const Eigen::Quaterniond& base_to_sensor, MagneticSample* sample) {
  if (!finite(msg.magnetic_field)) return AdapterVerdict::reject("non-finite field");
  const Eigen::Vector3d field = toEigen(msg.magnetic_field);
  const double magnitude = field.norm();
  if (magnitude == 0.0) return AdapterVerdict::reject("all-zero field (no reading)");
  if (magnitude < kMinFieldTesla || magnitude > kMaxFieldTesla) {
    return AdapterVerdict::reject("implausible magnitude (saturated, or not in tesla)",
                                  str(magnitude) + " T");
  }
  sample->stamp = msg.header.stamp.toSec();
  sample->field_base = base_to_sensor * field;
  return AdapterVerdict::accept();
}

AdapterVerdict cameraModelFromInfo(const sensor_msgs::CameraInfo& info, CameraModel* camera) {
  if (std::all_of(info.K.begin(), info.K.end(), [](double v) { return v == 0.0; })) {
    return AdapterVerdict::reject("uncalibrated camera (K is all zero)");
  }
  if (info.binning_x > 1 || info.binning_y > 1) {
    return AdapterVerdict::reject("binning is not supported",
                                  str(info.binning_x) + "x" + str(info.binning_y));
  }
  const auto& roi = info.roi;
  const bool full_frame_roi =
      roi.width == 0 || roi.height == 0 ||
      (roi.x_offset == 0 && roi.y_offset == 0 && roi.width == info.width && roi.height == info.height);
  if (!full_frame_roi) return AdapterVerdict::reject("region of interest is not supported");
  DistortionModel model;
  if (!parseDistortionModel(info.distortion_model, &model)) {
    return AdapterVerdict::reject("unknown distortion model", "'" + info.distortion_model + "'");
  }
  const Eigen::Matrix3d k = toMatrix3(info.K);
  std::string error;
  if (!CameraModel::create(static_cast<int>(info.width), static_cast<int>(info.height), k, model, info.D,
                           camera, &error)) {
    return AdapterVerdict::reject("invalid calibration", error);
  }
  return AdapterVerdict::accept();
}

bool sameCalibration(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b) {
  return a.width == b.width && a.height == b.height && a.K == b.K && a.D == b.D &&
         a.distortion_model == b.distortion_model && a.binning_x == b.binning_x &&
         a.binning_y == b.binning_y && a.roi == b.roi;
}

AdapterVerdict greyViewFromImage(const sensor_msgs::Image& image, int expected_width, int expected_height,
                                 cv::Mat* buffer, GreyImageView* view) {
  namespace enc = sensor_msgs::image_encodings;
  int bytes_per_pixel = 0;
  if (image.encoding == enc::MONO8) {
    bytes_per_pixel = 1;
  } else if (image.encoding == enc::MONO16) {
    bytes_per_pixel = 2;
  } else if (image.encoding == enc::RGB8 || image.encoding == enc::BGR8) {
    bytes_per_pixel = 3;
  } else {
    return AdapterVerdict::reject("unsupported encoding (need mono8, mono16, rgb8 or bgr8)",
                                  "'" + image.encoding + "'");
  }
  const int width = static_cast<int>(image.width);
  const int height = static_cast<int>(image.height);
  if (image.width != static_cast<unsigned>(expected_width) ||
      image.height != static_cast<unsigned>(expected_height)) {
    return AdapterVerdict::reject("image size differs from camera_info",
                                  str(image.width) + "x" + str(image.height) + " vs " + str(expected_width) +
                                      "x" + str(expected_height));
  }
  if (width <= 0 || height <= 0) return AdapterVerdict::reject("empty image");
  const size_t row_bytes = static_cast<size_t>(image.width) * bytes_per_pixel;
  if (image.step < row_bytes) {
    return AdapterVerdict::reject("step shorter than a row",
                                  "step " + str(image.step) + " < " + str(row_bytes));
  }
  if (bytes_per_pixel == 2 && image.step % 2 != 0) {
    return AdapterVerdict::reject("odd step for a 16-bit image", "step " + str(image.step));
  }
  const size_t needed = static_cast<size_t>(image.step) * image.height;
  if (image.data.size() < needed) {
    return AdapterVerdict::reject("data shorter than step x height",
                                  str(image.data.size()) + " < " + str(needed) + " bytes");
  }

  // cv::Mat wants a mutable pointer; the wrapped message data is only read.
  auto* data = const_cast<std::uint8_t*>(image.data.data());
  GreyImageView grey;
  grey.stamp = image.header.stamp.toSec();
  grey.width = width;
  grey.height = height;
  if (bytes_per_pixel == 3) {
    const cv::Mat colour(height, width, CV_8UC3, data, image.step);
    cv::cvtColor(colour, *buffer, image.encoding == enc::RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  } else if (bytes_per_pixel == 2 && (image.is_bigendian != 0) != hostIsBigEndian()) {
    const cv::Mat swapped_order(height, width, CV_16UC1, data, image.step);
    buffer->create(height, width, CV_16UC1);
    for (int row = 0; row < height; ++row) {
      const auto* in = swapped_order.ptr<std::uint16_t>(row);
      auto* out = buffer->ptr<std::uint16_t>(row);
      for (int col = 0; col < width; ++col)
        out[col] = static_cast<std::uint16_t>((in[col] << 8) | (in[col] >> 8));
    }
  } else {
    grey.data = data;
    grey.step = image.step;
    grey.bits_per_pixel = 8 * bytes_per_pixel;
    *view = grey;
    return AdapterVerdict::accept();
  }
  grey.data = buffer->data;
  grey.step = buffer->step[0];
  grey.bits_per_pixel = buffer->depth() == CV_16U ? 16 : 8;
  *view = grey;
  return AdapterVerdict::accept();
}

AdapterVerdict initialPoseToReseed(const geometry_msgs::PoseWithCovarianceStamped& msg,
                                   const std::string& runway_frame, ReseedRequest* request) {
  const std::string frame = normalizedFrameId(msg.header.frame_id);
  if (frame != runway_frame) {
    return AdapterVerdict::reject("not in the runway frame",
                                  "frame '" + msg.header.frame_id + "', expected '" + runway_frame + "'");
  }
  const auto& pose = msg.pose.pose;
  if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(pose.position.z) ||
      !finite(pose.orientation) || !allFinite(msg.pose.covariance)) {
    return AdapterVerdict::reject("non-finite value");
  }
  const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z);
  if (q.norm() < 1e-3) return AdapterVerdict::reject("degenerate orientation quaternion");
  const auto& cov = msg.pose.covariance;
  const double variances[4] = {cov[0], cov[7], cov[14], cov[35]};  // x, y, z, yaw
  if (std::any_of(std::begin(variances), std::end(variances), [](double v) { return v < 0.0; })) {
    return AdapterVerdict::reject("negative variance");
  }
  request->position = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  request->yaw_rad = yawPitchRollFromRotation(q.normalized().toRotationMatrix()).yaw;
  const double floors[4] = {kReseedMinSigmaXy, kReseedMinSigmaXy, kReseedMinSigmaZ,
                            degToRad(kReseedMinSigmaYawDeg)};
  for (int i = 0; i < 4; ++i) request->sigma[i] = std::max(std::sqrt(variances[i]), floors[i]);
  return AdapterVerdict::accept();
}

}  // namespace beacon_landing
