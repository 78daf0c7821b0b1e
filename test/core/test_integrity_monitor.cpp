#include <gtest/gtest.h>

#include <random>

#include "beacon_landing/core/integrity_monitor.hpp"
#include "synthetic_scene.hpp"

namespace beacon_landing {
namespace {

constexpr double kMatchRadiusPx = 3.0;

Eigen::Isometry3d isometry(const test::TruthPose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = pose.rotation();
  t.translation() = pose.position;
  return t;
}

/*! The lights a detector would report for the true pose: ideal pixels with Gaussian noise. */
std::vector<Eigen::Vector2d> lightsSeenFrom(const test::TruthPose& truth, const CameraModel& camera,
                                            const RunwayModel& runway, double noise_px, std::mt19937* rng) {
  const Eigen::Isometry3d camera_from_runway = (isometry(truth) * test::makeBaseToCamera()).inverse();
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<Eigen::Vector2d> lights;
  for (const Eigen::Vector2d& b : runway.beacons) {
    const Eigen::Vector3d p = camera_from_runway * Eigen::Vector3d(b.x(), b.y(), 0.0);
    if (p.z() <= 0.0) continue;
    const Eigen::Vector2d ideal(camera.fx() * p.x() / p.z() + camera.cx(), camera.fy() * p.y() / p.z() + camera.cy());
    if (camera.idealIsInImage(ideal.x(), ideal.y())) lights.push_back(ideal + Eigen::Vector2d(noise(*rng), noise(*rng)));
  }
  return lights;
}

class IntegrityMonitorTest : public ::testing::Test {
 protected:
  IntegrityMonitorTest() {
    // Fixed here rather than the defaults (which are tuned on the simulator), so the expected
    // levels below can be worked out by hand.
    config_.residual_sigma_px = 0.5;
    config_.covariance_inflation = 1.0;
  }

  IntegrityResult evaluate(const test::TruthPose& estimate, const std::vector<Eigen::Vector2d>& lights,
                           bool tracking = true) const {
    return IntegrityMonitor(config_).evaluate(tracking, tracking_for_s_, isometry(estimate), covariance_, camera_,
                                              test::makeBaseToCamera(), runway_.beacons, lights, kMatchRadiusPx);
  }

  IntegrityConfig config_;
  double tracking_for_s_ = 10.0;
  CameraModel camera_ = test::makeCamera();
  RunwayModel runway_ = test::makeRunway();
  test::TruthPose truth_ = test::approachPose(4.0);  // 500 m before the landing point
  Eigen::Matrix3d covariance_ = Eigen::Vector3d(4.0, 0.25, 0.36).asDiagonal();
  std::mt19937 rng_{3};
};

TEST_F(IntegrityMonitorTest, QuantilesMatchTables) {
  EXPECT_NEAR(standardNormalQuantile(0.999), 3.0902, 1e-4);
  EXPECT_NEAR(standardNormalQuantile(0.5), 0.0, 1e-9);
  config_.false_alarm_probability = 0.001;
  const IntegrityMonitor monitor(config_);
  // chi-square 0.999 quantiles: 13.816 (2 dof), 29.588 (10 dof), 45.315 (20 dof).
  EXPECT_NEAR(monitor.chiSquareThreshold(2), 13.816, 1e-3);
  EXPECT_NEAR(monitor.chiSquareThreshold(10), 29.588, 1e-3);
  EXPECT_NEAR(monitor.chiSquareThreshold(20), 45.315, 1e-3);
  EXPECT_NEAR(monitor.chiSquareThreshold(150), 209.26, 0.01 * 209.26);  // Wilson-Hilferty beyond the table
  EXPECT_NEAR(monitor.verticalFactor(), 3.2905, 1e-3);        // two-sided 99.9 %
  EXPECT_NEAR(monitor.horizontalFactor(), 3.7169, 1e-3);      // Rayleigh 99.9 %
}

TEST_F(IntegrityMonitorTest, FaultFreeFramesPassAndTheLevelsFollowTheCovariance) {
  int passed = 0;
  const int trials = 300;
  IntegrityResult last;
  for (int i = 0; i < trials; ++i) {
    last = evaluate(truth_, lightsSeenFrom(truth_, camera_, runway_, 0.3, &rng_));
    passed += last.integrity_ok;
  }
  EXPECT_GE(passed, trials * 98 / 100);
  EXPECT_EQ(last.visible_beacons, last.matched_beacons);
  EXPECT_GE(last.visible_beacons, 8);
  EXPECT_EQ(last.degrees_of_freedom, 2 * last.matched_beacons - 6);
  const IntegrityMonitor monitor(config_);
  // Residuals below the expected sigma do not shrink the levels below the covariance's.
  EXPECT_NEAR(last.horizontal_protection_level_m, monitor.horizontalFactor() * 2.0, 1e-9);
  EXPECT_NEAR(last.vertical_protection_level_m, monitor.verticalFactor() * 0.6, 1e-9);
}

TEST_F(IntegrityMonitorTest, ResidualsLargerThanExpectedInflateTheLevelsOrFailTheTest) {
  const std::vector<Eigen::Vector2d> noisy = lightsSeenFrom(truth_, camera_, runway_, 0.7, &rng_);
  const IntegrityResult r = evaluate(truth_, noisy);
  ASSERT_GT(r.chi_square, r.degrees_of_freedom);
  const double scale = std::sqrt(r.chi_square / r.degrees_of_freedom);
  EXPECT_NEAR(r.vertical_protection_level_m, IntegrityMonitor(config_).verticalFactor() * 0.6 * scale, 1e-9);
  const IntegrityResult bad = evaluate(truth_, lightsSeenFrom(truth_, camera_, runway_, 1.5, &rng_));
  EXPECT_FALSE(bad.integrity_ok);
  EXPECT_EQ(bad.verdict, IntegrityVerdict::kResidualsTooLarge);
}

// Far out a row's farthest beacons fall within a few pixels and the detector reports one light
// at their centroid: the test compares it with their mean projection, 2 degrees of freedom for
// the light, instead of failing on residuals of half their separation.
TEST_F(IntegrityMonitorTest, BeaconsMergedIntoOneLightAreTestedAsThatLight) {
  const test::TruthPose far = test::approachPose(0.0, 1000.0);
  const std::vector<Eigen::Vector2d> exact = lightsSeenFrom(far, camera_, runway_, 0.0, &rng_);
  std::vector<Eigen::Vector2d> merged;
  std::vector<bool> used(exact.size(), false);
  for (size_t i = 0; i < exact.size(); ++i) {
    if (used[i]) continue;
    Eigen::Vector2d sum = exact[i];
    int count = 1;
    for (size_t j = i + 1; j < exact.size(); ++j) {
      if (!used[j] && (exact[j] - exact[i]).norm() < kMatchRadiusPx) {
        used[j] = true;
        sum += exact[j];
        ++count;
      }
    }
    merged.push_back(sum / count);
  }
  ASSERT_LT(merged.size(), exact.size()) << "no beacons merge at 1000 m: the case is not exercised";
  const int beacons_merged = static_cast<int>(exact.size() - merged.size());
  std::normal_distribution<double> noise(0.0, 0.3);
  for (Eigen::Vector2d& light : merged) light += Eigen::Vector2d(noise(rng_), noise(rng_));

  const IntegrityResult r = evaluate(far, merged);
  EXPECT_TRUE(r.integrity_ok) << toString(r.verdict) << " chi2 " << r.chi_square << " of " << r.chi_square_threshold;
  EXPECT_EQ(r.matched_beacons, r.visible_beacons);
  EXPECT_EQ(r.degrees_of_freedom, 2 * (r.matched_beacons - beacons_merged) - 6);
  EXPECT_LT(r.rms_residual_px, 1.0);
}

// A wrong estimate (the filter locked a few metres off) no longer explains the lights.
TEST_F(IntegrityMonitorTest, AWrongEstimateLosesIntegrity) {
  const std::vector<Eigen::Vector2d> lights = lightsSeenFrom(truth_, camera_, runway_, 0.3, &rng_);
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0.0, 4.0, 0.0), Eigen::Vector3d(0.0, 0.0, 3.0),
                                        Eigen::Vector3d(60.0, 0.0, 0.0)}) {
    test::TruthPose wrong = truth_;
    wrong.position += offset;
    const IntegrityResult r = evaluate(wrong, lights);
    EXPECT_FALSE(r.integrity_ok) << "offset " << offset.transpose() << ": " << toString(r.verdict);
  }
  test::TruthPose yawed = truth_;
  yawed.yaw += degToRad(1.0);
  EXPECT_FALSE(evaluate(yawed, lights).integrity_ok);
}

// Dead beacons (half of the lights missing) and a frame that is all clutter.
TEST_F(IntegrityMonitorTest, MissingLightsAndClutterAreFlagged) {
  std::vector<Eigen::Vector2d> lights = lightsSeenFrom(truth_, camera_, runway_, 0.3, &rng_);
  std::vector<Eigen::Vector2d> half(lights.begin(), lights.begin() + static_cast<long>(lights.size() / 3));
  const IntegrityResult dead = evaluate(truth_, half);
  EXPECT_FALSE(dead.integrity_ok);
  EXPECT_EQ(dead.verdict, IntegrityVerdict::kLowMatchedFraction);

  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 512.0);
  std::vector<Eigen::Vector2d> clutter;
  for (int i = 0; i < 30; ++i) clutter.emplace_back(u(rng_), v(rng_));
  EXPECT_FALSE(evaluate(truth_, clutter).integrity_ok);

  EXPECT_EQ(evaluate(truth_, lights, false).verdict, IntegrityVerdict::kNotTracking);
  tracking_for_s_ = config_.min_tracking_s - 0.1;
  EXPECT_EQ(evaluate(truth_, lights).verdict, IntegrityVerdict::kSettling);
  tracking_for_s_ = config_.min_tracking_s;
  EXPECT_TRUE(evaluate(truth_, lights).integrity_ok);
  EXPECT_EQ(evaluate(truth_, {}).verdict, IntegrityVerdict::kTooFewMatched);
}

}  // namespace
}  // namespace beacon_landing
