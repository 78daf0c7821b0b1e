#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "beacon_landing/core/landing_estimator.hpp"
#include "synthetic_scene.hpp"

using namespace beacon_landing;

namespace {

constexpr double kStartDistance = 600.0;

EstimatorConfig makeConfig(const test::TruthPose& start, const Eigen::Vector4d& prior_error) {
  EstimatorConfig c;
  c.runway = test::makeRunway();
  c.prior.x = start.position.x() + prior_error(0);
  c.prior.y = start.position.y() + prior_error(1);
  c.prior.z = start.position.z() + prior_error(2);
  c.prior.yaw_rad = start.yaw + prior_error(3);
  c.prior.sigma_xy = 100.0;
  c.prior.sigma_z = 10.0;
  c.prior.sigma_yaw_rad = degToRad(5.0);
  return c;
}

/*! Feeds the estimator a synthetic approach and records the position error per frame. */
struct ApproachRun {
  std::vector<double> stamps, position_errors, yaw_errors, sigmas, pitch_errors;
  std::vector<double> along_errors, along_sigmas, alias_probabilities, height_sigmas;
  std::vector<EstimatorState> states;
  std::vector<IntegrityVerdict> integrity_verdicts;
};

ApproachRun flyApproach(LandingEstimator* estimator, const CameraModel& camera, double duration,
                        double yaw_bias = degToRad(4.0), double blackout_from = -1.0, double blackout_to = -1.0,
                        double pitch_bias = 0.0, const RunwayModel* lit_beacons = nullptr, bool altimeter = true,
                        double altimeter_offset_m = 0.0, double altimeter_offset_from_s = 0.0) {
  const Eigen::Isometry3d base_to_camera = test::makeBaseToCamera();
  std::string error;
  EXPECT_TRUE(estimator->setCamera(camera, base_to_camera, &error)) << error;
  const RunwayModel runway = lit_beacons != nullptr ? *lit_beacons : estimator->config().runway;
  const Eigen::Matrix3d enu_from_runway = enuToRunwayRotation(runway.azimuth_rad).transpose();
  std::mt19937 rng(11);
  ApproachRun run;
  const double t0 = 100.0;
  int imu_tick = 0;
  for (double t = 0.0; t < duration; t += 0.04) {
    // IMU at 100 Hz up to the frame, with a constant heading bias the filter must not inherit.
    for (; imu_tick * 0.01 <= t + 1e-9; ++imu_tick) {
      const test::TruthPose p = test::approachPose(imu_tick * 0.01, kStartDistance);
      ImuSample s;
      s.stamp = t0 + imu_tick * 0.01;
      s.orientation_enu_base = Eigen::Quaterniond(
          enu_from_runway * rotationFromYawPitchRoll(p.yaw + yaw_bias, p.pitch + pitch_bias, p.roll));
      estimator->addImu(s);
    }
    const test::TruthPose truth = test::approachPose(t, kStartDistance);
    RangeSample range;
    range.stamp = t0 + t;
    range.base_to_sensor.linear() = Eigen::AngleAxisd(degToRad(90.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const Eigen::Vector3d axis = truth.rotation() * range.base_to_sensor.linear() * Eigen::Vector3d::UnitX();
    range.range = truth.position.z() / -axis.z() + (t >= altimeter_offset_from_s ? altimeter_offset_m : 0.0);
    if (altimeter) estimator->addRange(range);

    const bool dark = t >= blackout_from && t < blackout_to;
    cv::Mat image = dark ? cv::Mat(camera.height(), camera.width(), CV_8UC1, cv::Scalar(20))
                         : test::renderDots(camera, base_to_camera, runway, truth, &rng);
    GreyImageView view{image.data, image.cols, image.rows, image.step, 8, t0 + t};
    FrameResult result;
    EXPECT_EQ(estimator->processImage(view, &result), InputVerdict::kAccepted);
    run.stamps.push_back(t);
    run.position_errors.push_back((result.pose.position - truth.position).norm());
    const double yaw = yawPitchRollFromRotation(result.pose.orientation.toRotationMatrix()).yaw;
    run.yaw_errors.push_back(std::abs(wrapAngle(yaw - truth.yaw)));
    run.sigmas.push_back(std::sqrt(result.pose.covariance.topLeftCorner<3, 3>().trace()));
    run.states.push_back(result.state);
    run.along_errors.push_back(result.pose.position.x() - truth.position.x());
    run.along_sigmas.push_back(std::sqrt(result.pose.covariance(0, 0)));
    run.height_sigmas.push_back(std::sqrt(result.pose.covariance(2, 2)));
    run.alias_probabilities.push_back(result.alias_probability);
    run.integrity_verdicts.push_back(result.integrity.verdict);
    run.pitch_errors.push_back(
        std::abs(yawPitchRollFromRotation(result.pose.orientation.toRotationMatrix()).pitch - truth.pitch));
    if (std::getenv("BEACON_LANDING_TEST_VERBOSE")) {
      std::printf("t=%.2f err=%.2f along=%.2f yaw=%.3f pitch=%.3f sigma=%.2f state=%s ess=%.0f vis=%d match=%d alias=%.3g\n", t,
                  run.position_errors.back(), result.pose.position.x() - truth.position.x(),
                  radToDeg(run.yaw_errors.back()),
                  radToDeg(run.pitch_errors.back()), run.sigmas.back(),
                  toString(result.state), result.effective_sample_size, result.visible_beacons,
                  result.matched_beacons, result.alias_probability);
    }
  }
  return run;
}

}  // namespace

TEST(LandingEstimator, ConvergesFromTheInsPriorAndTracksToTouchdown) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  LandingEstimator estimator(makeConfig(start, Eigen::Vector4d(70.0, -50.0, 6.0, degToRad(3.0))));
  const ApproachRun run = flyApproach(&estimator, test::makeCamera(true), 23.0);
  double worst_after_5s = 0.0, worst_last_2s = 0.0, worst_yaw_last_2s = 0.0;
  for (size_t i = 0; i < run.stamps.size(); ++i) {
    if (run.stamps[i] > 5.0) worst_after_5s = std::max(worst_after_5s, run.position_errors[i]);
    if (run.stamps[i] > 21.0) {
      worst_last_2s = std::max(worst_last_2s, run.position_errors[i]);
      worst_yaw_last_2s = std::max(worst_yaw_last_2s, run.yaw_errors[i]);
      EXPECT_EQ(run.states[i], EstimatorState::kTracking);
    }
  }
  EXPECT_LT(run.position_errors.front(), 200.0);
  EXPECT_LT(worst_after_5s, 5.0);
  // All beacons lit: the rows' ends rule the layout's aliases out (at the integrity risk) within
  // a second of the lock.
  for (size_t i = 0; i < run.stamps.size(); ++i) {
    if (run.stamps[i] > 6.0) {
      EXPECT_LT(run.alias_probabilities[i], 1e-3) << "at t = " << run.stamps[i];
    }
  }
  EXPECT_LT(worst_last_2s, 0.5);
  EXPECT_LT(radToDeg(worst_yaw_last_2s), 0.5);
}

TEST(LandingEstimator, ReportsTheOneSpacingAliasWhenTheNearestPairIsDead) {
  // Without the nearest pair the rows one spacing further on fit the lights as well as the
  // truth (the far end, where that pose has its extra pair, is unresolved). Which is likelier
  // depends on how often beacons fail: told that they do, the estimator must cover the other
  // pose with its covariance and withhold integrity, whichever the cloud settles on.
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  EstimatorConfig config = makeConfig(start, Eigen::Vector4d(20.0, 10.0, 2.0, degToRad(1.0)));
  config.alias.dead_beacon_probability = 0.3;
  LandingEstimator estimator(config);
  RunwayModel lit = estimator.config().runway;
  lit.beacons.erase(std::remove_if(lit.beacons.begin(), lit.beacons.end(),
                                   [](const Eigen::Vector2d& b) { return b.x() < -50.0; }),
                    lit.beacons.end());
  const ApproachRun run = flyApproach(&estimator, test::makeCamera(false), 10.0, degToRad(2.0), -1.0, -1.0, 0.0, &lit);
  int tracked = 0;
  for (size_t i = 0; i < run.stamps.size(); ++i) {
    if (run.states[i] != EstimatorState::kTracking || run.stamps[i] < 4.0) continue;
    ++tracked;
    EXPECT_GT(run.alias_probabilities[i], 1e-3) << "at t = " << run.stamps[i];
    EXPECT_LT(std::abs(run.along_errors[i]), 3.0 * run.along_sigmas[i]) << "at t = " << run.stamps[i];
    EXPECT_GE(run.along_sigmas[i], 100.0) << "at t = " << run.stamps[i];
    // Integrity is withheld from the start, SETTLING for its first integrity/min_tracking_s.
    if (run.stamps[i] > 6.0) {
      EXPECT_EQ(run.integrity_verdicts[i], IntegrityVerdict::kAliasNotRuledOut) << "at t = " << run.stamps[i];
    }
  }
  EXPECT_GT(tracked, 100);
}

TEST(LandingEstimator, WithoutTheAltimeterAnAliasWidensTheHeightToo) {
  // The nearest pair dead, as above. Seen from one spacing further back at the same angles, the
  // beacons stand as they would from a proportionally different height: with no altimeter to
  // say which, the height sigma must cover the alias' shift times the depression angle.
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  EstimatorConfig config = makeConfig(start, Eigen::Vector4d(20.0, 10.0, 2.0, degToRad(1.0)));
  config.alias.dead_beacon_probability = 0.3;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  const double beacon_count = static_cast<double>(config.runway.beacons.size());
  for (const Eigen::Vector2d& b : config.runway.beacons) centre += b / beacon_count;
  RunwayModel lit = config.runway;
  lit.beacons.erase(std::remove_if(lit.beacons.begin(), lit.beacons.end(),
                                   [](const Eigen::Vector2d& b) { return b.x() < -50.0; }),
                    lit.beacons.end());
  for (bool altimeter : {true, false}) {
    LandingEstimator estimator(config);
    const ApproachRun run =
        flyApproach(&estimator, test::makeCamera(false), 6.0, degToRad(2.0), -1.0, -1.0, 0.0, &lit, altimeter);
    int covered = 0;
    for (size_t i = 0; i < run.stamps.size(); ++i) {
      if (run.states[i] != EstimatorState::kTracking || run.stamps[i] < 4.0 || run.alias_probabilities[i] < 1e-3)
        continue;
      const test::TruthPose truth = test::approachPose(run.stamps[i], kStartDistance);
      const double depression = truth.position.z() / (truth.position.head<2>() - centre).norm();
      // The alias one spacing (100 m) on, whose share of the along-runway sigma is at least that.
      const double alias_height = depression * 100.0;
      if (altimeter)
        EXPECT_LT(run.height_sigmas[i], 0.5 * alias_height) << "at t = " << run.stamps[i];
      else
        EXPECT_GE(run.height_sigmas[i], alias_height) << "at t = " << run.stamps[i];
      ++covered;
    }
    EXPECT_GT(covered, 30) << (altimeter ? "with" : "without") << " the altimeter";
  }
}

TEST(LandingEstimator, AnAltimeterThatKeepsDisagreeingWidensTheHeight) {
  // Locked on the truth, the beacons hold the estimate there while from 2.5 s on every reading
  // says 12 m more: each is an outlier to the filter and the fit, and either the sensor or the
  // lock is wrong. A second of them must leave the height sigma at the disagreement; honest
  // readings leave it small.
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  for (double offset : {0.0, 12.0}) {
    LandingEstimator estimator(makeConfig(start, Eigen::Vector4d(20.0, 10.0, 2.0, degToRad(1.0))));
    const ApproachRun run = flyApproach(&estimator, test::makeCamera(false), 6.0, degToRad(2.0), -1.0, -1.0, 0.0,
                                        nullptr, true, offset, 2.5);
    int checked = 0;
    for (size_t i = 0; i < run.stamps.size(); ++i) {
      if (run.states[i] != EstimatorState::kTracking || run.stamps[i] < 4.0) continue;
      EXPECT_LT(run.position_errors[i], 3.0) << "the beacons hold the estimate, at t = " << run.stamps[i];
      if (offset > 0.0)
        EXPECT_GE(run.height_sigmas[i], 0.9 * offset) << "at t = " << run.stamps[i];
      else
        EXPECT_LT(run.height_sigmas[i], 1.0) << "at t = " << run.stamps[i];
      ++checked;
    }
    EXPECT_GT(checked, 40) << "offset " << offset;
  }
}

TEST(LandingEstimator, TheLightsCorrectTheImusPitchError) {
  // A 0.4 deg pitch error moves every beacon by 6 px. The particles carry the IMU's attitude
  // error, so the published pitch must come from the lights, not from the IMU.
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  LandingEstimator estimator(makeConfig(start, Eigen::Vector4d(30.0, -20.0, 3.0, degToRad(2.0))));
  const double pitch_bias = degToRad(0.4);
  const ApproachRun run = flyApproach(&estimator, test::makeCamera(true), 20.0, degToRad(2.0), -1.0, -1.0, pitch_bias);
  double worst_pitch = 0.0;
  for (size_t i = 0; i < run.stamps.size(); ++i) {
    if (run.stamps[i] < 6.0) continue;
    EXPECT_EQ(run.states[i], EstimatorState::kTracking) << "at t = " << run.stamps[i];
    worst_pitch = std::max(worst_pitch, run.pitch_errors[i]);
  }
  EXPECT_LT(radToDeg(worst_pitch), 0.5 * radToDeg(pitch_bias)) << "the published pitch must beat the IMU's";
}

// An INS prior that claims 5 m while it is 50 m off to the side: with the gate open the lights
// are found and tracked at once; with it, a pose ten sigmas from the prior is not (nor the
// lateral alias that puts one row of beacons onto the other, 24 m from the truth).
TEST(LandingEstimator, AcquiresFarOutWithTheImusPitchTwoSigmasOff) {
  // 600 m out a 1 deg pitch error (twice filter/attitude_sigma_deg) moves a pose cast from two
  // lights tens of metres along the line of sight. Eight of the sixteen beacons lit, as far out
  // where the detector finds some of them: the hypotheses cast at several pitches put the
  // cloud within 5 m from the first frames on (cast at the cloud's pitch alone: 1.2 s and
  // 1.4 s).
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  for (double pitch_bias_deg : {1.0, -1.0}) {
    LandingEstimator estimator(makeConfig(start, Eigen::Vector4d(60.0, 80.0, 5.0, degToRad(2.0))));
    RunwayModel lit = estimator.config().runway;
    lit.beacons = {lit.beacons[0], lit.beacons[3],  lit.beacons[4],  lit.beacons[7],
                   lit.beacons[8], lit.beacons[11], lit.beacons[12], lit.beacons[15]};
    const ApproachRun run = flyApproach(&estimator, test::makeCamera(false), 4.0, degToRad(2.0), -1.0, -1.0,
                                        degToRad(pitch_bias_deg), &lit);
    double converged_at = -1.0;  // error below 5 m from here to the end
    for (size_t i = 0; i < run.stamps.size(); ++i) {
      if (run.position_errors[i] >= 5.0)
        converged_at = -1.0;
      else if (converged_at < 0.0)
        converged_at = run.stamps[i];
    }
    EXPECT_GE(converged_at, 0.0) << "pitch error " << pitch_bias_deg << " deg: not within 5 m at the end";
    EXPECT_LT(converged_at, 0.6) << "pitch error " << pitch_bias_deg << " deg";
    EXPECT_EQ(run.states.back(), EstimatorState::kTracking) << "pitch error " << pitch_bias_deg << " deg";
  }
}

TEST(LandingEstimator, DoesNotTrackAPoseThePriorRulesOut) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  auto firstTracking = [&](double gate_sigmas) {
    EstimatorConfig config = makeConfig(start, Eigen::Vector4d(0.0, 50.0, 1.0, degToRad(0.5)));
    config.prior.sigma_xy = 5.0;
    // The prior's sigmas grow slowly: 3 sigma stay under 18 m for the 6 s of the run.
    config.filter.initial_track_sigma_deg = 1.0;
    config.filter.initial_speed_sigma_mps = 0.5;
    config.filter.prior_gate_sigmas = gate_sigmas;
    LandingEstimator estimator(config);
    const ApproachRun run = flyApproach(&estimator, test::makeCamera(false), 6.0, 0.0);
    for (size_t i = 0; i < run.stamps.size(); ++i)
      if (run.states[i] == EstimatorState::kTracking) return run.stamps[i];
    return 1e9;
  };
  EXPECT_LT(firstTracking(1e6), 2.0);
  EXPECT_EQ(firstTracking(3.0), 1e9);
}

TEST(LandingEstimator, DeclaresLostInABlackoutAndRecovers) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  LandingEstimator estimator(makeConfig(start, Eigen::Vector4d(20.0, 10.0, 2.0, degToRad(1.0))));
  const ApproachRun run = flyApproach(&estimator, test::makeCamera(false), 16.0, degToRad(2.0), 8.0, 10.5);
  bool lost_in_blackout = false, tracking_after = false;
  double sigma_before = 0.0, sigma_late_blackout = 0.0;
  for (size_t i = 0; i < run.stamps.size(); ++i) {
    const double t = run.stamps[i];
    if (t > 7.5 && t < 8.0) sigma_before = run.sigmas[i];
    // The blackout's first second, still tracking: the smoother coasts on the IMU.
    if (t >= 8.0 && t < 9.0 && run.states[i] == EstimatorState::kTracking) {
      EXPECT_LT(run.position_errors[i], 0.3) << "at t = " << t;
    }
    if (t > 10.0 && t < 10.5) {
      lost_in_blackout |= run.states[i] == EstimatorState::kLost;
      sigma_late_blackout = run.sigmas[i];
    }
    if (t > 13.5) {
      tracking_after |= run.states[i] == EstimatorState::kTracking;
      EXPECT_LT(run.position_errors[i], 2.0) << "at t = " << t;
    }
  }
  EXPECT_TRUE(lost_in_blackout);
  EXPECT_TRUE(tracking_after);
  EXPECT_GT(sigma_late_blackout, sigma_before) << "coasting must grow the covariance";
}

TEST(LandingEstimator, RejectsFramesItCannotUse) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  LandingEstimator estimator(makeConfig(start, Eigen::Vector4d::Zero()));
  cv::Mat image(512, 640, CV_8UC1, cv::Scalar(0));
  GreyImageView view{image.data, image.cols, image.rows, image.step, 8, 10.0};
  FrameResult result;
  EXPECT_EQ(estimator.processImage(view, &result), InputVerdict::kNoCamera);
  std::string error;
  ASSERT_TRUE(estimator.setCamera(test::makeCamera(false), test::makeBaseToCamera(), &error)) << error;
  EXPECT_EQ(estimator.processImage(view, &result), InputVerdict::kNoImu);
  ImuSample imu;
  imu.stamp = 10.0;
  EXPECT_EQ(estimator.addImu(imu), InputVerdict::kAccepted);
  EXPECT_EQ(estimator.addImu(imu), InputVerdict::kStale);
  EXPECT_EQ(estimator.processImage(view, &result), InputVerdict::kAccepted);
  EXPECT_EQ(estimator.processImage(view, &result), InputVerdict::kStale);
  GreyImageView small = view;
  small.width = 320;
  small.stamp = 10.04;
  EXPECT_EQ(estimator.processImage(small, &result), InputVerdict::kBadImage);
}

TEST(LandingEstimator, RefusesACameraSmallerThanTheDetectorWindow) {
  const test::TruthPose start = test::approachPose(0.0, kStartDistance);
  EstimatorConfig config = makeConfig(start, Eigen::Vector4d::Zero());
  config.detector.window_px = 300;
  LandingEstimator estimator(config);
  std::string error;
  EXPECT_FALSE(estimator.setCamera(test::makeCamera(false, 320, 256), test::makeBaseToCamera(), &error));
  EXPECT_NE(error.find("detector/window_px"), std::string::npos) << error;
  EXPECT_FALSE(estimator.hasCamera());
  EXPECT_TRUE(estimator.setCamera(test::makeCamera(false, 640, 512), test::makeBaseToCamera(), &error)) << error;
  EXPECT_TRUE(estimator.hasCamera());
}

TEST(EstimatorConfig, ValidateNamesTheBadParameter) {
  EstimatorConfig c;
  std::string error;
  EXPECT_FALSE(c.validate(&error));  // no beacons
  EXPECT_NE(error.find("runway/beacons"), std::string::npos);
  c.runway = test::makeRunway();
  EXPECT_TRUE(c.validate(&error)) << error;
  c.filter.particle_count = -5;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("filter/particle_count"), std::string::npos);
  c.filter.particle_count = 2000;
  c.filter.robust_p_px = std::nan("");
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("filter/robust_p_px"), std::string::npos);
}
