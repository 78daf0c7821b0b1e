#include <gtest/gtest.h>

#include <random>

#include "beacon_landing/core/alias_monitor.hpp"
#include "synthetic_scene.hpp"

namespace beacon_landing {
namespace {

bool containsShift(const std::vector<Eigen::Vector2d>& shifts, double x, double y) {
  for (const Eigen::Vector2d& s : shifts)
    if ((s - Eigen::Vector2d(x, y)).norm() < 1e-6) return true;
  return false;
}

TEST(LayoutAliases, ARegularLayoutAliasesByWholeSpacingsAlongTheRows) {
  const std::vector<Eigen::Vector2d> aliases = findLayoutAliases(test::makeRunway().beacons, 1.0, 0.5, 6);
  ASSERT_EQ(aliases.size(), 6u);
  for (double spacings : {1.0, 2.0, 3.0}) {
    EXPECT_TRUE(containsShift(aliases, 100.0 * spacings, 0.0)) << spacings;
    EXPECT_TRUE(containsShift(aliases, -100.0 * spacings, 0.0)) << spacings;
  }
  // One spacing overlaps 14 of 16 beacons, the most of all: it comes first.
  EXPECT_NEAR(std::abs(aliases[0].x()), 100.0, 1e-9);
  // Swapping the rows (24 m across) maps only half of them: with a fraction of 0.6 it is none.
  EXPECT_FALSE(containsShift(findLayoutAliases(test::makeRunway().beacons, 1.0, 0.6, 100), 0.0, 24.0));
  EXPECT_TRUE(containsShift(findLayoutAliases(test::makeRunway().beacons, 1.0, 0.5, 100), 0.0, 24.0));
}

// The defaults watch the swap of the two rows too: in a strong crosswind one row may be all the
// camera sees, and the estimate may lock on the other (crosswind_strong seed 1, 24 m aside).
TEST(LayoutAliases, TheDefaultsWatchTheSwapOfTheRows) {
  const AliasConfig defaults;
  const std::vector<Eigen::Vector2d> aliases = findLayoutAliases(
      test::makeRunway().beacons, defaults.overlap_tolerance_m, defaults.min_overlap_fraction, defaults.max_aliases);
  EXPECT_TRUE(containsShift(aliases, 0.0, 24.0));
  EXPECT_TRUE(containsShift(aliases, 0.0, -24.0));
  EXPECT_TRUE(containsShift(aliases, 300.0, 0.0)) << "and every spacing it watched before";
}

TEST(LayoutAliases, SurveyErrorsWithinTheToleranceKeepTheAlias) {
  std::vector<Eigen::Vector2d> beacons = test::makeRunway().beacons;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> error(-0.3, 0.3);
  for (Eigen::Vector2d& b : beacons) b += Eigen::Vector2d(error(rng), error(rng));
  const std::vector<Eigen::Vector2d> aliases = findLayoutAliases(beacons, 1.0, 0.5, 2);
  ASSERT_EQ(aliases.size(), 2u);
  EXPECT_NEAR(std::abs(aliases[0].x()), 100.0, 0.3);  // the mean of the coinciding pairs' offsets
  EXPECT_NEAR(aliases[0].y(), 0.0, 0.3);
}

TEST(LayoutAliases, AnIrregularLayoutHasNone) {
  std::vector<Eigen::Vector2d> beacons;
  for (double x : {-100.0, -30.0, 90.0, 170.0, 330.0, 380.0, 510.0, 600.0}) beacons.emplace_back(x, 12.0);
  for (double x : {-80.0, 20.0, 60.0, 210.0, 290.0, 440.0, 470.0, 590.0}) beacons.emplace_back(x, -12.0);
  EXPECT_TRUE(findLayoutAliases(beacons, 1.0, 0.5, 6).empty());
}

/*! Frames of the synthetic approach as the monitor sees them: lights at the lit beacons'
 *  projections from the truth, the estimate at the truth. */
class AliasMonitorTest : public ::testing::Test {
 protected:
  AliasMonitorTest() {
    projection_.setBeacons(runway_.beacons);
    monitor_.configure(config_, runway_.beacons);
    field_.reserve(64);
  }

  /*! One frame at time \p t of the approach with only the beacons \p lit (all when empty), and
   *  lights at the ground points \p extra. */
  AliasAssessment frame(double t, const std::vector<bool>& lit = {}, const std::vector<Eigen::Vector2d>& extra = {},
                        double integrity_risk = 1e-3) {
    const test::TruthPose truth = test::approachPose(t);
    projection_.prepare(camera_, base_to_camera_, truth.roll, truth.pitch);
    std::vector<Eigen::Vector2d> projected;
    std::vector<bool> in_view;
    projection_.project(truth.position, truth.yaw, Eigen::Vector2d::Zero(), &projected, &in_view);
    std::normal_distribution<double> noise(0.0, 0.2);
    lights_.clear();
    for (size_t b = 0; b < projected.size(); ++b)
      if (in_view[b] && (lit.empty() || lit[b])) lights_.push_back(projected[b] + Eigen::Vector2d(noise(rng_), noise(rng_)));
    if (!extra.empty()) {
      BeaconLikelihood extra_projection;
      extra_projection.setBeacons(extra);
      extra_projection.prepare(camera_, base_to_camera_, truth.roll, truth.pitch);
      extra_projection.project(truth.position, truth.yaw, Eigen::Vector2d::Zero(), &projected, &in_view);
      for (size_t e = 0; e < projected.size(); ++e)
        if (in_view[e]) lights_.push_back(projected[e]);
    }
    field_.build(lights_, camera_.idealBoundsMin().x(), camera_.idealBoundsMin().y(), camera_.idealBoundsSize().x(),
                 camera_.idealBoundsSize().y(), 48.0);
    return monitor_.update(truth.position, truth.yaw, truth.roll, truth.pitch, Eigen::Vector2d::Zero(), camera_,
                           base_to_camera_, field_, 3.0, integrity_risk);
  }

  /*! All beacons but those at \p dead_x. */
  std::vector<bool> litExcept(double dead_x) const {
    std::vector<bool> lit;
    for (const Eigen::Vector2d& b : runway_.beacons) lit.push_back(std::abs(b.x() - dead_x) > 1.0);
    return lit;
  }

  /*! The evidence of the alias shifted by \p x m along the runway, as of the last frame. */
  double evidenceOfShift(double x) const {
    for (size_t k = 0; k < monitor_.aliases().size(); ++k)
      if (std::abs(monitor_.aliases()[k].x() - x) < 1e-6) return monitor_.evidence()[k];
    ADD_FAILURE() << "no alias shifted by " << x << " m";
    return 0.0;
  }

  AliasConfig config_;
  RunwayModel runway_ = test::makeRunway();
  CameraModel camera_ = test::makeCamera();
  Eigen::Isometry3d base_to_camera_ = test::makeBaseToCamera();
  BeaconLikelihood projection_;
  NearestLightField field_;
  AliasMonitor monitor_;
  std::vector<Eigen::Vector2d> lights_;
  std::mt19937 rng_{7};
};

TEST_F(AliasMonitorTest, TheRowsEndsRuleTheAliasesOut) {
  // Before any ground point has been looked at config_.min_looks times, nothing is ruled out:
  // K aliases and the estimate alike, the aliases keep K / (K + 1).
  const double aliases = static_cast<double>(monitor_.aliases().size());
  ASSERT_EQ(aliases, 8.0) << "+-1, +-2, +-3 spacings and the rows' swap";
  EXPECT_NEAR(frame(4.0).probability, aliases / (aliases + 1.0), 1e-9);  // 500 m out
  AliasAssessment a;
  for (int i = 1; i <= 25; ++i) a = frame(4.0 + 0.04 * i);
  // One spacing on, the pose puts the nearest pair on dark ground (two dead beacons); one
  // spacing back, it has no beacon for the nearest lit pair (two false lights). With every beacon
  // lit, two dark points cost nearly what a rate known to be 0.01 would charge (at most 3 times
  // less: the rate is uncertain).
  const double two_points = 2.0 * std::log(0.99 / 0.01);
  for (size_t k = 0; k < monitor_.aliases().size(); ++k) {
    const bool one_spacing = std::abs(std::abs(monitor_.aliases()[k].x()) - 100.0) < 1e-6;
    EXPECT_LE(monitor_.evidence()[k], -two_points + std::log(3.0)) << monitor_.aliases()[k].transpose();
    if (one_spacing) {
      EXPECT_GE(monitor_.evidence()[k], -two_points - 0.05) << monitor_.aliases()[k].transpose();
    }
  }
  EXPECT_LT(a.probability, 1e-3);  // ruled out at the integrity risk
  EXPECT_FALSE(a.not_ruled_out);
  EXPECT_EQ(a.spread.norm(), 0.0);
}

TEST_F(AliasMonitorTest, ARateTakenAsKnownChargesEachPointItsPrior) {
  // A prior worth a million points fixes the rate at dead_beacon_probability: each dark point
  // and each false light then costs log(0.99 / 0.01).
  config_.dead_beacon_prior_weight = 1e6;
  monitor_.configure(config_, runway_.beacons);
  for (int i = 0; i <= 25; ++i) frame(4.0 + 0.04 * i);
  const double two_points = 2.0 * std::log(0.99 / 0.01);
  for (double shift : {100.0, -100.0}) EXPECT_NEAR(evidenceOfShift(shift), -two_points, 1e-3) << shift;
}

TEST_F(AliasMonitorTest, WithAThirdOfTheBeaconsDarkTwoMoreDarkOnesAreNoProof) {
  // Five of the sixteen beacons dead (the faults scenario's 30 %), none at the rows' ends: the
  // pose one spacing on needs the same dark beacons and, beyond them, the nearest pair dark.
  // Where beacons fail that often, two more failures are no proof: that alias must be kept and
  // the covariance must reach it. A rate taken as 0.01 would rule it out at 1e-4.
  std::vector<bool> lit;
  for (const Eigen::Vector2d& b : runway_.beacons) {
    const bool dead = std::abs(b.x() - 100.0) < 1.0 || (std::abs(b.x()) < 1.0 && b.y() < 0.0) ||
                      (std::abs(b.x() - 200.0) < 1.0 && b.y() > 0.0) || (std::abs(b.x() - 300.0) < 1.0 && b.y() < 0.0);
    lit.push_back(!dead);
  }
  AliasAssessment a;
  for (int i = 0; i <= 25; ++i) a = frame(4.0 + 0.04 * i, lit);
  EXPECT_GT(evidenceOfShift(100.0), std::log(1e-3));  // above the integrity risk
  EXPECT_TRUE(a.not_ruled_out);
  EXPECT_GE(std::sqrt(a.spread(0, 0)), 100.0) << "the spread must reach the alias";

  config_.dead_beacon_prior_weight = 1e6;
  monitor_.configure(config_, runway_.beacons);
  for (int i = 0; i <= 25; ++i) frame(4.0 + 0.04 * i, lit);
  EXPECT_NEAR(evidenceOfShift(100.0), -2.0 * std::log(0.99 / 0.01), 0.01);
}

TEST_F(AliasMonitorTest, AliasesLightOneByOneButHeavyTogetherAreCovered) {
  // Every beacon lit: each alias keeps 1e-4 or less, together a few 1e-4. Against a risk above
  // the heaviest alias but below their sum, the heaviest must be covered, not all let go.
  AliasAssessment a;
  for (int i = 0; i <= 25; ++i) a = frame(4.0 + 0.04 * i);
  double heaviest = 0.0;
  for (double e : monitor_.evidence()) heaviest = std::max(heaviest, std::exp(e) * (1.0 - a.probability));
  ASSERT_LT(heaviest, 0.8 * a.probability) << "more than one alias must keep weight";
  const double risk = 0.5 * (heaviest + a.probability);
  const AliasAssessment together = frame(5.04, {}, {}, risk);  // the points' verdicts do not change
  EXPECT_NEAR(together.probability, a.probability, 1e-12);
  EXPECT_TRUE(together.not_ruled_out);
  EXPECT_GE(std::sqrt(together.spread(0, 0)), 100.0);
  double every_alias = 0.0;
  for (const Eigen::Vector2d& d : monitor_.aliases()) every_alias += d.squaredNorm();
  EXPECT_LT(together.spread.trace(), every_alias) << "the heaviest suffice; not every alias needs covering";
  const AliasAssessment within = frame(5.08, {}, {}, 1.01 * a.probability);
  EXPECT_FALSE(within.not_ruled_out);
  EXPECT_EQ(within.spread.norm(), 0.0);
}

TEST_F(AliasMonitorTest, TheEvidenceHoldsWhileTheRowsEndsAreOutOfSight) {
  // From 500 m down to 50 m: close in, the nearest pair is out of view and the far end merged,
  // so the frames cannot tell the aliases apart, but the ground points seen before still can.
  // The filter's own score would charge the truth for the pair out of view and favour the pose
  // one spacing back, which still sees it.
  for (double t = 4.0; t < 22.0; t += 0.04) {
    const AliasAssessment a = frame(t);
    if (t > 5.0) {
      ASSERT_LT(a.probability, 1e-3) << "at " << test::approachPose(t).position.x() << " m";
    }
  }
}

TEST_F(AliasMonitorTest, AGlintIsNoSteadyLightButAHotSpotIs) {
  // A light where the pose one spacing on puts its nearest beacon (x = -200 m, left row): in
  // two looks of 26 it is a glint, in every look a hot spot, and a hot spot there makes that pose
  // as likely as the estimate (one false light against one dead beacon).
  const std::vector<Eigen::Vector2d> spot{{-200.0, 12.0}};
  AliasAssessment glint, hot_spot;
  for (int i = 0; i <= 25; ++i) glint = frame(4.0 + 0.04 * i, {}, i % 13 == 0 ? spot : std::vector<Eigen::Vector2d>{});
  EXPECT_LT(glint.probability, 1e-3);
  EXPECT_FALSE(glint.not_ruled_out);
  monitor_.reset();
  for (int i = 0; i <= 25; ++i) hot_spot = frame(4.0 + 0.04 * i, {}, spot);
  EXPECT_GT(hot_spot.probability, 0.3);
  EXPECT_TRUE(hot_spot.not_ruled_out);
}

TEST_F(AliasMonitorTest, WithTheNearestPairDeadTheOneSpacingAliasIsNotRuledOut) {
  // The rows one spacing further on explain the lit beacons exactly: no estimator can tell the
  // two apart, and the covariance must cover both.
  AliasAssessment a;
  for (double t = 4.0; t < 8.0; t += 0.04) a = frame(t, litExcept(-100.0));
  EXPECT_GT(a.probability, 0.3);
  EXPECT_TRUE(a.not_ruled_out);
  EXPECT_GE(std::sqrt(a.spread(0, 0)), 100.0) << "the spread must reach the alias";
  EXPECT_LT(std::abs(a.spread(0, 1)), 1e-6);  // the aliases lie along the runway
}

TEST_F(AliasMonitorTest, ResetForgetsTheEvidence) {
  for (double t = 4.0; t < 5.0; t += 0.04) frame(t);
  monitor_.reset();
  for (double e : monitor_.evidence()) EXPECT_EQ(e, 0.0);
  EXPECT_GT(frame(5.0).probability, 1e-3);
}

TEST_F(AliasMonitorTest, DisabledWatchesNothing) {
  config_.enabled = false;
  monitor_.configure(config_, runway_.beacons);
  EXPECT_TRUE(monitor_.aliases().empty());
  const AliasAssessment a = frame(4.0, litExcept(-100.0));
  EXPECT_EQ(a.probability, 0.0);
  EXPECT_EQ(a.spread.norm(), 0.0);
}

}  // namespace
}  // namespace beacon_landing
