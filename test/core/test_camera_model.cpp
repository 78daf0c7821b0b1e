#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <opencv2/calib3d.hpp>

#include "beacon_landing/core/beacon_likelihood.hpp"
#include "synthetic_scene.hpp"

using namespace beacon_landing;

namespace {

void expectMatchesOpenCv(const CameraModel& camera) {
  cv::Mat k(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) k.at<double>(r, c) = camera.K()(r, c);
  std::vector<double> d = camera.distortion();
  std::vector<cv::Point3d> points;
  for (double x = -0.5; x <= 0.5; x += 0.1)
    for (double y = -0.4; y <= 0.4; y += 0.1) points.emplace_back(x * 10.0, y * 10.0, 10.0);
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, d, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2d p = camera.projectToPixel({points[i].x, points[i].y, points[i].z});
    EXPECT_NEAR(p.x(), expected[i].x, 1e-6);
    EXPECT_NEAR(p.y(), expected[i].y, 1e-6);
  }
}

}  // namespace

TEST(CameraModel, ProjectionMatchesOpenCvWithoutDistortion) { expectMatchesOpenCv(test::makeCamera(false)); }

TEST(CameraModel, ProjectionMatchesOpenCvRationalPolynomial) { expectMatchesOpenCv(test::makeCamera(true)); }

TEST(CameraModel, ProjectionMatchesOpenCvPlumbBob) {
  Eigen::Matrix3d k;
  k << 1200, 0, 640, 0, 1200, 512, 0, 0, 1;
  CameraModel camera;
  std::string error;
  ASSERT_TRUE(CameraModel::create(1280, 1024, k, DistortionModel::kPlumbBob, {-0.3, 0.12, 0.002, -0.001, -0.02},
                                  &camera, &error))
      << error;
  expectMatchesOpenCv(camera);
}

TEST(CameraModel, UndistortionInvertsDistortionAcrossTheImage) {
  const CameraModel camera = test::makeCamera(true);
  for (double u = 0; u <= camera.width(); u += 40) {
    for (double v = 0; v <= camera.height(); v += 40) {
      const Eigen::Vector2d ideal = camera.pixelToIdeal({u, v});
      const Eigen::Vector2d back = camera.idealToPixel(ideal);
      EXPECT_NEAR(back.x(), u, 1e-6);
      EXPECT_NEAR(back.y(), v, 1e-6);
      // Corners lie on the visibility grid's cell edges; sample inside.
      if (u > 4 && v > 4 && u < camera.width() - 4 && v < camera.height() - 4) {
        EXPECT_TRUE(camera.idealIsInImage(ideal.x(), ideal.y())) << u << " " << v;
      }
    }
  }
  const Eigen::Vector2d outside = camera.pixelToIdeal({-30.0, 100.0});
  EXPECT_FALSE(camera.idealIsInImage(outside.x(), outside.y()));
}

TEST(CameraModel, RejectsUncalibratedAndWrongDistortion) {
  CameraModel camera;
  std::string error;
  EXPECT_FALSE(CameraModel::create(640, 512, Eigen::Matrix3d::Zero(), DistortionModel::kNone, {}, &camera, &error));
  EXPECT_NE(error.find("focal"), std::string::npos);
  Eigen::Matrix3d k;
  k << 900, 0, 320, 0, 900, 256, 0, 0, 1;
  EXPECT_FALSE(CameraModel::create(640, 512, k, DistortionModel::kPlumbBob, {0.1, 0.2, 0.0}, &camera, &error));
  EXPECT_NE(error.find("5 coefficients"), std::string::npos);
  EXPECT_FALSE(CameraModel::create(0, 512, k, DistortionModel::kNone, {}, &camera, &error));
  // A camera_info claiming 43 Mpx (the pipeline fuzzer's) would make the detector reserve 2 GB.
  Eigen::Matrix3d k_large;
  k_large << 900, 0, 3000, 0, 900, 2000, 0, 0, 1;
  EXPECT_FALSE(CameraModel::create(7000, 6200, k_large, DistortionModel::kNone, {}, &camera, &error));
  EXPECT_NE(error.find("7000x6200"), std::string::npos) << error;
  DistortionModel model;
  EXPECT_FALSE(parseDistortionModel("fisheye9", &model));
  EXPECT_TRUE(parseDistortionModel("rational_polynomial", &model));
  EXPECT_EQ(model, DistortionModel::kRationalPolynomial);
}

TEST(BeaconLikelihood, HomographyWithAttitudeOffsetsMatchesFullProjection) {
  const CameraModel camera = test::makeCamera(true);
  const Eigen::Isometry3d base_to_camera = test::makeBaseToCamera();
  const RunwayModel runway = test::makeRunway();
  BeaconLikelihood likelihood;
  likelihood.setBeacons(runway.beacons);
  const test::TruthPose pose = test::approachPose(3.0);
  // A particle's attitude offsets add to the prepared roll and pitch: prepared 1.5 deg of roll
  // and 2 deg of pitch off the truth, the offsets must bring the projection back onto it.
  const Eigen::Vector2d offset(degToRad(1.5), degToRad(-2.0));
  likelihood.prepare(camera, base_to_camera, pose.roll - offset.x(), pose.pitch - offset.y());
  std::vector<Eigen::Vector2d> ideal;
  std::vector<bool> visible;
  likelihood.project(pose.position, pose.yaw, offset, &ideal, &visible);
  Eigen::Isometry3d runway_base = Eigen::Isometry3d::Identity();
  runway_base.linear() = pose.rotation();
  runway_base.translation() = pose.position;
  const Eigen::Isometry3d runway_to_camera = (runway_base * base_to_camera).inverse();
  int seen = 0;
  for (size_t b = 0; b < runway.beacons.size(); ++b) {
    const Eigen::Vector3d pc = runway_to_camera * Eigen::Vector3d(runway.beacons[b].x(), runway.beacons[b].y(), 0.0);
    ASSERT_GT(pc.z(), 0.0);
    const Eigen::Vector2d expected_ideal = (camera.K() * (pc / pc.z())).head<2>();
    EXPECT_NEAR(ideal[b].x(), expected_ideal.x(), 1e-6);
    EXPECT_NEAR(ideal[b].y(), expected_ideal.y(), 1e-6);
    const Eigen::Vector2d raw = camera.projectToPixel(pc);
    const bool inside = raw.x() >= 2 && raw.y() >= 2 && raw.x() < camera.width() - 2 && raw.y() < camera.height() - 2;
    if (inside) {
      EXPECT_TRUE(visible[b]);
    }
    seen += visible[b];
  }
  EXPECT_GE(seen, 10);
}

TEST(CameraModel, IdealIsInImageRefusesValuesBeyondIntsRange) {
  // The likelihood asks it for every projection, however far off; the cast must not be UB.
  const CameraModel camera = test::makeCamera(true);
  EXPECT_TRUE(camera.idealIsInImage(camera.cx(), camera.cy()));
  for (double far : {4.49e307, -4.49e307, 3e9, -3e9, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_FALSE(camera.idealIsInImage(far, camera.cy())) << far;
    EXPECT_FALSE(camera.idealIsInImage(camera.cx(), far)) << far;
  }
}

TEST(CameraModel, StrongBarrelLensPastItsFoldBuilds) {
  // The image corners of this lens lie beyond the radius where r (1 + k1 r^2) peaks: they have
  // no undistortion. Building the model must neither hang (the test's time limit) nor blow up
  // the ideal image; how fast it builds is the benchmarks' business.
  Eigen::Matrix3d k;
  k << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  for (double k1 : {-0.3, -0.5, -2.0}) {
    CameraModel camera;
    std::string error;
    ASSERT_TRUE(CameraModel::create(640, 480, k, DistortionModel::kPlumbBob, {k1, 0, 0, 0, 0}, &camera, &error));
    EXPECT_LT(camera.idealBoundsSize().x(), 5 * 640.0) << "k1 = " << k1;
    EXPECT_LT(camera.idealBoundsSize().y(), 5 * 480.0) << "k1 = " << k1;
    // The centre of the image is still seen.
    const Eigen::Vector2d centre = camera.pixelToIdeal({320.0, 240.0});
    EXPECT_TRUE(camera.idealIsInImage(centre.x(), centre.y()));
  }
}

TEST(BeaconLikelihood, MatchCountsTheNearestBeaconsAsManyAsThereAreLightsAndTheLightsMatched) {
  const CameraModel camera = test::makeCamera(false);
  const Eigen::Isometry3d base_to_camera = test::makeBaseToCamera();
  const RunwayModel runway = test::makeRunway();
  BeaconLikelihood likelihood;
  likelihood.setBeacons(runway.beacons);
  const test::TruthPose pose = test::approachPose(0.0);
  likelihood.prepare(camera, base_to_camera, pose.roll, pose.pitch);
  std::vector<Eigen::Vector2d> ideal;
  std::vector<bool> visible;
  std::vector<double> depth;
  likelihood.project(pose.position, pose.yaw, Eigen::Vector2d::Zero(), &ideal, &visible, &depth);
  std::vector<size_t> by_depth;
  for (size_t b = 0; b < ideal.size(); ++b)
    if (visible[b]) by_depth.push_back(b);
  ASSERT_GE(by_depth.size(), 12u);
  std::sort(by_depth.begin(), by_depth.end(), [&](size_t a, size_t b) { return depth[a] < depth[b]; });
  const Eigen::Vector2d lo = camera.idealBoundsMin(), size = camera.idealBoundsSize();
  auto fieldOf = [&](const std::vector<size_t>& lit, int hot_spots = 0) {
    std::vector<Eigen::Vector2d> lights;
    for (size_t b : lit) lights.push_back(ideal[b]);
    for (int k = 0; k < hot_spots; ++k) lights.emplace_back(lo.x() + 5.0 + 40.0 * k, lo.y() + 5.0);
    NearestLightField field;
    field.build(lights, lo.x(), lo.y(), size.x(), size.y(), 48.0);
    return field;
  };
  // Far out only the four nearest beacons are bright enough: the true pose matches all four of
  // the four nearest, though only a quarter of the visible beacons.
  const NearestLightField near_lit = fieldOf({by_depth.begin(), by_depth.begin() + 4});
  const BeaconMatch truth = likelihood.match(near_lit, pose.position, pose.yaw, Eigen::Vector2d::Zero(), 3.0);
  EXPECT_EQ(truth.visible, static_cast<int>(by_depth.size()));
  EXPECT_EQ(truth.matched, 4);
  EXPECT_EQ(truth.nearest, 4);
  EXPECT_EQ(truth.nearest_matched, 4);
  EXPECT_EQ(truth.matched_lights, 4);
  // Four lights where the farthest beacons project: as many matches or more (far beacons lie
  // within pixels of each other), none of them near.
  const NearestLightField far_lit = fieldOf({by_depth.end() - 4, by_depth.end()});
  const BeaconMatch far = likelihood.match(far_lit, pose.position, pose.yaw, Eigen::Vector2d::Zero(), 3.0);
  EXPECT_GE(far.matched, 4);
  EXPECT_LE(far.matched_lights, 4);
  EXPECT_EQ(far.nearest, 4);
  EXPECT_EQ(far.nearest_matched, 0);
  // One light between the two beacons that project nearest each other (far ones, a row's):
  // two beacons matched, one light.
  size_t first = by_depth[0], second = by_depth[1];
  for (size_t a : by_depth)
    for (size_t b : by_depth)
      if (a != b && (ideal[a] - ideal[b]).norm() < (ideal[first] - ideal[second]).norm()) {
        first = a;
        second = b;
      }
  ASSERT_LT((ideal[first] - ideal[second]).norm(), 5.0);
  NearestLightField one_light;
  one_light.build({0.5 * (ideal[first] + ideal[second])}, lo.x(), lo.y(), size.x(), size.y(), 48.0);
  const BeaconMatch shared = likelihood.match(one_light, pose.position, pose.yaw, Eigen::Vector2d::Zero(), 3.0);
  EXPECT_GE(shared.matched, 2);
  EXPECT_EQ(shared.matched_lights, 1);
  // More lights than visible beacons (hot spots in the top corner): every visible beacon counts.
  const NearestLightField all_lit = fieldOf(by_depth, 3);
  const BeaconMatch cluttered = likelihood.match(all_lit, pose.position, pose.yaw, Eigen::Vector2d::Zero(), 3.0);
  EXPECT_EQ(cluttered.nearest, cluttered.visible);
  EXPECT_EQ(cluttered.nearest_matched, cluttered.visible);
}

TEST(CameraModel, VisibilityGridsInnerRectangleLiesInTheImage) {
  // The AVX2 kernel takes a point in the inner rectangle as seen without looking at its cell:
  // every cell of it must be in the image. It should also cover most of the image, or it saves
  // nothing.
  Eigen::Matrix3d k;
  k << 500, 0, 320, 0, 500, 240, 0, 0, 1;
  struct Lens {
    const char* name;
    CameraModel camera;
  };
  std::vector<Lens> lenses = {{"pinhole", test::makeCamera(false)}, {"rational", test::makeCamera(true)}};
  for (double k1 : {-0.3, 0.2}) {
    CameraModel camera;
    std::string error;
    ASSERT_TRUE(CameraModel::create(640, 480, k, DistortionModel::kPlumbBob, {k1, 0.01, 0.002, -0.001, 0}, &camera,
                                    &error));
    lenses.push_back({k1 < 0 ? "barrel" : "pincushion", camera});
  }
  for (const Lens& lens : lenses) {
    const CameraModel::VisibilityGrid g = lens.camera.visibilityGrid();
    ASSERT_LT(g.first_col, g.end_col) << lens.name;
    ASSERT_LT(g.first_row, g.end_row) << lens.name;
    ASSERT_GE(g.first_col, 0);
    ASSERT_LE(g.end_col, g.cols);
    ASSERT_GE(g.first_row, 0);
    ASSERT_LE(g.end_row, g.rows);
    int inside = 0;
    for (int i = 0; i < g.cols * g.rows; ++i) inside += g.cells[i] != 0;
    for (int row = g.first_row; row < g.end_row; ++row)
      for (int col = g.first_col; col < g.end_col; ++col)
        ASSERT_NE(g.cells[row * g.cols + col], 0) << lens.name << " cell " << col << ", " << row;
    const int inner = (g.end_col - g.first_col) * (g.end_row - g.first_row);
    EXPECT_GT(inner, 0.6 * inside) << lens.name << ": inner " << inner << " of " << inside << " cells in the image";
  }
}
