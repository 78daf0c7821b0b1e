#pragma once
/*! \file core_samples.hpp
 *  The simulator's readings as the estimator core's samples, converted the way
 *  ros/message_adapters.cpp converts the messages (same frames, same validity rules), for code
 *  that drives the core straight from a SimulationRun (closed loops, benchmarks).
 */

#include <Eigen/Geometry>

#include "beacon_landing/core/sensor_samples.hpp"
#include "beacon_landing/sim/sensors.hpp"

namespace beacon_landing {
namespace sim {

ImuSample toImuSample(double stamp, const ImuReading& reading, const Eigen::Quaterniond& base_from_imu);

/*! False for a reading that carries no measurement (REP 117: +-inf, out of range). */
bool toRangeSample(double stamp, const RangeReading& reading, const Eigen::Isometry3d& base_from_altimeter,
                   RangeSample* sample);

MagneticSample toMagneticSample(double stamp, const MagneticReading& reading,
                                const Eigen::Quaterniond& base_from_magnetometer);

}  // namespace sim
}  // namespace beacon_landing
