// landing_estimator_node: the same estimator class as the nodelet, in a process of its own.
// Unlike a nodelet it can report bad parameters through its exit status.
#include <ros/ros.h>

#include "beacon_landing/ros/landing_estimator_ros.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "landing_estimator");
  beacon_landing::LandingEstimatorRos estimator(ros::NodeHandle(), ros::NodeHandle("~"),
                                                ros::this_node::getName());
  if (!estimator.start()) return 1;
  ros::spin();
  return 0;
}
