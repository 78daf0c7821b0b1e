#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "beacon_landing/core/particle_set.hpp"

using namespace beacon_landing;

TEST(ParticleSet, NormalizeSubtractsTheMaximumAndFallsBackToUniform) {
  ParticleSet p;
  p.resize(4);
  p.log_weight = {-1000.0, -1001.0, -1000.0, -std::numeric_limits<double>::infinity()};
  const double ess = p.normalize();
  const double e = std::exp(-1.0);
  EXPECT_NEAR(p.weight[0], 1.0 / (2.0 + e), 1e-12);
  EXPECT_NEAR(p.weight[1], e / (2.0 + e), 1e-12);
  EXPECT_EQ(p.weight[3], 0.0);
  EXPECT_GT(ess, 2.0);
  EXPECT_LT(ess, 3.0);

  p.log_weight.assign(4, -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(p.normalize(), 4.0, 1e-12);
  for (double w : p.weight) EXPECT_DOUBLE_EQ(w, 0.25);
  p.log_weight.assign(4, std::nan(""));
  EXPECT_NEAR(p.normalize(), 4.0, 1e-12);
}

TEST(ParticleSet, SystematicResamplingKeepsProportions) {
  ParticleSet p;
  p.resize(10000);
  for (int i = 0; i < p.size(); ++i) {
    const bool heavy = i >= p.size() / 2;  // two kinds of particle, in blocks: systematic
    p.x[i] = heavy;                         // resampling aliases on perfectly periodic weights
    p.log_weight[i] = heavy ? std::log(3.0) : 0.0;
  }
  p.normalize();
  FastRandom rng(3);
  p.resampleSystematic(&rng);
  double ones = 0;
  for (double v : p.x) ones += v;
  EXPECT_NEAR(ones / p.size(), 0.75, 0.001);  // systematic resampling is within one particle
  for (double w : p.weight) EXPECT_DOUBLE_EQ(w, 1.0 / p.size());
}

TEST(ParticleSet, MomentsUseCircularYaw) {
  ParticleSet p;
  p.resize(2);
  p.yaw = {3.1, -3.1};
  p.x = {1.0, 3.0};
  p.speed = {10.0, 10.0};
  p.normalize();
  const CloudMoments m = p.moments();
  EXPECT_NEAR(std::abs(m.yaw), 3.14159265, 1e-6);
  EXPECT_NEAR(m.pose_covariance(3, 3), std::pow(3.14159265 - 3.1, 2), 1e-6);  // deviations of +-(pi - 3.1)
  EXPECT_NEAR(m.position.x(), 2.0, 1e-12);
  EXPECT_NEAR(m.pose_covariance(0, 0), 1.0, 1e-12);
}

TEST(ParticleSet, MomentsOverTheModeLeaveOutTheOtherModeAndParticlesOfNoWeight) {
  // Seven particles: four in the heavy mode, two at the alias 100 m on, one of no weight whose
  // state is not finite (a NaN likelihood leaves a particle weight 0).
  ParticleSet p;
  p.resize(7);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.x = {0.0, 1.0, 2.0, 3.0, 100.0, 101.0, nan};
  p.y = {0.0, 2.0, 0.0, 2.0, 0.0, 0.0, nan};
  p.z = {10.0, 10.0, 12.0, 12.0, 10.0, 10.0, nan};
  p.yaw = {0.1, 0.1, 0.1, 0.1, 0.0, 0.0, nan};
  p.speed = {20.0, 20.0, 20.0, 20.0, 20.0, 20.0, nan};
  p.roll_offset = {0.01, -0.01, 0.01, -0.01, 0.0, 0.0, nan};
  p.weight = {0.2, 0.2, 0.2, 0.2, 0.1, 0.1, 0.0};
  const CloudMoments m = p.moments(40.0);
  EXPECT_NEAR(m.mode_mass, 0.8, 1e-12);
  EXPECT_NEAR(m.position.x(), 1.5, 1e-12);
  EXPECT_NEAR(m.position.y(), 1.0, 1e-12);
  EXPECT_NEAR(m.position.z(), 11.0, 1e-12);
  EXPECT_NEAR(m.yaw, 0.1, 1e-12);
  EXPECT_NEAR(m.velocity.x(), 20.0, 1e-12);  // track and climb 0: along x, whatever the yaw
  EXPECT_NEAR(m.pose_covariance(0, 0), 1.25, 1e-12);  // x: 0..3
  EXPECT_NEAR(m.pose_covariance(1, 1), 1.0, 1e-12);
  EXPECT_NEAR(m.pose_covariance(0, 1), 0.5, 1e-12);
  EXPECT_NEAR(m.pose_covariance(0, 2), 1.0, 1e-12);  // x and z rise together
  EXPECT_NEAR(m.attitude_offset_covariance(0, 0), 1e-4, 1e-15);
  EXPECT_TRUE(m.pose_covariance.allFinite());
  EXPECT_TRUE(m.velocity_covariance.allFinite());
  EXPECT_EQ(m.pose_covariance, m.pose_covariance.transpose());
}
