#pragma once
/*! \file trajectory.hpp
 *  A flown trajectory of base_link in the runway frame (x along the landing direction, origin at
 *  the landing point, z up; body FLU, attitude Z-Y-X as in core/geometry.hpp), queried at any
 *  time. Knots are interpolated C1: cubic Hermite for position (knot velocities from finite
 *  differences) and slerp for attitude, so the IMU sees consistent rates and accelerations.
 */

#include <Eigen/Geometry>
#include <vector>

namespace beacon_landing {
namespace sim {

/*! Gravity's magnitude in the simulated world, m/s^2 (the IMU's specific force, the turns' bank). */
constexpr double kGravity = 9.81;

/*! One sampled pose of base_link in the runway frame. */
struct TrajectoryKnot {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // runway <- base
};

/*! The full kinematic state at one instant. */
struct TrajectoryState {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // base_link origin, runway frame
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // runway frame
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // runway frame, gravity excluded
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // runway <- base
  Eigen::Vector3d angular_velocity_base = Eigen::Vector3d::Zero();  // body rates, rad/s
};

class Trajectory {
 public:
  Trajectory() = default;
  /*! \p knots must have strictly increasing times (at least two); \p touchdown_time is when the
   *  wheels first touch the runway. */
  Trajectory(std::vector<TrajectoryKnot> knots, double touchdown_time);

  /*! The state at \p t, clamped to [startTime(), endTime()]. */
  TrajectoryState at(double t) const;

  double startTime() const { return knots_.front().t; }
  double endTime() const { return knots_.back().t; }
  double touchdownTime() const { return touchdown_time_; }
  const std::vector<TrajectoryKnot>& knots() const { return knots_; }

 private:
  std::vector<TrajectoryKnot> knots_;
  std::vector<Eigen::Vector3d> velocities_;     // at the knots
  std::vector<Eigen::Vector3d> body_rates_;     // at the knots, mean of the adjacent segments
  double touchdown_time_ = 0.0;
};

}  // namespace sim
}  // namespace beacon_landing
