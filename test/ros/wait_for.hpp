#pragma once
/*! \file wait_for.hpp
 *  For the rostest programs: spin the callbacks until a condition holds or time runs out.
 */
#include <ros/ros.h>

#include <cstdlib>
#include <cstring>

namespace beacon_landing {
namespace test {

/*! Spins until \p done or \p timeout_s (wall time) passes; returns done(). */
template <typename Predicate>
bool waitFor(Predicate done, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!done() && ros::ok() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

/*! True when scripts/run_sanitizers.sh runs the test: the node is then 10 to 30 times slower
 *  and, as designed, skips the frames it cannot keep up with (the newest frame wins), so checks
 *  that every frame is processed do not apply there. */
inline bool runUnderSanitizers() {
  const char* flag = std::getenv("BEACON_LANDING_SANITIZED");
  return flag != nullptr && std::strcmp(flag, "1") == 0;
}

}  // namespace test
}  // namespace beacon_landing
