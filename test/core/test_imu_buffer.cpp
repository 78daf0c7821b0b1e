// ImuBuffer: the attitude at an image's stamp, and the accelerometer's mean over a frame interval.
#include <gtest/gtest.h>

#include "beacon_landing/core/imu_buffer.hpp"

namespace beacon_landing {
namespace {

ImuSample sampleAt(double stamp, double force_x, bool has_force = true) {
  ImuSample s;
  s.stamp = stamp;
  s.has_specific_force = has_force;
  s.specific_force_base = Eigen::Vector3d(force_x, 0.0, 9.8);
  return s;
}

TEST(ImuBuffer, AveragesTheSpecificForceOfTheSamplesInTheInterval) {
  ImuBuffer buffer(8);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(buffer.add(sampleAt(0.01 * k, k)));  // the ring wraps
  Eigen::Vector3d mean;
  // (0.145, 0.19]: the samples at 0.15 .. 0.19, forces 15 .. 19.
  ASSERT_TRUE(buffer.meanSpecificForce(0.145, 0.19, &mean));
  EXPECT_NEAR(mean.x(), 17.0, 1e-12);
  EXPECT_NEAR(mean.z(), 9.8, 1e-12);
  EXPECT_FALSE(buffer.meanSpecificForce(0.191, 0.2, &mean)) << "no sample in the interval";
}

TEST(ImuBuffer, HasNoMeanWhenASampleLacksTheSpecificForce) {
  ImuBuffer buffer;
  buffer.add(sampleAt(0.01, 1.0));
  buffer.add(sampleAt(0.02, 1.0, false));  // e.g. sensor_msgs linear_acceleration_covariance[0] == -1
  Eigen::Vector3d mean;
  EXPECT_FALSE(buffer.meanSpecificForce(0.0, 0.02, &mean));
  EXPECT_TRUE(buffer.meanSpecificForce(0.0, 0.015, &mean));
}

}  // namespace
}  // namespace beacon_landing
