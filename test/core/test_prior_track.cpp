#include <gtest/gtest.h>

#include <cmath>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/core/prior_track.hpp"

using namespace beacon_landing;

namespace {

FilterConfig nominalMotion() {
  FilterConfig f;
  f.initial_speed_mps = 25.0;
  f.initial_speed_sigma_mps = 3.0;
  f.initial_track_deg = 0.0;
  f.initial_track_sigma_deg = 10.0;
  f.initial_climb_deg = -3.0;
  f.initial_climb_sigma_deg = 1.5;
  f.yaw_noise_deg = 0.2;
  return f;
}

}  // namespace

TEST(PriorTrack, TheFirstFrameAnchorsThePriorWhereItWasGiven) {
  PriorTrack track;
  track.start(Eigen::Vector3d(-1000.0, 5.0, 52.0), degToRad(2.0), Eigen::Vector4d(100.0, 100.0, 10.0, degToRad(5.0)));
  track.advance(500.0, 0.0);
  const PriorPose p = track.now(nominalMotion());
  EXPECT_NEAR((p.position - Eigen::Vector3d(-1000.0, 5.0, 52.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(p.yaw, degToRad(2.0), 1e-12);
  EXPECT_NEAR((p.sigma - Eigen::Vector4d(100.0, 100.0, 10.0, degToRad(5.0))).norm(), 0.0, 1e-12);
}

TEST(PriorTrack, MovesOnAtTheNominalMotionAndGrowsWithItsUncertainty) {
  PriorTrack track;
  track.start(Eigen::Vector3d(-1000.0, 0.0, 52.0), 0.0, Eigen::Vector4d(100.0, 100.0, 10.0, degToRad(5.0)));
  track.advance(10.0, 0.0);
  track.advance(30.0, degToRad(1.5));  // 20 s on, the IMU turned by 1.5 deg
  const PriorPose p = track.now(nominalMotion());
  const double travelled = 25.0 * 20.0;
  EXPECT_NEAR(p.position.x(), -1000.0 + travelled * std::cos(degToRad(3.0)), 1e-6);
  EXPECT_NEAR(p.position.y(), 0.0, 1e-9);
  EXPECT_NEAR(p.position.z(), 52.0 - travelled * std::sin(degToRad(3.0)), 1e-6);
  EXPECT_NEAR(p.yaw, degToRad(1.5), 1e-12);
  // Across the track the 10 deg intercept over 500 m outgrows the 60 m of speed uncertainty.
  const double across = std::hypot(100.0, travelled * degToRad(10.0));
  EXPECT_NEAR(p.sigma(0), across, 1e-6);
  EXPECT_NEAR(p.sigma(1), across, 1e-6);
  EXPECT_NEAR(p.sigma(2), std::hypot(10.0, travelled * degToRad(1.5)), 1e-6);
  EXPECT_GT(p.sigma(3), degToRad(5.0));
}

TEST(PriorTrack, ANewPriorStartsAfresh) {
  PriorTrack track;
  track.start(Eigen::Vector3d(-1000.0, 0.0, 52.0), 0.0, Eigen::Vector4d(100.0, 100.0, 10.0, 0.1));
  track.advance(0.0, 0.0);
  track.advance(40.0, 0.2);
  track.start(Eigen::Vector3d(-300.0, 2.0, 16.0), 0.05, Eigen::Vector4d(5.0, 5.0, 2.0, 0.01));
  track.advance(41.0, 0.0);
  const PriorPose p = track.now(nominalMotion());
  EXPECT_NEAR(p.position.x(), -300.0, 1e-9);
  EXPECT_NEAR(p.yaw, 0.05, 1e-12);
  EXPECT_NEAR(p.sigma(0), 5.0, 1e-9);
}
