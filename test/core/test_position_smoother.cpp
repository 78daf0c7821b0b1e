// The position smoother: it averages independent fixes, follows the motion with a velocity of its
// own (not the cloud's), coasts through a short run of outliers and through frames without a fix,
// and restarts on a persistent jump (a new lock) or after a gap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "beacon_landing/core/fast_random.hpp"
#include "beacon_landing/core/position_smoother.hpp"

namespace beacon_landing {
namespace {

const Eigen::Vector3d kVelocity(25.0, 0.0, -1.3);
const Eigen::Matrix3d kNoVelocityError = Eigen::Matrix3d::Zero();
constexpr double kFrameS = 0.04;

Eigen::Vector3d truthAt(double t) { return Eigen::Vector3d(-1000.0, 0.0, 52.0) + kVelocity * t; }

/*! A fix at \p t with independent Gaussian errors of \p sigma per axis. */
Eigen::Vector3d noisyFix(double t, double sigma, FastRandom* random) {
  return truthAt(t) + sigma * Eigen::Vector3d(random->gaussian(), random->gaussian(), random->gaussian());
}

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
    const Eigen::Vector3d fix = noisyFix(t, sigma, &random);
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

// The cloud's mean velocity is biased for seconds at a time (4-7 m/s at 900 m on the default
// approach). It only starts the smoother: from there the fixes tell the velocity.
TEST(PositionSmoother, TakesItsVelocityFromTheFixesNotFromABiasedCloud) {
  PositionSmoother smoother;
  FastRandom random(3);
  const double sigma = 2.5;  // a fix at 800 m
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
  const Eigen::Vector3d biased_velocity = kVelocity + Eigen::Vector3d(5.0, 0.0, 0.0);
  const Eigen::Matrix3d cloud_velocity_covariance = Eigen::Matrix3d::Identity() * 9.0;
  // The bias shows in the mean error along the motion; the fixes' noise averages out of it.
  double along_error_sum = 0.0, velocity_error_sum = 0.0;
  int counted = 0;
  for (int k = 0; k < 250; ++k) {
    const double t = k * kFrameS;
    const Eigen::Vector3d fix = noisyFix(t, sigma, &random);
    smoother.update(t, biased_velocity, cloud_velocity_covariance, fix, fix_covariance);
    if (t < 3.0) continue;
    along_error_sum += smoother.position().x() - truthAt(t).x();
    velocity_error_sum += smoother.velocity().x() - kVelocity.x();
    ++counted;
  }
  // Moved by the biased velocity, the smoother of before (its diffusion 0.5 m^2/s) stood 2.5 m
  // ahead on average.
  EXPECT_LT(std::abs(along_error_sum / counted), 0.5);
  EXPECT_LT(std::abs(velocity_error_sum / counted), 0.5);
}

TEST(PositionSmoother, CoastsThroughAShortRunOfOutliersAndRestartsOnAPersistentJump) {
  const PositionSmootherOptions options;
  PositionSmoother smoother(options);
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * 0.01;
  int k = 0;
  for (; k < 50; ++k) smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS), fix_covariance);
  // A fix pulled 3 m off by a hot spot for a few frames (clutter seed 4 on the rollout) must not
  // move the estimate; one beacon spacing for good is a new lock.
  const Eigen::Vector3d jump(3.0, 0.5, 0.0);
  for (int outlier = 1; outlier < options.restart_after_outliers; ++outlier, ++k) {
    smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS) + jump, fix_covariance);
    EXPECT_LT((smoother.position() - truthAt(k * kFrameS)).norm(), 0.05) << "outlier " << outlier << " moved it";
  }
  smoother.update(k * kFrameS, kVelocity, kNoVelocityError, truthAt(k * kFrameS) + jump, fix_covariance);
  EXPECT_LT((smoother.position() - truthAt(k * kFrameS) - jump).norm(), 1e-9)
      << options.restart_after_outliers << " in a row restart on the fix";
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

// Braking on the rollout: 2 m/s^2 from 25 m/s, fixes of 0.6 m (close in, along the runway).
// Without the acceleration the constant-velocity model lags decimetres behind; with the
// accelerometer's (biased by 0.1 m/s^2) it stays within a few centimetres on average. Twenty
// runs, so that the mean error is the model's and not one noise draw's; one draw per frame, so
// that no compiler's order of evaluating arguments changes which noise lands on x.
TEST(PositionSmoother, FollowsBrakingWithTheMeasuredAcceleration) {
  const Eigen::Vector3d braking(-2.0, 0.0, 0.0), accelerometer_bias(0.1, 0.0, 0.0);
  auto truth = [&](double t) -> Eigen::Vector3d {
    return Eigen::Vector3d(0.0, 0.0, 0.8) + Eigen::Vector3d(25.0, 0.0, 0.0) * t + 0.5 * braking * t * t;
  };
  const double sigma = 0.6;
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * sigma * sigma;
  double mean_error[2] = {0.0, 0.0};
  int counted[2] = {0, 0};
  for (int aided = 0; aided < 2; ++aided) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      PositionSmoother smoother;
      FastRandom random(seed);
      for (int k = 0; k < 100; ++k) {
        const double t = k * kFrameS;
        const Eigen::Vector3d fix = truth(t) + sigma * Eigen::Vector3d(random.gaussian(), 0.0, 0.0);
        const Eigen::Vector3d velocity = Eigen::Vector3d(25.0, 0.0, 0.0) + braking * t;
        const Eigen::Vector3d measured = braking + accelerometer_bias;
        smoother.update(t, velocity, kNoVelocityError, fix, fix_covariance, aided ? &measured : nullptr);
        if (k < 25) continue;  // a second of braking first
        mean_error[aided] += smoother.position().x() - truth(t).x();
        ++counted[aided];
      }
    }
    mean_error[aided] /= counted[aided];
  }
  // Unaided 0.13 m ahead; aided 0.04 m, what the accelerometer's bias leaves.
  EXPECT_GT(mean_error[0], 0.1) << "the constant-velocity model runs ahead of a braking aircraft";
  EXPECT_LT(std::abs(mean_error[1]), 0.06) << "unaided " << mean_error[0];
  EXPECT_LT(std::abs(mean_error[1]), 0.5 * mean_error[0]);
}

// A frame without a fix (too few beacons for a refinement) coasts on the smoother's own velocity
// and the measured acceleration, the covariance growing, for at most max_coast_s after the last
// fix and max_gap_s after the last frame.
TEST(PositionSmoother, CoastsThroughFramesWithoutAFixForABoundedTime) {
  PositionSmootherOptions options;
  options.max_gap_s = 0.5;
  options.max_coast_s = 0.62;
  PositionSmoother smoother(options);
  EXPECT_FALSE(smoother.coast(0.0)) << "nothing to coast on before the first fix";
  const Eigen::Matrix3d fix_covariance = Eigen::Matrix3d::Identity() * 0.01;
  double t = 0.0;
  for (int k = 0; k < 100; ++k, t += kFrameS) smoother.update(t, kVelocity, kNoVelocityError, truthAt(t), fix_covariance);
  const double last_fix = t - kFrameS;
  const double sigma_at_fix = std::sqrt(smoother.covariance().trace());
  // Braking at 2 m/s^2, measured: the prediction follows it.
  const Eigen::Vector3d braking(-2.0, 0.0, 0.0);
  for (int k = 1; k <= 10; ++k) ASSERT_TRUE(smoother.coast(last_fix + k * kFrameS, &braking));
  const double coasted = 10 * kFrameS;
  const Eigen::Vector3d expected = truthAt(last_fix) + kVelocity * coasted + 0.5 * braking * coasted * coasted;
  EXPECT_LT((smoother.position() - expected).norm(), 0.02);
  EXPECT_NEAR(smoother.stamp(), last_fix + coasted, 1e-9);
  EXPECT_GT(std::sqrt(smoother.covariance().trace()), sigma_at_fix) << "coasting must grow the covariance";
  // Frames on, until max_coast_s after the last fix: then the smoother gives up.
  int more = 0;
  while (smoother.coast(smoother.stamp() + kFrameS) && more < 100) ++more;
  EXPECT_EQ(more, 5) << "0.4 s coasted, then 0.2 s more of the 0.62 s";
  EXPECT_FALSE(smoother.active());
  // A frame beyond max_gap_s of the last one, soon after a fix: no coasting across it either.
  for (int k = 0; k < 5; ++k, t += kFrameS) smoother.update(t, kVelocity, kNoVelocityError, truthAt(t), fix_covariance);
  EXPECT_FALSE(smoother.coast(t - kFrameS + 0.55));
  EXPECT_FALSE(smoother.active());
  // The next fix starts it afresh there.
  EXPECT_FALSE(smoother.coast(10.0));
  const Eigen::Vector3d new_lock = truthAt(10.0) + Eigen::Vector3d(3.0, 0.0, 0.0);
  smoother.update(10.0, kVelocity, kNoVelocityError, new_lock, fix_covariance);
  EXPECT_TRUE(smoother.active());
  EXPECT_LT((smoother.position() - new_lock).norm(), 1e-9);
}

}  // namespace
}  // namespace beacon_landing
