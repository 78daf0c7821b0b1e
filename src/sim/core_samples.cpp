#include "beacon_landing/sim/core_samples.hpp"

#include <cmath>

namespace beacon_landing {
namespace sim {

ImuSample toImuSample(double stamp, const ImuReading& reading, const Eigen::Quaterniond& base_from_imu) {
  ImuSample sample;
  sample.stamp = stamp;
  sample.orientation_enu_base = (reading.orientation_enu * base_from_imu.inverse()).normalized();
  sample.angular_velocity_base = base_from_imu * reading.angular_velocity;
  sample.has_specific_force = true;
  sample.specific_force_base = base_from_imu * reading.linear_acceleration;
  if (reading.orientation_variance.x() > 0.0 || reading.orientation_variance.y() > 0.0) {
    sample.roll_pitch_variance = 0.5 * (reading.orientation_variance.x() + reading.orientation_variance.y());
  }
  return sample;
}

bool toRangeSample(double stamp, const RangeReading& reading, const Eigen::Isometry3d& base_from_altimeter,
                   RangeSample* sample) {
  if (!std::isfinite(reading.range) || reading.range < reading.min_range || reading.range > reading.max_range) {
    return false;
  }
  sample->stamp = stamp;
  sample->range = static_cast<float>(reading.range);  // the message carries a float
  sample->base_to_sensor = base_from_altimeter;
  return true;
}

MagneticSample toMagneticSample(double stamp, const MagneticReading& reading,
                                const Eigen::Quaterniond& base_from_magnetometer) {
  MagneticSample sample;
  sample.stamp = stamp;
  sample.field_base = base_from_magnetometer * reading.field_t;
  return sample;
}

}  // namespace sim
}  // namespace beacon_landing
