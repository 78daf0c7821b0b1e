// vision_pose_bridge: republishes the landing estimator's ~pose (runway frame) in an ENU local
// frame for an autopilot's external-vision input (mavros vision_pose, /mavros/vision_pose/pose_cov)
// and publishes the static transform map -> runway it used. See launch/mavros_bridge.launch.
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <cmath>
#include <vector>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/ros/vision_pose_bridge.hpp"

namespace {

constexpr double kWarningPeriodS = 5.0;

struct BridgeOptions {
  double runway_azimuth_deg = 0.0;
  Eigen::Vector3d landing_point_in_map = Eigen::Vector3d::Zero();
  std::string map_frame = "map";
  std::string runway_frame = "runway";
  bool publish_tf = true;
};

/*! Reads and validates the private parameters; false (logged, naming the parameter) when bad. */
bool loadOptions(const ros::NodeHandle& pnh, BridgeOptions* options) {
  if (!pnh.getParam("runway_azimuth_deg", options->runway_azimuth_deg)) {
    ROS_FATAL("parameter %s is required (true heading of the landing direction, degrees)",
              pnh.resolveName("runway_azimuth_deg").c_str());
    return false;
  }
  if (!std::isfinite(options->runway_azimuth_deg) || std::abs(options->runway_azimuth_deg) > 360.0) {
    ROS_FATAL("parameter %s must be finite, within [-360, 360] deg", pnh.resolveName("runway_azimuth_deg").c_str());
    return false;
  }
  std::vector<double> origin;
  if (pnh.getParam("landing_point_in_map", origin)) {
    if (origin.size() != 3 || !std::isfinite(origin[0] + origin[1] + origin[2])) {
      ROS_FATAL("parameter %s must be a list of 3 finite numbers (x east, y north, z up, metres)",
                pnh.resolveName("landing_point_in_map").c_str());
      return false;
    }
    options->landing_point_in_map = Eigen::Vector3d(origin[0], origin[1], origin[2]);
  }
  pnh.getParam("map_frame", options->map_frame);
  pnh.getParam("runway_frame", options->runway_frame);
  pnh.getParam("publish_tf", options->publish_tf);
  if (options->map_frame.empty() || options->map_frame == options->runway_frame) {
    ROS_FATAL("parameter %s must be non-empty and differ from runway_frame", pnh.resolveName("map_frame").c_str());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "vision_pose_bridge");
  ros::NodeHandle nh, pnh("~");
  BridgeOptions options;
  if (!loadOptions(pnh, &options)) return 1;
  const Eigen::Isometry3d map_from_runway =
      beacon_landing::mapFromRunway(beacon_landing::degToRad(options.runway_azimuth_deg), options.landing_point_in_map);

  tf2_ros::StaticTransformBroadcaster static_broadcaster;
  if (options.publish_tf) {
    geometry_msgs::TransformStamped transform = tf2::eigenToTransform(map_from_runway);
    transform.header.stamp = ros::Time::now();
    transform.header.frame_id = options.map_frame;
    transform.child_frame_id = options.runway_frame;
    static_broadcaster.sendTransform(transform);
  }

  ros::Publisher vision_pose = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("vision_pose", 10);
  ros::Subscriber estimate = nh.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
      "pose", 10, [&](const geometry_msgs::PoseWithCovarianceStampedConstPtr& msg) {
        if (msg->header.frame_id != options.runway_frame) {
          ROS_WARN_THROTTLE(kWarningPeriodS, "pose on %s is in frame '%s', expected '%s': not bridged",
                            estimate.getTopic().c_str(), msg->header.frame_id.c_str(), options.runway_frame.c_str());
          return;
        }
        vision_pose.publish(beacon_landing::toMapFrame(*msg, map_from_runway, options.map_frame));
      });
  ROS_INFO("vision_pose_bridge: %s (%s) -> %s (%s), landing direction %.2f deg true (ENU yaw %.2f deg)",
           estimate.getTopic().c_str(), options.runway_frame.c_str(), vision_pose.getTopic().c_str(),
           options.map_frame.c_str(), options.runway_azimuth_deg, 90.0 - options.runway_azimuth_deg);
  ros::spin();
  return 0;
}
