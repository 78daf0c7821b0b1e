#include "beacon_landing/sim/trajectory.hpp"

#include <algorithm>
#include <stdexcept>

#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace sim {

namespace {

/*! Rotation vector of the body-frame rotation taking \p from to \p to. */
Eigen::Vector3d bodyRotationVector(const Eigen::Quaterniond& from, const Eigen::Quaterniond& to) {
  const Eigen::AngleAxisd delta(from.conjugate() * to);
  const double angle = delta.angle() > kPi ? delta.angle() - 2.0 * kPi : delta.angle();
  return delta.axis() * angle;
}

}  // namespace

Trajectory::Trajectory(std::vector<TrajectoryKnot> knots, double touchdown_time)
    : knots_(std::move(knots)), touchdown_time_(touchdown_time) {
  const size_t n = knots_.size();
  if (n < 2) throw std::invalid_argument("a trajectory needs at least two knots");
  for (size_t i = 1; i < n; ++i) {
    if (!(knots_[i].t > knots_[i - 1].t)) throw std::invalid_argument("trajectory knot times must increase");
    // Keep the quaternions in one hemisphere so that slerp takes the short way.
    if (knots_[i].orientation.dot(knots_[i - 1].orientation) < 0.0) {
      knots_[i].orientation.coeffs() *= -1.0;
    }
  }
  std::vector<Eigen::Vector3d> segment_velocity(n - 1), segment_rate(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = knots_[i + 1].t - knots_[i].t;
    segment_velocity[i] = (knots_[i + 1].position - knots_[i].position) / h;
    segment_rate[i] = bodyRotationVector(knots_[i].orientation, knots_[i + 1].orientation) / h;
  }
  velocities_.resize(n);
  body_rates_.resize(n);
  velocities_.front() = segment_velocity.front();
  velocities_.back() = segment_velocity.back();
  body_rates_.front() = segment_rate.front();
  body_rates_.back() = segment_rate.back();
  for (size_t i = 1; i + 1 < n; ++i) {
    // Three-point derivative for uneven spacing: exact for quadratics.
    const double h0 = knots_[i].t - knots_[i - 1].t;
    const double h1 = knots_[i + 1].t - knots_[i].t;
    velocities_[i] = (segment_velocity[i - 1] * h1 + segment_velocity[i] * h0) / (h0 + h1);
    body_rates_[i] = (segment_rate[i - 1] * h1 + segment_rate[i] * h0) / (h0 + h1);
  }
}

TrajectoryState Trajectory::at(double t) const {
  t = std::min(std::max(t, startTime()), endTime());
  const auto upper = std::upper_bound(knots_.begin(), knots_.end(), t,
                                      [](double value, const TrajectoryKnot& k) { return value < k.t; });
  const size_t i = std::min<size_t>(std::max<ptrdiff_t>(upper - knots_.begin(), 1), knots_.size() - 1) - 1;
  const TrajectoryKnot& a = knots_[i];
  const TrajectoryKnot& b = knots_[i + 1];
  const double h = b.t - a.t;
  const double s = (t - a.t) / h;
  const double s2 = s * s, s3 = s2 * s;
  const Eigen::Vector3d& va = velocities_[i];
  const Eigen::Vector3d& vb = velocities_[i + 1];

  TrajectoryState state;
  state.t = t;
  state.position = (2 * s3 - 3 * s2 + 1) * a.position + (s3 - 2 * s2 + s) * h * va +
                   (-2 * s3 + 3 * s2) * b.position + (s3 - s2) * h * vb;
  state.velocity = ((6 * s2 - 6 * s) * a.position + (3 * s2 - 4 * s + 1) * h * va +
                    (-6 * s2 + 6 * s) * b.position + (3 * s2 - 2 * s) * h * vb) / h;
  state.acceleration = ((12 * s - 6) * a.position + (6 * s - 4) * h * va +
                        (-12 * s + 6) * b.position + (6 * s - 2) * h * vb) / (h * h);
  state.orientation = a.orientation.slerp(s, b.orientation).normalized();
  state.angular_velocity_base = (1.0 - s) * body_rates_[i] + s * body_rates_[i + 1];
  return state;
}

}  // namespace sim
}  // namespace beacon_landing
