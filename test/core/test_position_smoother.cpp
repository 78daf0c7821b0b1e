// The position smoother: it averages independent fixes, follows the motion, rejects a lone
// outlier and restarts on a persistent jump (a new lock) or after a gap.
#include <gtest/gtest.h>

#include <cmath>

#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/core/position_smoother.hpp"

namespace beacon_landing {
namespace {

const Eigen::Vector3d kVelocity(25.0, 0.0, -1.3);
const Eigen::Matrix3d kNoVelocityError = Eigen::Matrix3d::Zero();
constexpr double kFrameS = 0.04;

Eigen::Vector3d truthAt(double t) { return Eigen::Vector3d(-1000.0, 0.0, 52.0) + kVelocity * t; }

TEST(PositionSmoother, AveragesNoisyFixesAndFollowsTheMotion) {
  PositionSmootherOptions options;
  options.diffusion_m2ps = 0.05;
  PositionSmoother smoother(options);
  FastRandom random(7);
  const double sigma = 4.0;  // a fix far out: metres along the runway
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
  double sum_sq_fix = 0.0, sum_sq_smoothed = 0.0;
  int counted = 0;
  for (int k = 0; k < 500; ++k) {
    const double t = k * kFrameS;
    const Eigen::Vector3d fix = truthAt(t) + sigma * Eigen::Vector3d(random.gaussian(), random.gaussian(), random.gaussian());
    smoother.update(t, kVelocity, kNoVelocityError, fix, fix_covariance);
    if (k < 100) continue;
    sum_sq_fix += (fix - truthAt(t)).squaredNorm();
    sum_sq_smoothed += (smoother.position() - truthAt(t)).squaredNorm();
    ++counted;
  }
  const double rms_fix = std::sqrt(sum_sq_fix / counted);
  const double rms_smoothed = std::sqrt(sum_sq_smoothed / counted);
  EXPECT_LT(rms_smoothed, 0.3 * rms_fix) << rms_fix << " -> " << rms_smoothed;
  EXPECT_LT(smoother.covariance().trace(), fix_covariance.trace() / 9.0);
}

TEST(PositionSmoother, RejectsALoneOutlierAndRestartsOnAPersistentJump) {
  PositionSmoother smoother;
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * 0.01;
  int k = 0;
  for (; k < 50; ++k) smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS), fix_covariance);
  const Eigen::Vector3d jump(100.0, 0.0, 0.0);  // one beacon spacing
  smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS) + jump, fix_covariance);
  EXPECT_LT((smoother.position() - truthAt(k * kFrameS)).norm(), 0.5) << "a lone outlier moved the estimate";
  ++k;
  smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS) + jump, fix_covariance);
  ++k;
  smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS) + jump, fix_covariance);
  EXPECT_LT((smoother.position() - truthAt(k * kFrameS) - jump).norm(), 1e-9) << "three in a row restart on the fix";
}

TEST(PositionSmoother, RestartsAfterAGapOrAReset) {
  PositionSmoother smoother;
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity();
  smoother.update(0.0, kVelocity, kNoVelocityError, truthAt(0.0), fix_covariance);
  const Eigen::Vector3d elsewhere(5.0, 5.0, 5.0);
  smoother.update(2.0, kVelocity, kNoVelocityError, elsewhere, fix_covariance);  // 2 s without a fix
  EXPECT_EQ(smoother.position(), elsewhere);
  EXPECT_EQ(smoother.covariance(), fix_covariance);
  smoother.reset();
  smoother.update(2.04, kVelocity, kNoVelocityError, truthAt(0.0), 4.0 * fix_covariance);
  EXPECT_EQ(smoother.position(), truthAt(0.0));
}

}  // namespace
}  // namespace beacon_landing
