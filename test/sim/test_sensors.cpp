#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/sim/mounts.hpp"
#include "beacon_landing/sim/sensors.hpp"

namespace beacon_landing {
namespace sim {
namespace {

TrajectoryState levelState(double height, double yaw) {
  TrajectoryState s;
  s.t = 0.0;
  s.position = Eigen::Vector3d(-300.0, 2.0, height);
  s.orientation = Eigen::Quaterniond(rotationFromYawPitchRoll(yaw, degToRad(-2.0), degToRad(5.0)));
  return s;
}

TEST(ImuSimulator, YawCarriesTheConfiguredBiasInEnu) {
  ImuConfig config;
  config.yaw_bias_deg = 4.0;
  config.yaw_drift_deg_per_min = 0.0;
  config.roll_pitch_error_deg = 0.0;
  config.orientation_noise_deg = 0.0;
  SiteConfig site;
  site.runway_azimuth_deg = 107.0;
  ImuSimulator imu(config, site, 1);
  const TrajectoryState state = levelState(50.0, degToRad(3.0));
  const ImuReading reading = imu.read(state);
  const Eigen::Matrix3d enu_from_base =
      reading.orientation_enu.toRotationMatrix() * baseFromMount(config.mount).linear().transpose();
  const YawPitchRoll measured = yawPitchRollFromRotation(enu_from_base);
  // ENU yaw of the body = runway axis yaw (pi/2 - azimuth) + yaw in the runway frame + bias.
  const double true_enu_yaw = kPi / 2.0 - degToRad(107.0) + degToRad(3.0);
  EXPECT_NEAR(wrapAngle(measured.yaw - true_enu_yaw), degToRad(4.0), 1e-9);
  EXPECT_NEAR(measured.pitch, degToRad(-2.0), 1e-9);
  EXPECT_NEAR(measured.roll, degToRad(5.0), 1e-9);
}

TEST(ImuSimulator, YawDriftsAndTiltErrorsStaySmall) {
  ImuConfig config;
  config.yaw_bias_deg = 0.0;
  config.yaw_drift_deg_per_min = 2.0;
  config.orientation_noise_deg = 0.0;
  ImuSimulator imu(config, SiteConfig(), 4);
  TrajectoryState state = levelState(50.0, 0.0);
  const Eigen::Matrix3d base_from_imu = baseFromMount(config.mount).linear();
  const YawPitchRoll at_start = yawPitchRollFromRotation(imu.read(state).orientation_enu.toRotationMatrix() * base_from_imu.transpose());
  state.t = 30.0;
  const YawPitchRoll later = yawPitchRollFromRotation(imu.read(state).orientation_enu.toRotationMatrix() * base_from_imu.transpose());
  EXPECT_NEAR(wrapAngle(later.yaw - at_start.yaw), degToRad(1.0), 1e-6);
  EXPECT_LT(std::abs(at_start.pitch - degToRad(-2.0)), degToRad(1.5));
  EXPECT_LT(std::abs(at_start.roll - degToRad(5.0)), degToRad(1.5));
}

TEST(ImuSimulator, AccelerometerMeasuresSpecificForceInItsFrame) {
  ImuConfig config;
  config.accel_noise_mps2 = 0.0;
  config.accel_bias_mps2 = 0.0;
  ImuSimulator imu(config, SiteConfig(), 1);
  TrajectoryState state;  // level, at rest, facing along the runway
  const ImuReading reading = imu.read(state);
  const Eigen::Vector3d expected = baseFromMount(config.mount).linear().transpose() * Eigen::Vector3d(0, 0, 9.81);
  EXPECT_LT((reading.linear_acceleration - expected).norm(), 1e-9);
}

// The bias is constant within a run, differs between seeds, and is of the configured size.
TEST(ImuSimulator, AccelerometerBiasIsConstantPerSeed) {
  ImuConfig config;
  config.accel_noise_mps2 = 0.0;
  config.accel_bias_mps2 = 0.1;
  TrajectoryState state;
  const Eigen::Vector3d unbiased = baseFromMount(config.mount).linear().transpose() * Eigen::Vector3d(0, 0, 9.81);
  std::vector<Eigen::Vector3d> biases;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    ImuSimulator imu(config, SiteConfig(), seed);
    const Eigen::Vector3d first = imu.read(state).linear_acceleration - unbiased;
    state.t += 10.0;
    EXPECT_LT((imu.read(state).linear_acceleration - unbiased - first).norm(), 1e-9);
    EXPECT_LT(first.norm(), 0.6);
    biases.push_back(first);
  }
  EXPECT_GT((biases[0] - biases[1]).norm(), 1e-3);
  double sum_sq = 0.0;
  for (const Eigen::Vector3d& b : biases) sum_sq += b.squaredNorm();
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * biases.size())), 0.1, 0.05);
}

TEST(AltimeterSimulator, RangesDownAndReportsInfinityBeyondMaxRange) {
  AltimeterConfig config;
  config.noise_m = 0.0;
  config.outlier_fraction = 0.0;
  config.max_range_m = 40.0;
  AltimeterSimulator altimeter(config, 1);
  TrajectoryState state;
  state.position = Eigen::Vector3d(-100.0, 0.0, 10.0);
  // The sensor hangs 0.2 m below base_link, pointing straight down.
  EXPECT_NEAR(altimeter.read(state).range, 9.8, 1e-9);
  state.orientation = Eigen::Quaterniond(rotationFromYawPitchRoll(0.3, 0.0, degToRad(20.0)));
  const double slant = altimeter.read(state).range;
  EXPECT_GT(slant, 9.8 / std::cos(degToRad(20.0)) - 0.1);
  state.position.z() = 100.0;
  const RangeReading far = altimeter.read(state);
  EXPECT_TRUE(std::isinf(far.range) && far.range > 0.0);
  EXPECT_DOUBLE_EQ(far.max_range, 40.0);
}

TEST(AltimeterSimulator, OutliersAppearAtTheConfiguredRate) {
  AltimeterConfig config;
  config.noise_m = 0.0;
  config.outlier_fraction = 0.2;
  AltimeterSimulator altimeter(config, 9);
  TrajectoryState state;
  state.position = Eigen::Vector3d(0.0, 0.0, 20.2);
  int outliers = 0;
  constexpr int kReadings = 5000;
  for (int i = 0; i < kReadings; ++i) outliers += std::abs(altimeter.read(state).range - 20.0) > 1e-6;
  EXPECT_NEAR(outliers / double(kReadings), 0.2, 0.03);
}

TEST(MagnetometerSimulator, FieldHasTheSiteInclinationAndDeclination) {
  MagnetometerConfig config;
  config.noise_t = 0.0;
  config.hard_iron_t = Eigen::Vector3d::Zero();
  SiteConfig site;
  site.magnetic_inclination_deg = 67.0;
  site.magnetic_declination_deg = 8.0;
  MagnetometerSimulator magnetometer(config, site, 1);
  const TrajectoryState state = levelState(30.0, degToRad(-10.0));
  const MagneticReading reading = magnetometer.read(state);
  const Eigen::Matrix3d enu_from_mag =
      enuFromRunway(site) * state.orientation.toRotationMatrix() * baseFromMount(config.mount).linear();
  const Eigen::Vector3d field_enu = enu_from_mag * reading.field_t;
  EXPECT_NEAR(field_enu.norm(), site.magnetic_field_t, 1e-12);
  EXPECT_NEAR(radToDeg(std::atan2(-field_enu.z(), field_enu.head<2>().norm())), 67.0, 1e-6);
  // Declination: east of true north, i.e. clockwise from the ENU y axis.
  EXPECT_NEAR(radToDeg(std::atan2(field_enu.x(), field_enu.y())), 8.0, 1e-6);
  // The mount is not the identity, so the raw reading differs from the ENU field.
  EXPECT_GT((reading.field_t - field_enu).norm(), 1e-6);
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
