#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "beacon_landing/core/geometry.hpp"
#include "beacon_landing/eval/cramer_rao.hpp"

namespace beacon_landing {
namespace eval {
namespace {

CameraModel pinhole() {
  Eigen::Matrix3d k;
  k << 900, 0, 319.5, 0, 900, 255.5, 0, 0, 1;
  CameraModel camera;
  std::string error;
  EXPECT_TRUE(CameraModel::create(640, 512, k, DistortionModel::kNone, {}, &camera, &error)) << error;
  return camera;
}

/*! Optical frame looking straight down from the base (z_optical = -z_base). */
Eigen::Isometry3d nadirCamera() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return t;
}

/*! The simulator's forward camera: optical axes in a level x-forward base, looking 5 deg down. */
Eigen::Isometry3d forwardCamera() {
  Eigen::Matrix3d body_from_optical;
  body_from_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationFromYawPitchRoll(0.0, degToRad(5.0), 0.0) * body_from_optical;
  t.translation() = Eigen::Vector3d(1.0, 0.0, 0.1);
  return t;
}

std::vector<Eigen::Vector3d> defaultLayout() {
  std::vector<Eigen::Vector3d> beacons;
  for (double x = -100; x <= 600; x += 100) {
    beacons.emplace_back(x, 12, 0);
    beacons.emplace_back(x, -12, 0);
  }
  return beacons;
}

CramerRaoOptions options(double sigma_px, double attitude_prior_rad) {
  CramerRaoOptions o;
  o.centroid_sigma_px = sigma_px;
  o.attitude_prior_sigma_rad = attitude_prior_rad;
  return o;
}

const double kFree = std::numeric_limits<double>::infinity();

// Nadir camera at height h over four beacons at distance a on the axes, attitude known: the
// information is diagonal by symmetry, F_xx = F_yy = 4 f^2 / (h sigma)^2 and
// F_zz = 4 f^2 a^2 / (h^2 sigma)^2, so the bound is sigma h / (2 f) * sqrt(2 + h^2 / a^2).
TEST(CramerRao, NadirCrossMatchesTheHandComputedBound) {
  const double h = 100.0, a = 20.0, f = 900.0, sigma = 0.25;
  const std::vector<Eigen::Vector3d> beacons = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}};
  const CramerRaoBound bound = cramerRaoBound(pinhole(), nadirCamera(), Eigen::Vector3d(0, 0, h),
                                              Eigen::Quaterniond::Identity(), beacons, options(sigma, 0.0));
  ASSERT_EQ(bound.beacons_used, 4);
  ASSERT_TRUE(bound.position_m);
  EXPECT_NEAR(*bound.position_m, sigma * h / (2 * f) * std::sqrt(2 + h * h / (a * a)), 1e-6);
  EXPECT_NEAR(bound.covariance(0, 0), std::pow(sigma * h / (2 * f), 2), 1e-9);
  EXPECT_NEAR(bound.covariance(2, 2), std::pow(sigma * h * h / (2 * f * a), 2), 1e-7);
  EXPECT_NEAR(bound.covariance(0, 2), 0.0, 1e-9);
}

TEST(CramerRao, ScalesLinearlyWithSigma) {
  const Eigen::Vector3d position(-500, 3, 26);
  for (double prior : {0.0, kFree}) {
    const CramerRaoBound one = cramerRaoBound(pinhole(), forwardCamera(), position, Eigen::Quaterniond::Identity(),
                                              defaultLayout(), options(0.1, prior));
    const CramerRaoBound two = cramerRaoBound(pinhole(), forwardCamera(), position, Eigen::Quaterniond::Identity(),
                                              defaultLayout(), options(0.2, prior));
    ASSERT_TRUE(one.position_m && two.position_m);
    EXPECT_NEAR(*two.position_m / *one.position_m, 2.0, 1e-9) << "prior " << prior;
  }
}

TEST(CramerRao, MoreBeaconsGiveASmallerBound) {
  const Eigen::Vector3d position(-300, 0, 16);
  std::vector<Eigen::Vector3d> beacons = defaultLayout();
  std::vector<Eigen::Vector3d> fewer(beacons.begin(), beacons.begin() + 8);
  const CramerRaoOptions o = options(0.1, degToRad(0.5));
  const CramerRaoBound all = cramerRaoBound(pinhole(), forwardCamera(), position, Eigen::Quaterniond::Identity(), beacons, o);
  const CramerRaoBound part = cramerRaoBound(pinhole(), forwardCamera(), position, Eigen::Quaterniond::Identity(), fewer, o);
  ASSERT_TRUE(all.position_m && part.position_m);
  EXPECT_EQ(all.beacons_used, 16);
  EXPECT_EQ(part.beacons_used, 8);
  EXPECT_LT(*all.position_m, *part.position_m);
}

TEST(CramerRao, DoublingTheRangeRaisesTheBound) {
  const CramerRaoOptions o = options(0.1, degToRad(0.5));
  const double slope = std::tan(degToRad(3.0));
  const CramerRaoBound near = cramerRaoBound(pinhole(), forwardCamera(), Eigen::Vector3d(-400, 0, 400 * slope),
                                             Eigen::Quaterniond::Identity(), defaultLayout(), o);
  const CramerRaoBound far = cramerRaoBound(pinhole(), forwardCamera(), Eigen::Vector3d(-800, 0, 800 * slope),
                                            Eigen::Quaterniond::Identity(), defaultLayout(), o);
  ASSERT_TRUE(near.position_m && far.position_m);
  EXPECT_EQ(far.beacons_used, 16);
  // Range dominates the along-track error: at least 2x, typically close to 4x (range^2).
  EXPECT_GT(*far.position_m, 2.0 * *near.position_m);
}

TEST(CramerRao, TheAttitudePriorSitsBetweenKnownAndFreeAttitude) {
  const Eigen::Vector3d position(-500, 3, 26);
  auto at = [&](double prior) {
    return *cramerRaoBound(pinhole(), forwardCamera(), position, Eigen::Quaterniond::Identity(), defaultLayout(),
                           options(0.1, prior))
                .position_m;
  };
  EXPECT_LT(at(0.0), at(degToRad(0.5)));
  EXPECT_LT(at(degToRad(0.5)), at(kFree));
}

TEST(CramerRao, BeaconsBehindOrOutsideTheImageAreNotCountedAndTooFewGiveNoBound) {
  // Forward camera at x = 100: the beacons at x <= 100 are behind or below the field of view.
  const CramerRaoBound bound = cramerRaoBound(pinhole(), forwardCamera(), Eigen::Vector3d(150, 0, 5),
                                              Eigen::Quaterniond::Identity(), defaultLayout(), options(0.1, degToRad(0.5)));
  EXPECT_LT(bound.beacons_used, 16);
  const std::vector<Eigen::Vector3d> one = {{300, 0, 0}};
  const CramerRaoBound single = cramerRaoBound(pinhole(), forwardCamera(), Eigen::Vector3d(0, 0, 10),
                                               Eigen::Quaterniond::Identity(), one, options(0.1, degToRad(0.5)));
  EXPECT_EQ(single.beacons_used, 1);
  EXPECT_FALSE(single.position_m);
}

}  // namespace
}  // namespace eval
}  // namespace beacon_landing
