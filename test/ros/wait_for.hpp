#pragma once
// Shared by the rostest nodes: spin until a condition holds.
#include <ros/ros.h>

namespace beacon_landing {
namespace test {

/*! Spins until \p done or \p timeout_s passes; returns done(). */
template <typename Predicate>
bool waitFor(Predicate done, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!done() && ros::ok() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

}  // namespace test
}  // namespace beacon_landing
