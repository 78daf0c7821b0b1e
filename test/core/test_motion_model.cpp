#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "beacon_landing/core/motion_model.hpp"

using namespace beacon_landing;

namespace {

using Pose6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/*! A cloud at the origin, everything zero but a recognisable motion. */
ParticleSet stillCloud(int n) {
  ParticleSet p;
  p.resize(n);
  for (int i = 0; i < n; ++i) {
    p.track[i] = 0.1;
    p.climb[i] = -0.05;
    p.speed[i] = 25.0;
  }
  return p;
}

}  // namespace

TEST(MotionModel, InjectsAroundTheRefinedPoseWithItsCovariance) {
  FilterConfig config;
  config.refinement_injection_ratio = 0.05;
  const MotionModel model(config);
  const int n = 100000;
  ParticleSet p = stillCloud(n);
  Pose6 pose;
  pose << -500.0, 3.0, 30.0, 0.02, 0.004, -0.003;  // x y z yaw pitch roll
  Matrix6 covariance = Matrix6::Zero();
  covariance.diagonal() << 4.0, 0.25, 0.09, 1e-6, 1e-6, 4e-6;
  covariance(0, 2) = covariance(2, 0) = 0.5;  // along-track and height trade against each other
  const double imu_roll = -0.001, imu_pitch = 0.002;
  FastRandom rng(7);
  model.injectAroundPose(pose, covariance, imu_roll, imu_pitch, &p, &rng);

  // The moved particles are those away from the origin; their motion is the one they had.
  std::vector<Pose6> draws;
  for (int i = 0; i < n; ++i) {
    if (p.x[i] == 0.0) continue;
    draws.emplace_back();
    draws.back() << p.x[i], p.y[i], p.z[i], p.yaw[i], imu_pitch + p.pitch_offset[i], imu_roll + p.roll_offset[i];
    EXPECT_EQ(p.track[i], 0.1);
    EXPECT_EQ(p.speed[i], 25.0);
  }
  // 5 % of the particles, less the few drawn twice.
  EXPECT_NEAR(static_cast<double>(draws.size()) / n, 0.05 * (1.0 - 0.025), 0.002);
  Pose6 mean = Pose6::Zero();
  for (const Pose6& d : draws) mean += d;
  mean /= static_cast<double>(draws.size());
  Matrix6 sample = Matrix6::Zero();
  for (const Pose6& d : draws) sample += (d - mean) * (d - mean).transpose();
  sample /= static_cast<double>(draws.size() - 1);
  for (int r = 0; r < 6; ++r) {
    EXPECT_NEAR(mean(r), pose(r), 4.0 * std::sqrt(covariance(r, r) / draws.size())) << "component " << r;
    EXPECT_NEAR(std::sqrt(sample(r, r)), std::sqrt(covariance(r, r)), 0.03 * std::sqrt(covariance(r, r)))
        << "component " << r;
  }
  EXPECT_NEAR(sample(0, 2) / std::sqrt(sample(0, 0) * sample(2, 2)), 0.5 / std::sqrt(4.0 * 0.09), 0.03);
}

TEST(MotionModel, InjectsNothingFromACovarianceThatIsNotPositiveDefinite) {
  FilterConfig config;
  config.refinement_injection_ratio = 0.5;
  const MotionModel model(config);
  ParticleSet p = stillCloud(1000);
  Matrix6 covariance = Matrix6::Identity();
  covariance(2, 2) = -1.0;
  FastRandom rng(3);
  model.injectAroundPose(Pose6::Constant(10.0), covariance, 0.0, 0.0, &p, &rng);
  for (int i = 0; i < p.size(); ++i) ASSERT_EQ(p.x[i], 0.0);
}

TEST(MotionModel, KeepsEveryAttitudeOffsetWithinTheConfiguredBound) {
  FilterConfig config;
  config.max_attitude_offset_deg = 1.0;
  config.attitude_sigma_deg = 3.0;  // a random walk that would leave the bound at once
  config.attitude_offset_time_constant_s = 1.0;
  config.refinement_injection_ratio = 0.2;
  const MotionModel model(config);
  ParticleSet p = stillCloud(5000);
  FastRandom rng(11);
  const double bound = degToRad(1.0);
  double widest = 0.0;
  for (int step = 0; step < 20; ++step) {
    model.predict(0.5, 0.0, 1.0, &p, &rng);
    CloudMoments wide;
    wide.attitude_offset_covariance = Eigen::Matrix2d::Identity() * std::pow(degToRad(10.0), 2);
    model.roughen(wide, &p, &rng);
    // The refined attitude 4 deg off the IMU's: the draws are clamped too.
    Pose6 pose = Pose6::Zero();
    pose(4) = pose(5) = degToRad(4.0);
    model.injectAroundPose(pose, Matrix6::Identity() * 1e-6, 0.0, 0.0, &p, &rng);
    for (int i = 0; i < p.size(); ++i) {
      ASSERT_LE(std::abs(p.roll_offset[i]), bound);
      ASSERT_LE(std::abs(p.pitch_offset[i]), bound);
      widest = std::max(widest, std::abs(p.pitch_offset[i]));
    }
  }
  EXPECT_EQ(widest, bound);  // the walk did reach the bound: the test exercised it
}
