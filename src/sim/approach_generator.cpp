#include "beacon_landing/sim/approach_generator.hpp"

#include <algorithm>
#include <cmath>

#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace sim {

namespace {

constexpr double kStep = 0.01;       // integration and knot spacing, s
constexpr double kLateralLookaheadM = 200.0;  // track command: aim this far ahead at the centreline
constexpr double kTrackTimeConstantS = 3.0;
constexpr double kBankTimeConstantS = 0.8;
constexpr double kGlideCorrectionTimeS = 4.0;  // glide-slope errors are removed at this pace
// Gusts fade out between these heights: on short final the pilot (or autopilot) holds the path
// tightly, so that the touchdown point stays within metres of the aim.
constexpr double kGustCalmHeightM = 15.0;
constexpr double kGustFullHeightM = 40.0;
constexpr double kTurbulenceScaleTimeS = 0.5;  // attitude turbulence calms this fast on the wheels
constexpr double kMaxGlideCorrectionRad = degToRad(4.0);
constexpr double kPathTimeConstantS = 1.0;
constexpr double kGroundSettleTimeS = 0.5;    // nose, wings and crab settle after touchdown
constexpr double kGroundTurbulenceScale = 0.15;
constexpr double kCentrelineSteerDistanceM = 30.0;  // nose-wheel steering aims this far ahead
constexpr double kGroundTrackTimeConstantS = 2.0;

double clampAbs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

/*! Gauss-Markov noise smoothed once more, so that it and its derivative are continuous. */
class SmoothNoise {
 public:
  SmoothNoise(double sigma, double time_constant, FastRandom* random)
      : sigma_(sigma), tau_(time_constant), random_(random) {}

  double step(double dt) {
    const double a = std::exp(-dt / tau_);
    first_ = a * first_ + sigma_ * std::sqrt(1.0 - a * a) * random_->gaussian();
    second_ += (first_ - second_) * dt / (0.3 * tau_);
    return second_;
  }

 private:
  double sigma_, tau_;
  FastRandom* random_;
  double first_ = 0.0, second_ = 0.0;
};

enum class Phase { kApproach, kFlare, kGround, kStopped };

}  // namespace

Trajectory generateApproach(const Scenario& scenario, std::uint64_t seed) {
  const ApproachConfig& cfg = scenario.approach;
  const TurbulenceConfig& turb = scenario.turbulence;
  FastRandom random(seed * 0x2545F4914F6CDD1Dull + 17);
  const double attitude_sigma = degToRad(turb.attitude_sigma_deg);
  SmoothNoise roll_noise(attitude_sigma, turb.time_constant_s, &random);
  SmoothNoise pitch_noise(attitude_sigma, turb.time_constant_s, &random);
  SmoothNoise yaw_noise(attitude_sigma, turb.time_constant_s, &random);
  SmoothNoise lateral_gust(turb.gust_sigma_mps, turb.time_constant_s, &random);
  SmoothNoise vertical_gust(turb.gust_sigma_mps, turb.time_constant_s, &random);

  const Eigen::Vector3d wind(-scenario.wind.headwind_mps, scenario.wind.crosswind_mps, 0.0);
  const double airspeed = cfg.airspeed_mps;
  const double tan_slope = std::tan(degToRad(cfg.glide_slope_deg));
  // Along-track ground speed while crabbing on the centreline.
  const double ground_speed = std::sqrt(airspeed * airspeed - wind.y() * wind.y()) + wind.x();

  // Exponential flare dh/dt = -(h + h0) / tau, entered where its sink rate equals the glide's,
  // and the glide path aimed so that the flare ends at the origin.
  const double tau = cfg.flare_time_constant_s;
  const double h0 = cfg.touchdown_sink_mps * tau;
  const double flare_height = std::max(0.5, ground_speed * tan_slope * tau - h0);
  const double flare_distance = ground_speed * tau * std::log((flare_height + h0) / h0);
  const double aim_x = flare_height / tan_slope - flare_distance;
  auto glideHeight = [&](double x) { return (aim_x - x) * tan_slope; };

  Eigen::Vector3d p(-cfg.start_distance_m, cfg.lateral_offset_m,
                    cfg.ground_height_m + glideHeight(-cfg.start_distance_m) + cfg.vertical_offset_m);
  double heading = -std::asin(wind.y() / airspeed);  // air-relative, crabbed into the wind
  double path_angle = -std::atan(tan_slope);
  double bank = 0.0;
  double body_yaw = heading, body_pitch = 0.0, body_roll = 0.0;
  double ground_speed_now = 0.0, ground_track = 0.0;
  double touchdown_time = 0.0, stop_time = 0.0;
  Phase phase = Phase::kApproach;
  double turbulence_scale = 1.0;

  std::vector<TrajectoryKnot> knots;
  for (int step = 0;; ++step) {
    const double t = step * kStep;
    const double height = p.z() - cfg.ground_height_m;
    const bool airborne = phase == Phase::kApproach || phase == Phase::kFlare;
    turbulence_scale += ((airborne ? 1.0 : kGroundTurbulenceScale) - turbulence_scale) * kStep / kTurbulenceScaleTimeS;
    const double roll_turbulence = roll_noise.step(kStep) * turbulence_scale;
    const double pitch_turbulence = pitch_noise.step(kStep) * turbulence_scale;
    const double yaw_turbulence = yaw_noise.step(kStep) * turbulence_scale;
    const double gust_y = lateral_gust.step(kStep);
    const double gust_z = vertical_gust.step(kStep);

    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    if (airborne) {
      const double horizontal_air = airspeed * std::cos(path_angle);
      velocity = Eigen::Vector3d(horizontal_air * std::cos(heading), horizontal_air * std::sin(heading), 0.0) + wind;
      const double track = std::atan2(velocity.y(), velocity.x());
      // Lateral guidance: track command towards the centreline, bank to turn, heading follows.
      const double track_command = -std::atan(p.y() / kLateralLookaheadM);
      const double turn_rate_command = (track_command - track) / kTrackTimeConstantS;
      const double max_bank = degToRad(cfg.max_bank_deg);
      const double bank_command = clampAbs(-std::atan(airspeed * turn_rate_command / kGravity), max_bank);
      bank += (bank_command - bank) * kStep / kBankTimeConstantS;
      heading += -kGravity * std::tan(bank) / airspeed * kStep;

      const double gust_scale =
          std::min(1.0, std::max(0.0, (height - kGustCalmHeightM) / (kGustFullHeightM - kGustCalmHeightM)));
      velocity.y() += gust_y * gust_scale;
      if (phase == Phase::kApproach) {
        const double correction =
            clampAbs((glideHeight(p.x()) - height) / (kGlideCorrectionTimeS * ground_speed), kMaxGlideCorrectionRad);
        const double path_command = -std::atan(tan_slope) + correction;
        path_angle += (path_command - path_angle) * kStep / kPathTimeConstantS;
        velocity.z() = horizontal_air * std::tan(path_angle) + gust_z * gust_scale;
        if (height <= flare_height && p.x() > -3.0 * flare_distance) phase = Phase::kFlare;
      } else {
        velocity.z() = -(height + h0) / tau + gust_z * gust_scale;
        path_angle = std::atan2(velocity.z(), velocity.head<2>().norm());
      }
      // Decrab: turn the nose onto the track, sideslipping, below the decrab height.
      const double decrab = scenario.wind.decrab
                                ? std::min(1.0, std::max(0.0, 1.0 - height / scenario.wind.decrab_height_m))
                                : 0.0;
      body_yaw = heading + decrab * wrapAngle(track - heading);
      body_pitch = -(path_angle + degToRad(cfg.angle_of_attack_deg));
      body_roll = bank;
      ground_speed_now = velocity.head<2>().norm();
      ground_track = track;
    } else if (phase == Phase::kGround) {
      ground_speed_now = std::max(0.0, ground_speed_now - cfg.rollout_deceleration_mps2 * kStep);
      // The wheels keep the touchdown track; the nose swings onto it, then nose-wheel steering
      // brings the aircraft back to the centreline.
      const double settle = kStep / kGroundSettleTimeS;
      const double steer_command = -std::atan(p.y() / kCentrelineSteerDistanceM);
      ground_track += (steer_command - ground_track) * kStep / kGroundTrackTimeConstantS;
      body_yaw += wrapAngle(ground_track - body_yaw) * settle;
      body_pitch += (0.0 - body_pitch) * settle;
      body_roll += (0.0 - body_roll) * settle;
      velocity = ground_speed_now * Eigen::Vector3d(std::cos(ground_track), std::sin(ground_track), 0.0);
      if (ground_speed_now == 0.0) {
        phase = Phase::kStopped;
        stop_time = t;
      }
    }

    TrajectoryKnot knot;
    knot.t = t;
    knot.position = p;
    knot.orientation = Eigen::Quaterniond(rotationFromYawPitchRoll(body_yaw + yaw_turbulence,
                                                                   body_pitch + pitch_turbulence,
                                                                   body_roll + roll_turbulence));
    knots.push_back(knot);
    if (phase == Phase::kStopped && t >= stop_time + cfg.stop_hold_s) break;

    p += velocity * kStep;
    if (phase == Phase::kFlare && p.z() <= cfg.ground_height_m) {
      p.z() = cfg.ground_height_m;
      phase = Phase::kGround;
      touchdown_time = t + kStep;
    }
  }
  return Trajectory(std::move(knots), touchdown_time);
}

}  // namespace sim
}  // namespace beacon_landing
