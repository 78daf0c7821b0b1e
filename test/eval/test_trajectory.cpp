// Truth interpolation and per-frame errors of the scorer.
#include <gtest/gtest.h>

#include "beacon_landing/eval/trajectory.hpp"
#include "scorer_fixtures.hpp"

namespace beacon_landing {
namespace eval {
namespace {

using fixtures::estimateAt;
using fixtures::truthAt;

double yawOf(const Eigen::Quaterniond& q) { return yawPitchRollFromRotation(q.toRotationMatrix()).yaw; }

TEST(TruthTrajectory, InterpolatesPositionLinearlyAndOrientationBySlerp) {
  const TruthTrajectory truth({truthAt(10.0, {0, 0, 0}, {0, 0, 0}),
                               truthAt(11.0, {10, -2, 4}, {0, 0, degToRad(90.0)})});
  const std::optional<TruthSample> quarter = truth.at(10.25);
  ASSERT_TRUE(quarter);
  EXPECT_DOUBLE_EQ(quarter->stamp, 10.25);
  EXPECT_NEAR((quarter->position - Eigen::Vector3d(2.5, -0.5, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(radToDeg(yawOf(quarter->orientation)), 22.5, 1e-9);
}

TEST(TruthTrajectory, EndpointsIncludedAndNothingExtrapolated) {
  const TruthTrajectory truth({truthAt(1.0, {1, 0, 0}), truthAt(2.0, {2, 0, 0})});
  EXPECT_FALSE(truth.at(0.999));
  EXPECT_FALSE(truth.at(2.001));
  ASSERT_TRUE(truth.at(1.0));
  ASSERT_TRUE(truth.at(2.0));
  EXPECT_DOUBLE_EQ(truth.at(1.0)->position.x(), 1.0);
  EXPECT_DOUBLE_EQ(truth.at(2.0)->position.x(), 2.0);
  EXPECT_FALSE(TruthTrajectory().at(1.0));
}

TEST(TruthTrajectory, SortsAndKeepsTheLastOfEqualStamps) {
  const TruthTrajectory truth(
      {truthAt(3.0, {3, 0, 0}), truthAt(1.0, {1, 0, 0}), truthAt(3.0, {30, 0, 0})});
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_DOUBLE_EQ(truth.samples().front().stamp, 1.0);
  EXPECT_DOUBLE_EQ(truth.samples().back().position.x(), 30.0);
  EXPECT_DOUBLE_EQ(truth.at(2.0)->position.x(), 15.5);
}

TEST(TruthTrajectory, SlerpTakesTheShortWayAcrossTheYawWrap) {
  const TruthTrajectory truth({truthAt(0.0, {0, 0, 0}, {0, 0, degToRad(170.0)}),
                               truthAt(1.0, {0, 0, 0}, {0, 0, degToRad(-170.0)})});
  EXPECT_NEAR(std::abs(radToDeg(yawOf(truth.at(0.5)->orientation))), 180.0, 1e-9);
}

TEST(ScoreFrame, ErrorsAreEstimateMinusTruth) {
  const Eigen::Vector3d true_attitude(0.02, -0.05, 0.1);
  const Eigen::Vector3d attitude_offset(degToRad(0.3), degToRad(-0.4), degToRad(2.0));
  const TruthTrajectory truth({truthAt(0.0, {-60, 80, 5}, true_attitude)});
  const EstimateSample estimate = estimateAt(0.0, {-59, 82, 3}, true_attitude + attitude_offset);

  const std::optional<FrameError> error = scoreFrame(estimate, truth);
  ASSERT_TRUE(error);
  EXPECT_NEAR((error->position_error_m - Eigen::Vector3d(1, 2, -2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((error->attitude_error_rad - attitude_offset).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(error->true_distance_m, 100.0);
  EXPECT_NEAR(error->horizontalError(), std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(error->verticalError(), 2.0, 1e-12);
}

TEST(ScoreFrame, YawErrorIsWrapped) {
  const TruthTrajectory truth({truthAt(0.0, {0, 0, 0}, {0, 0, degToRad(179.0)})});
  const std::optional<FrameError> error =
      scoreFrame(estimateAt(0.0, {0, 0, 0}, {0, 0, degToRad(-179.0)}), truth);
  ASSERT_TRUE(error);
  EXPECT_NEAR(radToDeg(error->attitude_error_rad.z()), 2.0, 1e-9);
}

TEST(Associate, DropsEstimatesOutsideTheTruthSpanAndSortsByStamp) {
  const TruthTrajectory truth({truthAt(1.0, {0, 0, 0}), truthAt(3.0, {20, 0, 0})});
  const std::vector<ScoredFrame> scored = associate(
      {estimateAt(2.5, {15, 0, 0}), estimateAt(0.5, {0, 0, 0}), estimateAt(2.0, {11, 0, 0}),
       estimateAt(3.5, {0, 0, 0})},
      truth);
  ASSERT_EQ(scored.size(), 2u);
  EXPECT_DOUBLE_EQ(scored[0].estimate.result.stamp, 2.0);
  EXPECT_NEAR(scored[0].error.position_error_m.x(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(scored[1].estimate.result.stamp, 2.5);
  EXPECT_NEAR(scored[1].error.position_error_m.x(), 0.0, 1e-12);
}

}  // namespace
}  // namespace eval
}  // namespace beacon_landing
