#pragma once
/*! \file ros_messages.hpp
 *  The simulator's events as ROS messages, shared by the bag writer and the live node (this is
 *  the only ROS-dependent part of the simulator; the beacon_landing_sim library stays ROS-free).
 */

#include <geometry_msgs/PoseStamped.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/MagneticField.h>
#include <sensor_msgs/Range.h>
#include <tf2_msgs/TFMessage.h>

#include <opencv2/core.hpp>
#include <vector>

#include "beacon_landing/core/camera_model.hpp"
#include "beacon_landing/sim/sensors.hpp"
#include "beacon_landing/sim/simulation_run.hpp"

namespace beacon_landing {
namespace sim {

/*! mono8 or mono16 image in camera_optical. */
sensor_msgs::Image toImageMessage(const ros::Time& stamp, const cv::Mat& image);
/*! K, D and the distortion model of \p camera; R identity, P = [K | 0]. */
sensor_msgs::CameraInfo toCameraInfoMessage(const ros::Time& stamp, const CameraModel& camera);
sensor_msgs::Imu toImuMessage(const ros::Time& stamp, const ImuReading& reading);
/*! INFRARED range finder in altimeter_link. */
sensor_msgs::Range toRangeMessage(const ros::Time& stamp, const RangeReading& reading);
sensor_msgs::MagneticField toMagneticFieldMessage(const ros::Time& stamp, const MagneticReading& reading);
/*! base_link in the runway frame. */
geometry_msgs::PoseStamped toGroundTruthMessage(const ros::Time& stamp, const TrajectoryState& truth);
/*! base_link -> each sensor frame. */
tf2_msgs::TFMessage toStaticTransformMessage(const ros::Time& stamp, const std::vector<StaticTransform>& transforms);

}  // namespace sim
}  // namespace beacon_landing
