#include "beacon_landing/sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beacon_landing/sim/mounts.hpp"

namespace beacon_landing {
namespace sim {

namespace {

Eigen::Vector3d gaussianVector(FastRandom* random, double sigma) {
  return sigma * Eigen::Vector3d(random->gaussian(), random->gaussian(), random->gaussian());
}

Eigen::Matrix3d smallRotation(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}

}  // namespace

ImuSimulator::ImuSimulator(const ImuConfig& config, const SiteConfig& site, std::uint64_t seed)
    : config_(config),
      enu_from_runway_(enuFromRunway(site)),
      base_from_imu_(baseFromMount(config.mount)),
      random_(seed * 0x9E3779B97F4A7C15ull + 101) {
  const double tilt_sigma = degToRad(config_.roll_pitch_error_deg);
  tilt_error_rad_ = Eigen::Vector3d(tilt_sigma * random_.gaussian(), tilt_sigma * random_.gaussian(), 0.0);
  gyro_bias_ = gaussianVector(&random_, config_.gyro_bias_radps);
  // A generator of its own: the other readings' draws stay those of the same seed before.
  FastRandom bias_random(seed * 0x9E3779B97F4A7C15ull + 202);
  accel_bias_ = gaussianVector(&bias_random, config_.accel_bias_mps2);
}

ImuReading ImuSimulator::read(const TrajectoryState& state) {
  const Eigen::Matrix3d runway_from_imu = state.orientation.toRotationMatrix() * base_from_imu_.linear();
  const double yaw_error = degToRad(config_.yaw_bias_deg + config_.yaw_drift_deg_per_min * state.t / 60.0);
  const Eigen::Matrix3d enu_from_imu =
      Eigen::AngleAxisd(yaw_error, Eigen::Vector3d::UnitZ()).toRotationMatrix() * enu_from_runway_ *
      runway_from_imu * smallRotation(tilt_error_rad_ + gaussianVector(&random_, degToRad(config_.orientation_noise_deg)));

  ImuReading reading;
  reading.orientation_enu = Eigen::Quaterniond(enu_from_imu).normalized();
  reading.angular_velocity = base_from_imu_.linear().transpose() * state.angular_velocity_base + gyro_bias_ +
                             gaussianVector(&random_, config_.gyro_noise_radps);
  const Eigen::Vector3d specific_force_runway = state.acceleration + Eigen::Vector3d(0.0, 0.0, kGravity);
  reading.linear_acceleration = runway_from_imu.transpose() * specific_force_runway + accel_bias_ +
                                gaussianVector(&random_, config_.accel_noise_mps2);
  const double tilt_variance = std::pow(degToRad(config_.roll_pitch_error_deg), 2) +
                               std::pow(degToRad(config_.orientation_noise_deg), 2);
  // The reported heading uncertainty covers the bias, as an honest AHRS would.
  const double yaw_sigma = degToRad(std::max(std::abs(config_.yaw_bias_deg), 1.0)) * 1.5;
  reading.orientation_variance = Eigen::Vector3d(tilt_variance, tilt_variance, yaw_sigma * yaw_sigma);
  reading.angular_velocity_variance =
      std::pow(config_.gyro_noise_radps, 2) + std::pow(config_.gyro_bias_radps, 2);
  reading.linear_acceleration_variance = std::pow(config_.accel_noise_mps2, 2) + std::pow(config_.accel_bias_mps2, 2);
  return reading;
}

AltimeterSimulator::AltimeterSimulator(const AltimeterConfig& config, std::uint64_t seed)
    : config_(config), base_from_altimeter_(baseFromMount(config.mount)), random_(seed * 0xD1B54A32D192ED03ull + 7) {}

RangeReading AltimeterSimulator::read(const TrajectoryState& state) {
  RangeReading reading;
  reading.min_range = config_.min_range_m;
  reading.max_range = config_.max_range_m;
  reading.field_of_view = degToRad(config_.field_of_view_deg);

  const Eigen::Matrix3d runway_from_base = state.orientation.toRotationMatrix();
  const Eigen::Vector3d origin = state.position + runway_from_base * base_from_altimeter_.translation();
  const Eigen::Vector3d axis = runway_from_base * base_from_altimeter_.linear().col(0);
  double range = axis.z() < -1e-6 ? -origin.z() / axis.z() : std::numeric_limits<double>::infinity();
  const double outlier_draw = random_.uniform();
  const double outlier_range = config_.min_range_m + random_.uniform() * (config_.max_range_m - config_.min_range_m);
  const double noise = config_.noise_m * random_.gaussian();
  if (outlier_draw < config_.outlier_fraction) {
    range = outlier_range;
  } else if (std::isfinite(range)) {
    range += noise;
  }
  if (range > config_.max_range_m) range = std::numeric_limits<double>::infinity();
  if (range < config_.min_range_m) range = -std::numeric_limits<double>::infinity();
  reading.range = range;
  return reading;
}

MagnetometerSimulator::MagnetometerSimulator(const MagnetometerConfig& config, const SiteConfig& site,
                                             std::uint64_t seed)
    : config_(config),
      enu_from_runway_(enuFromRunway(site)),
      base_from_magnetometer_(baseFromMount(config.mount)),
      random_(seed * 0xA24BAED4963EE407ull + 3) {
  const double inclination = degToRad(site.magnetic_inclination_deg);
  const double declination = degToRad(site.magnetic_declination_deg);
  const double horizontal = site.magnetic_field_t * std::cos(inclination);
  // Magnetic north lies `declination` east of true north; a positive dip points down.
  field_enu_ = Eigen::Vector3d(horizontal * std::sin(declination), horizontal * std::cos(declination),
                               -site.magnetic_field_t * std::sin(inclination));
}

MagneticReading MagnetometerSimulator::read(const TrajectoryState& state) {
  const Eigen::Matrix3d enu_from_magnetometer =
      enu_from_runway_ * state.orientation.toRotationMatrix() * base_from_magnetometer_.linear();
  MagneticReading reading;
  reading.field_t = enu_from_magnetometer.transpose() * field_enu_ + config_.hard_iron_t +
                    gaussianVector(&random_, config_.noise_t);
  reading.variance = config_.noise_t * config_.noise_t;
  return reading;
}

}  // namespace sim
}  // namespace beacon_landing
