#include "beacon_landing/ros/output_messages.hpp"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {

namespace {

template <typename Matrix, size_t N>
void copyRowMajor(const Matrix& matrix, boost::array<double, N>* out) {
  Eigen::Map<Eigen::Matrix<double, Matrix::RowsAtCompileTime, Matrix::ColsAtCompileTime, Eigen::RowMajor>>(
      out->data()) = matrix;
}

geometry_msgs::Vector3 toVector3(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 msg;
  msg.x = v.x();
  msg.y = v.y();
  msg.z = v.z();
  return msg;
}

geometry_msgs::Pose toPose(const PoseWithCovariance& pose) { return tf2::toMsg(runwayToBase(pose)); }

}  // namespace

Eigen::Isometry3d runwayToBase(const PoseWithCovariance& pose) {
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = pose.orientation.normalized().toRotationMatrix();
  transform.translation() = pose.position;
  return transform;
}

geometry_msgs::PoseWithCovarianceStamped toPoseMessage(const FrameResult& result,
                                                       const std_msgs::Header& header) {
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header = header;
  msg.pose.pose = toPose(result.pose);
  copyRowMajor(result.pose.covariance, &msg.pose.covariance);
  return msg;
}

nav_msgs::Odometry toOdometryMessage(const FrameResult& result, const std_msgs::Header& header,
                                     const std::string& child_frame, const Eigen::Vector3d& body_rate,
                                     const Eigen::Matrix3d& body_rate_covariance) {
  nav_msgs::Odometry msg;
  msg.header = header;
  msg.child_frame_id = child_frame;
  msg.pose.pose = toPose(result.pose);
  copyRowMajor(result.pose.covariance, &msg.pose.covariance);

  const Eigen::Matrix3d base_to_runway = result.pose.orientation.normalized().toRotationMatrix().transpose();
  const Eigen::Vector3d velocity_base = base_to_runway * result.velocity_runway;
  msg.twist.twist.linear = toVector3(velocity_base);
  msg.twist.twist.angular = toVector3(body_rate);
  Eigen::Matrix<double, 6, 6> twist_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  twist_covariance.topLeftCorner<3, 3>() =
      base_to_runway * result.velocity_covariance * base_to_runway.transpose();
  twist_covariance.bottomRightCorner<3, 3>() = body_rate_covariance;
  copyRowMajor(twist_covariance, &msg.twist.covariance);
  return msg;
}

EstimatorStatus toStatusMessage(const FrameResult& result, const std_msgs::Header& header, int particle_count,
                                size_t detection_count, const FrameLatency& latency) {
  EstimatorStatus msg;
  msg.header = header;
  msg.state = static_cast<uint8_t>(result.state);
  msg.state_name = toString(result.state);
  msg.effective_sample_size = static_cast<float>(result.effective_sample_size);
  msg.particle_count = static_cast<uint32_t>(particle_count);
  msg.detections = static_cast<uint32_t>(detection_count);
  msg.visible_beacons = static_cast<uint32_t>(result.visible_beacons);
  msg.matched_beacons = static_cast<uint32_t>(result.matched_beacons);
  msg.mean_match_distance_px = static_cast<float>(result.mean_match_distance_px);
  msg.refinement_outliers = static_cast<uint32_t>(result.refinement_outliers);
  msg.processing_time_ms = static_cast<float>(result.processing_time_ms);
  msg.latency_ms = static_cast<float>(latency.callback_ms);
  msg.stamp_latency_ms = static_cast<float>(latency.stamp_ms);
  msg.distance_to_landing_point_m = static_cast<float>(result.distance_to_landing_point_m);
  msg.position_sigma_m = static_cast<float>(std::sqrt(result.pose.covariance.topLeftCorner<3, 3>().trace()));
  msg.yaw_sigma_deg = static_cast<float>(radToDeg(std::sqrt(result.pose.covariance(5, 5))));

  const IntegrityResult& integrity = result.integrity;
  msg.integrity_ok = integrity.integrity_ok;
  msg.integrity_verdict = static_cast<uint8_t>(integrity.verdict);
  msg.integrity_verdict_name = toString(integrity.verdict);
  msg.matched_fraction = static_cast<float>(integrity.matched_fraction);
  msg.residual_chi_square = static_cast<float>(integrity.chi_square);
  msg.residual_degrees_of_freedom = static_cast<uint32_t>(integrity.degrees_of_freedom);
  msg.residual_chi_square_threshold = static_cast<float>(integrity.chi_square_threshold);
  msg.rms_residual_px = static_cast<float>(integrity.rms_residual_px);
  msg.horizontal_protection_level_m = static_cast<float>(integrity.horizontal_protection_level_m);
  msg.vertical_protection_level_m = static_cast<float>(integrity.vertical_protection_level_m);
  msg.alias_probability = static_cast<float>(result.alias_probability);
  return msg;
}

ApproachGuidance toGuidanceMessage(const FrameResult& result, const GuidanceConfig& config,
                                   const std_msgs::Header& header) {
  const GuidanceResult g =
      computeApproachGuidance(config, result.pose.position, result.pose.covariance.topLeftCorner<3, 3>());
  ApproachGuidance msg;
  msg.header = header;
  msg.state = static_cast<uint8_t>(result.state);
  msg.integrity_ok = result.integrity.integrity_ok;
  msg.along_track_distance_m = g.along_track_distance_m;
  msg.along_track_sigma_m = g.along_track_sigma_m;
  msg.lateral_deviation_m = g.lateral_deviation_m;
  msg.lateral_sigma_m = g.lateral_sigma_m;
  msg.glide_path_height_m = g.glide_path_height_m;
  msg.height_above_glide_path_m = g.height_above_glide_path_m;
  msg.height_above_glide_path_sigma_m = g.height_above_glide_path_sigma_m;
  msg.angular_valid = g.angular_valid;
  msg.glide_slope_deviation_deg = g.glide_slope_deviation_deg;
  msg.glide_slope_deviation_sigma_deg = g.glide_slope_deviation_sigma_deg;
  msg.localizer_deviation_deg = g.localizer_deviation_deg;
  msg.localizer_deviation_sigma_deg = g.localizer_deviation_sigma_deg;
  msg.glide_slope_deg = config.glide_slope_deg;
  return msg;
}

BeaconDetections toDetectionsMessage(const std::vector<Detection>& detections,
                                     const std_msgs::Header& header) {
  BeaconDetections msg;
  msg.header = header;
  msg.detections.reserve(detections.size());
  for (const Detection& detection : detections) {
    BeaconDetection out;
    out.u = static_cast<float>(detection.u);
    out.v = static_cast<float>(detection.v);
    out.peak = detection.peak;
    out.contrast = detection.contrast;
    msg.detections.push_back(out);
  }
  return msg;
}

geometry_msgs::PoseArray toParticlesMessage(const std::vector<Eigen::Vector3d>& positions,
                                            const std::vector<double>& yaws, const std_msgs::Header& header) {
  geometry_msgs::PoseArray msg;
  msg.header = header;
  const size_t count = std::min(positions.size(), yaws.size());
  msg.poses.resize(count);
  for (size_t i = 0; i < count; ++i) {
    msg.poses[i].position = tf2::toMsg(positions[i]);
    msg.poses[i].orientation =
        tf2::toMsg(Eigen::Quaterniond(Eigen::AngleAxisd(yaws[i], Eigen::Vector3d::UnitZ())));
  }
  return msg;
}

visualization_msgs::MarkerArray runwayMarkers(const RunwayModel& runway, const std::string& runway_frame) {
  visualization_msgs::Marker beacons;
  beacons.header.frame_id = runway_frame;
  beacons.ns = "beacons";
  beacons.type = visualization_msgs::Marker::SPHERE_LIST;
  beacons.action = visualization_msgs::Marker::ADD;
  beacons.pose.orientation.w = 1.0;
  beacons.scale.x = beacons.scale.y = beacons.scale.z = 3.0;
  beacons.color.r = 1.0f;
  beacons.color.g = 0.8f;
  beacons.color.a = 1.0f;
  for (const Eigen::Vector2d& beacon : runway.beacons) {
    geometry_msgs::Point point;
    point.x = beacon.x();
    point.y = beacon.y();
    beacons.points.push_back(point);
  }

  visualization_msgs::Marker landing = beacons;
  landing.ns = "landing_point";
  landing.type = visualization_msgs::Marker::ARROW;
  landing.points.clear();
  landing.points.resize(2);
  landing.points[1].x = 50.0;  // along the landing direction
  landing.scale.x = 2.0;       // shaft diameter
  landing.scale.y = 5.0;       // head diameter
  landing.scale.z = 10.0;      // head length
  landing.color.r = 0.2f;
  landing.color.g = 0.6f;
  landing.color.b = 1.0f;

  visualization_msgs::MarkerArray markers;
  markers.markers = {beacons, landing};
  return markers;
}

void drawDebugOverlay(const LandingEstimator& estimator, const FrameResult& result, cv::Mat* bgr) {
  const cv::Scalar green(0, 255, 0), red(0, 0, 255), white(255, 255, 255);
  for (const Detection& detection : estimator.lastDetections()) {
    cv::circle(*bgr, cv::Point2d(detection.u, detection.v), 6, green, 1, cv::LINE_AA);
  }
  const Eigen::Isometry3d camera_to_runway = (runwayToBase(result.pose) * estimator.baseToCamera()).inverse();
  const CameraModel& camera = estimator.camera();
  for (const Eigen::Vector2d& beacon : estimator.config().runway.beacons) {
    const Eigen::Vector3d in_camera = camera_to_runway * Eigen::Vector3d(beacon.x(), beacon.y(), 0.0);
    if (in_camera.z() <= 0.0) continue;  // behind the camera
    const Eigen::Vector2d pixel = camera.projectToPixel(in_camera);
    if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= bgr->cols || pixel.y() >= bgr->rows) continue;
    cv::drawMarker(*bgr, cv::Point2d(pixel.x(), pixel.y()), red, cv::MARKER_CROSS, 12, 1, cv::LINE_AA);
  }
  const std::string text = std::string(toString(result.state)) + "  matched " +
                           std::to_string(result.matched_beacons) + "/" +
                           std::to_string(result.visible_beacons);
  cv::putText(*bgr, text, cv::Point(10, 24), cv::FONT_HERSHEY_SIMPLEX, 0.7, white, 1, cv::LINE_AA);
}

}  // namespace beacon_landing
