#pragma once
/*! \file message_adapters.hpp
 *  Pure conversions from ROS messages to the core's samples, with the checks that make bad input
 *  a clean rejection instead of a wrong estimate. No tf and no state: the extrinsics come in as
 *  arguments, so each case is unit-testable without a master.
 */

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/Range.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/core/sensor_samples.hpp"

namespace beacon_landing {

/*! What an adapter decided about a message. */
struct AdapterVerdict {
  enum class Kind { kAccepted, kIgnored, kRejected };
  Kind kind = Kind::kAccepted;
  /*! Fixed wording per case, the diagnostics key, e.g. "unsupported encoding". */
  std::string reason;
  /*! The values involved, for the log, e.g. "'32FC1'". May be empty. */
  std::string detail;

  static AdapterVerdict accept() { return {}; }
  static AdapterVerdict ignore(std::string reason, std::string detail = {}) {
    return {Kind::kIgnored, std::move(reason), std::move(detail)};
  }
  static AdapterVerdict reject(std::string reason, std::string detail = {}) {
    return {Kind::kRejected, std::move(reason), std::move(detail)};
  }
  bool accepted() const { return kind == Kind::kAccepted; }
  /*! Reason and detail in one line. */
  std::string message() const { return detail.empty() ? reason : reason + " (" + detail + ")"; }
};

/*! tf2 refuses frame ids with a leading '/', which ROS 1 drivers still send. */
std::string normalizedFrameId(const std::string& frame_id);

/*! IMU orientation (IMU frame in ENU) to the base frame's attitude and body rates.
 *  \p base_to_imu rotates IMU-frame vectors into the base frame. Rejects a message without
 *  orientation (orientation_covariance[0] == -1), any non-finite field, and a quaternion whose
 *  norm is not within 1e-2 of one (it is normalised when it is). \p angular_velocity_covariance
 *  receives the rate covariance rotated into base (zero when the message gives none). */
AdapterVerdict imuToSample(const sensor_msgs::Imu& msg, const Eigen::Quaterniond& base_to_imu,
                           ImuSample* sample, Eigen::Matrix3d* angular_velocity_covariance);

/*! Altimeter range per REP-117: +inf (nothing in range), -inf (too close) and readings outside
 *  [min_range, max_range] are ignored; NaN and inconsistent limits are rejected.
 *  \p base_to_sensor is the pose of the message's frame in the base frame. */
AdapterVerdict rangeToSample(const sensor_msgs::Range& msg, const Eigen::Isometry3d& base_to_sensor,
                             RangeSample* sample);

/*! Magnetic field in tesla rotated into the base frame; rejects non-finite, all-zero (no
 *  reading) and implausible magnitudes (saturated, or not in tesla). */
AdapterVerdict magneticFieldToSample(const sensor_msgs::MagneticField& msg,
                                     const Eigen::Quaterniond& base_to_sensor, MagneticSample* sample);

/*! Intrinsics from CameraInfo; rejects an uncalibrated camera (K all zero), binning or ROI, an
 *  unknown distortion model and whatever CameraModel::create refuses. */
AdapterVerdict cameraModelFromInfo(const sensor_msgs::CameraInfo& info, CameraModel* camera);

/*! True when both describe the same calibration (size, K, D, model, binning, ROI), so the
 *  camera model is rebuilt only when it changes. */
bool sameCalibration(const sensor_msgs::CameraInfo& a, const sensor_msgs::CameraInfo& b);

/*! A grey view of the image for the detector. mono8 and mono16 are viewed in place; rgb8/bgr8
 *  (and mono16 of the other byte order) are converted into \p buffer, which is reused across
 *  frames. Rejects other encodings, a size other than \p expected_width x \p expected_height,
 *  a short step and short data. The view lives as long as \p image and \p buffer. */
AdapterVerdict greyViewFromImage(const sensor_msgs::Image& image, int expected_width, int expected_height,
                                 cv::Mat* buffer, GreyImageView* view);

/*! An initialpose re-seed request. */
struct ReseedRequest {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  Eigen::Vector4d sigma = Eigen::Vector4d::Ones();  // x, y, z, yaw (rad)
};

/*! Smallest spread a re-seed gets, whatever the covariance says: rviz sends z variance 0. */
constexpr double kReseedMinSigmaXy = 1.0;  // m
constexpr double kReseedMinSigmaZ = 1.0;   // m
constexpr double kReseedMinSigmaYawDeg = 1.0;

/*! Rejects a pose in another frame than \p runway_frame, non-finite values, a degenerate
 *  quaternion and negative variances; sigmas come from the covariance diagonal with floors. */
AdapterVerdict initialPoseToReseed(const geometry_msgs::PoseWithCovarianceStamped& msg,
                                   const std::string& runway_frame, ReseedRequest* request);

}  // namespace beacon_landing
