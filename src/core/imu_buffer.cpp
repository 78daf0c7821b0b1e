#include "beacon_landing/core/imu_buffer.hpp"

#include <algorithm>
#include <cmath>

namespace beacon_landing {

bool ImuBuffer::add(const ImuSample& sample) {
  if (count_ > 0 && !(sample.stamp > newestStamp())) return false;
  if (count_ < ring_.size()) {
    ring_[(head_ + count_) % ring_.size()] = sample;
    ++count_;
  } else {
    ring_[head_] = sample;
    head_ = (head_ + 1) % ring_.size();
  }
  return true;
}

double ImuBuffer::newestStamp() const { return count_ > 0 ? at(count_ - 1).stamp : -1.0; }

bool ImuBuffer::attitudeAt(double stamp, double max_extrapolation_s, ImuSample* out) const {
  if (count_ == 0 || stamp < at(0).stamp) return false;
  const ImuSample& newest = at(count_ - 1);
  if (stamp >= newest.stamp) {
    const double dt = stamp - newest.stamp;
    if (dt > max_extrapolation_s) return false;
    *out = newest;
    out->stamp = stamp;
    const Eigen::Vector3d rotation = newest.angular_velocity_base * dt;
    const double angle = rotation.norm();
    if (angle > 0.0) {
      out->orientation_enu_base =
          (newest.orientation_enu_base * Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation / angle)))
              .normalized();
    }
    return true;
  }
  // Binary search for the first sample newer than the stamp.
  size_t lo = 0, hi = count_ - 1;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (at(mid).stamp > stamp) hi = mid; else lo = mid + 1;
  }
  const ImuSample& after = at(lo);
  const ImuSample& before = at(lo - 1);
  const double s = (stamp - before.stamp) / (after.stamp - before.stamp);
  out->stamp = stamp;
  out->orientation_enu_base = before.orientation_enu_base.slerp(s, after.orientation_enu_base);
  out->angular_velocity_base = (1.0 - s) * before.angular_velocity_base + s * after.angular_velocity_base;
  out->roll_pitch_variance = std::max(before.roll_pitch_variance, after.roll_pitch_variance);
  return true;
}

bool ImuBuffer::meanSpecificForce(double from, double to, Eigen::Vector3d* mean_base) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t i = count_; i-- > 0;) {  // newest first: the interval is at the end of the ring
    const ImuSample& s = at(i);
    if (s.stamp <= from) break;
    if (s.stamp > to) continue;
    if (!s.has_specific_force) return false;
    sum += s.specific_force_base;
    ++n;
  }
  if (n == 0) return false;
  *mean_base = sum / n;
  return true;
}

}  // namespace beacon_landing
