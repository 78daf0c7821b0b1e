#pragma once
/*! \file output_messages.hpp
 *  The estimator's results as ROS messages, and the debug image. Pure functions of core types,
 *  usable by the nodelet and by offline tools alike.
 */

#include <beacon_landing/ApproachGuidance.h>
#include <beacon_landing/BeaconDetections.h>
#include <beacon_landing/EstimatorStatus.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "beacon_landing/core/approach_guidance.hpp"
#include "beacon_landing/core/landing_estimator.hpp"

namespace beacon_landing {

/*! The pose of the base frame in the runway frame. */
Eigen::Isometry3d runwayToBase(const PoseWithCovariance& pose);

/*! \p header: the image's stamp, the runway frame. Full 6x6 covariance. */
geometry_msgs::PoseWithCovarianceStamped toPoseMessage(const FrameResult& result,
                                                       const std_msgs::Header& header);

/*! Pose plus velocity; the twist is in the child (base) frame as nav_msgs/Odometry defines it.
 *  The angular part is the IMU's body rate (pass zero rate and covariance when there is none). */
nav_msgs::Odometry toOdometryMessage(const FrameResult& result, const std_msgs::Header& header,
                                     const std::string& child_frame, const Eigen::Vector3d& body_rate,
                                     const Eigen::Matrix3d& body_rate_covariance);

/*! Latencies of one frame, measured by the node at ~pose publication. */
struct FrameLatency {
  double callback_ms = 0.0;  // image callback entry to publication
  double stamp_ms = 0.0;     // image header.stamp to publication (ros::Time::now() - stamp)
};

/*! Every field of EstimatorStatus. */
EstimatorStatus toStatusMessage(const FrameResult& result, const std_msgs::Header& header, int particle_count,
                                size_t detection_count, const FrameLatency& latency);

/*! The guidance of \p result's position under \p config; \p header as for ~pose. */
ApproachGuidance toGuidanceMessage(const FrameResult& result, const GuidanceConfig& config,
                                   const std_msgs::Header& header);

BeaconDetections toDetectionsMessage(const std::vector<Detection>& detections,
                                     const std_msgs::Header& header);

/*! One pose per particle (position and yaw; roll and pitch are the IMU's, not shown). */
geometry_msgs::PoseArray toParticlesMessage(const std::vector<Eigen::Vector3d>& positions,
                                            const std::vector<double>& yaws, const std_msgs::Header& header);

/*! The beacons as spheres and the landing point with the landing direction, in \p runway_frame. */
visualization_msgs::MarkerArray runwayMarkers(const RunwayModel& runway, const std::string& runway_frame);

/*! Draws the detections (green circles) and the beacons projected from the estimated pose (red
 *  crosses) and the state onto a BGR copy of the frame. */
void drawDebugOverlay(const LandingEstimator& estimator, const FrameResult& result, cv::Mat* bgr);

}  // namespace beacon_landing
