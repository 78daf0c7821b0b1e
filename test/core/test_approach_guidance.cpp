#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "beacon_landing/core/approach_guidance.hpp"
#include "beacon_landing/core/geometry.hpp"

namespace beacon_landing {
namespace {

TEST(ApproachGuidance, OnTheGlidePathAndCentrelineEverythingIsZero) {
  GuidanceConfig config;
  config.glide_slope_deg = 3.0;
  config.aim_point_x_m = 100.0;
  const double distance = 900.0;  // before the aim point
  const Eigen::Vector3d on_path(100.0 - distance, 0.0, distance * std::tan(degToRad(3.0)));
  const GuidanceResult g = computeApproachGuidance(config, on_path, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(g.along_track_distance_m, distance - 100.0, 1e-9);
  EXPECT_NEAR(g.lateral_deviation_m, 0.0, 1e-12);
  EXPECT_NEAR(g.height_above_glide_path_m, 0.0, 1e-9);
  EXPECT_NEAR(g.glide_path_height_m, on_path.z(), 1e-9);
  ASSERT_TRUE(g.angular_valid);
  EXPECT_NEAR(g.glide_slope_deviation_deg, 0.0, 1e-9);
  EXPECT_NEAR(g.localizer_deviation_deg, 0.0, 1e-12);
}

TEST(ApproachGuidance, DeviationsHaveTheDocumentedSigns) {
  GuidanceConfig config;
  config.localizer_x_m = 1200.0;
  // 500 m before the landing point, 10 m left, 5 m above the 3 degree path.
  const double path_height = 500.0 * std::tan(degToRad(3.0));
  const Eigen::Vector3d p(-500.0, 10.0, path_height + 5.0);
  const GuidanceResult g = computeApproachGuidance(config, p, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(g.along_track_distance_m, 500.0, 1e-9);
  EXPECT_NEAR(g.lateral_deviation_m, 10.0, 1e-12);
  EXPECT_NEAR(g.height_above_glide_path_m, 5.0, 1e-9);
  EXPECT_NEAR(g.glide_slope_deviation_deg, radToDeg(std::atan2(path_height + 5.0, 500.0)) - 3.0, 1e-9);
  EXPECT_GT(g.glide_slope_deviation_deg, 0.0);
  EXPECT_NEAR(g.localizer_deviation_deg, radToDeg(std::atan2(10.0, 1700.0)), 1e-9);
}

TEST(ApproachGuidance, AngularDeviationsAreInvalidNearAndPastTheAimPoint) {
  GuidanceConfig config;
  config.min_angular_range_m = 30.0;
  EXPECT_FALSE(computeApproachGuidance(config, {-10.0, 0.0, 1.0}, Eigen::Matrix3d::Identity()).angular_valid);
  EXPECT_FALSE(computeApproachGuidance(config, {200.0, 0.0, 0.0}, Eigen::Matrix3d::Identity()).angular_valid);
  EXPECT_TRUE(computeApproachGuidance(config, {-40.0, 0.0, 2.0}, Eigen::Matrix3d::Identity()).angular_valid);
}

// The first-order sigmas must agree with the spread of the quantities over samples of the
// position drawn from the covariance (small enough for the linearisation to hold).
TEST(ApproachGuidance, SigmasMatchMonteCarloPropagation) {
  GuidanceConfig config;
  const Eigen::Vector3d mean(-400.0, 3.0, 25.0);
  Eigen::Matrix3d covariance;
  covariance << 4.0, 0.5, 1.2, 0.5, 1.0, 0.1, 1.2, 0.1, 0.8;
  const GuidanceResult g = computeApproachGuidance(config, mean, covariance);
  const Eigen::Matrix3d l = covariance.llt().matrixL();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  const int n = 20000;
  double sum[5] = {}, sum2[5] = {};
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = mean + l * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    const GuidanceResult s = computeApproachGuidance(config, p, covariance);
    const double values[5] = {s.along_track_distance_m, s.lateral_deviation_m, s.height_above_glide_path_m,
                              s.glide_slope_deviation_deg, s.localizer_deviation_deg};
    for (int k = 0; k < 5; ++k) {
      sum[k] += values[k];
      sum2[k] += values[k] * values[k];
    }
  }
  const double predicted[5] = {g.along_track_sigma_m, g.lateral_sigma_m, g.height_above_glide_path_sigma_m,
                               g.glide_slope_deviation_sigma_deg, g.localizer_deviation_sigma_deg};
  for (int k = 0; k < 5; ++k) {
    const double mean_k = sum[k] / n;
    const double sigma = std::sqrt(sum2[k] / n - mean_k * mean_k);
    EXPECT_NEAR(sigma, predicted[k], 0.03 * predicted[k]) << "quantity " << k;
  }
  // The height above a 3 degree path mixes in the along-track error: larger than sigma z alone.
  EXPECT_GT(g.height_above_glide_path_sigma_m, std::sqrt(covariance(2, 2)));
}

TEST(GuidanceConfig, RejectsOutOfRangeValuesByName) {
  GuidanceConfig config;
  std::string error;
  EXPECT_TRUE(config.validate(&error)) << error;
  config.glide_slope_deg = 0.0;
  EXPECT_FALSE(config.validate(&error));
  EXPECT_NE(error.find("guidance/glide_slope_deg"), std::string::npos) << error;
  config = GuidanceConfig();
  config.localizer_x_m = config.aim_point_x_m - 1.0;
  EXPECT_FALSE(config.validate(&error));
  EXPECT_NE(error.find("guidance/localizer_x_m"), std::string::npos) << error;
}

}  // namespace
}  // namespace beacon_landing
