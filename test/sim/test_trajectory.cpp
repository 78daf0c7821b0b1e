#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/sim/approach_generator.hpp"
#include "beacon_landing/sim/recorded_approach.hpp"

namespace beacon_landing {
namespace sim {
namespace {

double yawOf(const Eigen::Quaterniond& q) { return yawPitchRollFromRotation(q.toRotationMatrix()).yaw; }

Scenario calmScenario() {
  Scenario s;
  s.turbulence.attitude_sigma_deg = 0.0;
  s.turbulence.gust_sigma_mps = 0.0;
  return s;
}

TEST(SyntheticApproach, TouchesDownAtTheOriginOnTheCentrelineAndStops) {
  const Scenario scenario;  // default: offsets of 15 m left and 5 m high, mild turbulence
  const Trajectory trajectory = generateApproach(scenario, 3);
  const TrajectoryState start = trajectory.at(0.0);
  EXPECT_NEAR(start.position.x(), -1000.0, 1e-9);
  EXPECT_NEAR(start.position.z(), 0.8 + 1000.0 * std::tan(degToRad(3.0)) + 5.0, 3.0);

  const TrajectoryState touchdown = trajectory.at(trajectory.touchdownTime());
  EXPECT_NEAR(touchdown.position.x(), 0.0, 5.0);
  EXPECT_NEAR(touchdown.position.y(), 0.0, 1.0);
  EXPECT_NEAR(touchdown.position.z(), scenario.approach.ground_height_m, 1e-9);
  EXPECT_LT(-touchdown.velocity.z(), 1.0) << "sink rate at touchdown";

  const TrajectoryState end = trajectory.at(trajectory.endTime());
  EXPECT_LT(end.velocity.norm(), 1e-6);
  EXPECT_NEAR(end.position.y(), 0.0, 1.5);
  // 25 m/s braked at 2 m/s^2 rolls ~150 m.
  EXPECT_GT(end.position.x(), 100.0);
  EXPECT_LT(end.position.x(), 220.0);
}

TEST(SyntheticApproach, IsContinuous) {
  const Trajectory trajectory = generateApproach(Scenario(), 5);
  constexpr double dt = 0.001;
  TrajectoryState previous = trajectory.at(0.0);
  for (double t = dt; t < trajectory.endTime(); t += dt) {
    const TrajectoryState now = trajectory.at(t);
    ASSERT_LT((now.position - previous.position).norm(), 30.0 * dt) << "position jump at t = " << t;
    ASSERT_LT(now.orientation.angularDistance(previous.orientation), degToRad(30.0) * dt) << "attitude jump at t = " << t;
    // Only the sink rate may stop at once, when the wheels touch.
    const bool at_touchdown = std::abs(t - trajectory.touchdownTime()) < 0.02;
    ASSERT_LT((now.velocity - previous.velocity).head<2>().norm(), 5.0 * dt) << "velocity jump at t = " << t;
    ASSERT_LT(std::abs(now.velocity.z() - previous.velocity.z()), at_touchdown ? 1.0 : 5.0 * dt) << "climb jump at t = " << t;
    previous = now;
  }
}

TEST(SyntheticApproach, BanksIntoTheCorrectionAndPitchesUpInTheFlare) {
  const Scenario scenario = calmScenario();  // starts 15 m left of the centreline
  const Trajectory trajectory = generateApproach(scenario, 1);
  double max_roll = 0.0;
  for (double t = 0.0; t < 10.0; t += 0.1) {
    max_roll = std::max(max_roll, yawPitchRollFromRotation(trajectory.at(t).orientation.toRotationMatrix()).roll);
  }
  EXPECT_GT(max_roll, degToRad(1.0)) << "a right turn needs right wing down (positive FLU roll)";
  EXPECT_LT(max_roll, degToRad(scenario.approach.max_bank_deg) + 1e-6);
  const double flare_pitch =
      yawPitchRollFromRotation(trajectory.at(trajectory.touchdownTime() - 0.1).orientation.toRotationMatrix()).pitch;
  EXPECT_LT(flare_pitch, degToRad(-1.0)) << "nose up is negative pitch in FLU";
}

TEST(SyntheticApproach, CrabsIntoTheCrosswind) {
  Scenario scenario = calmScenario();
  scenario.approach.lateral_offset_m = 0.0;
  scenario.wind.crosswind_mps = 8.0;
  const Trajectory trajectory = generateApproach(scenario, 1);
  const TrajectoryState mid = trajectory.at(20.0);
  const double track = std::atan2(mid.velocity.y(), mid.velocity.x());
  const double crab = wrapAngle(yawOf(mid.orientation) - track);
  const double ground_speed = mid.velocity.head<2>().norm();
  EXPECT_NEAR(track, 0.0, degToRad(0.5));
  // Wind from the right: the nose points right of the track (negative yaw).
  EXPECT_NEAR(crab, -std::atan(8.0 / ground_speed), degToRad(0.2));
  EXPECT_NEAR(crab, -std::atan(8.0 / scenario.approach.airspeed_mps), degToRad(1.5));

  const TrajectoryState touchdown = trajectory.at(trajectory.touchdownTime());
  EXPECT_NEAR(touchdown.position.x(), 0.0, 5.0);
  EXPECT_NEAR(touchdown.position.y(), 0.0, 1.0);
}

TEST(SyntheticApproach, DecrabsBeforeTouchdownWhenAsked) {
  Scenario scenario = calmScenario();
  scenario.wind.crosswind_mps = 8.0;
  scenario.wind.decrab = true;
  const Trajectory trajectory = generateApproach(scenario, 1);
  const TrajectoryState touchdown = trajectory.at(trajectory.touchdownTime());
  const double track = std::atan2(touchdown.velocity.y(), touchdown.velocity.x());
  EXPECT_NEAR(wrapAngle(yawOf(touchdown.orientation) - track), 0.0, degToRad(2.0));
}

TEST(SyntheticApproach, SameSeedSameFlightOtherSeedOtherTurbulence) {
  const Scenario scenario;
  const Trajectory a = generateApproach(scenario, 7), b = generateApproach(scenario, 7), c = generateApproach(scenario, 8);
  EXPECT_EQ(a.at(12.3).position, b.at(12.3).position);
  EXPECT_GT((a.at(12.3).position - c.at(12.3).position).norm(), 1e-3);
}

TEST(RecordedApproach, ReplayTouchesDownAtTheOriginAlongTheRunwayAxis) {
  Scenario scenario;
  scenario.approach.mode = TrajectoryMode::kRecorded;
  scenario.approach.recorded_csv = std::string(BEACON_LANDING_SOURCE_DIR) + "/data/real_landings/pseq1_final_approach.csv";
  scenario.approach.recorded_start_s = 739.0;
  Trajectory trajectory;
  std::string error;
  ASSERT_TRUE(loadRecordedApproach(scenario, &trajectory, &error)) << error;
  // README: touchdown about t = 754.5 s, about 245 m after t = 739 s.
  EXPECT_NEAR(trajectory.touchdownTime(), 754.5 - 739.0, 1.0);
  const TrajectoryState touchdown = trajectory.at(trajectory.touchdownTime());
  EXPECT_NEAR(touchdown.position.norm(), scenario.approach.ground_height_m, 1e-6);
  const TrajectoryState start = trajectory.at(0.0);
  EXPECT_NEAR(start.position.x(), -245.0, 30.0);
  EXPECT_LT(std::abs(start.position.y()), 25.0);
  EXPECT_GT(start.position.z(), 35.0) << "README: about 40 m up";
  EXPECT_LT(start.position.z(), 52.0);
  EXPECT_GT(start.velocity.x(), 15.0) << "flies along +x";
  // Interpolated smoothly between the 25 Hz rows.
  for (double t = 0.01; t < trajectory.endTime(); t += 0.01) {
    ASSERT_LT((trajectory.at(t).position - trajectory.at(t - 0.01).position).norm(), 0.4) << t;
  }
}

}  // namespace
}  // namespace sim
}  // namespace beacon_landing
