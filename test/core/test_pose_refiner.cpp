// PoseRefiner: the Gauss-Newton fit on the associated beacons, and the lights it must not use.
#include <gtest/gtest.h>

#include <random>

#include "beacon_landing/core/pose_refiner.hpp"
#include "synthetic_scene.hpp"

using namespace beacon_landing;

namespace {

constexpr double kLightRadiusPx = 1.5;
constexpr double kBeaconAmplitude = 0.8;  // saturated, on a dark background

}  // namespace

/*! The test runway seen from 900 m before its far end, 16 m up, with a light at every beacon's
 *  exact ideal projection. */
class PoseRefinerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_ << -300.0, 2.0, 16.0, degToRad(0.3), degToRad(-2.0), degToRad(1.0);
    beacons_ = test::makeRunway().beacons;
    lightBeacons();
    ASSERT_GE(lights_.size(), 10u);
  }

  /*! A light at every beacon's exact ideal projection under the truth. */
  void lightBeacons() {
    lights_.clear();
    for (const Eigen::Vector2d& b : beacons_) {
      Eigen::Vector2d pixel;
      if (project(b, &pixel)) {
        lights_.add(pixel, kLightRadiusPx, kBeaconAmplitude);
      }
    }
  }

  /*! The truth 1000 m out on a 3 degree glide, every beacon 900-1600 m away: the lights are
   *  alike, and the refinement tests them against each other. */
  void lookFromFarOut() {
    truth_ << -1000.0, 2.0, 55.0, degToRad(0.3), degToRad(-2.0), degToRad(1.0);
    lightBeacons();
    ASSERT_GE(lights_.size(), 12u);
  }

  /*! Centroid noise of \p sigma_px per axis on every light, the same draws in every run. */
  void addCentroidNoise(double sigma_px) {
    std::mt19937 random(3);
    std::normal_distribution<double> noise(0.0, sigma_px);
    for (Eigen::Vector2d& l : lights_.ideal) l += Eigen::Vector2d(noise(random), noise(random));
  }

  /*! Blob radii falling with range as a camera's do: kLightRadiusPx at 300 m, times
   *  (300 m / range)^0.8. */
  void blobsShrinkingWithRange() {
    size_t light = 0;
    for (const Eigen::Vector2d& b : beacons_) {
      Eigen::Vector2d pixel;
      if (!project(b, &pixel)) continue;
      const double range = (runwayToCamera() * Eigen::Vector3d(b.x(), b.y(), 0.0)).z();
      lights_.radius_px[light++] = kLightRadiusPx * std::pow(300.0 / range, 0.8);
    }
    ASSERT_EQ(light, lights_.size());
  }

  /*! Every blob round, a uniform disc of its radius (variance r^2/4 per axis). */
  void roundBlobs() {
    for (size_t l = 0; l < lights_.size(); ++l)
      lights_.spread[l] = 0.25 * lights_.radius_px[l] * lights_.radius_px[l] * Eigen::Matrix2d::Identity();
  }

  static PoseRefiner::Options withoutOutlierTest() {
    PoseRefiner::Options options;
    options.outlier_probability = 0.0;
    return options;
  }

  Eigen::Isometry3d runwayToCamera() const {
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = rotationFromYawPitchRoll(truth_(3), truth_(4), truth_(5));
    base.translation() = truth_.head<3>();
    return (base * base_to_camera_).inverse();
  }

  /*! The ideal pixel of a ground point under the truth; false when outside the image. */
  bool project(const Eigen::Vector2d& ground, Eigen::Vector2d* pixel) const {
    const Eigen::Vector3d pc = runwayToCamera() * Eigen::Vector3d(ground.x(), ground.y(), 0.0);
    if (pc.z() < 1.0) return false;
    *pixel = (camera_.K() * (pc / pc.z())).head<2>();
    return camera_.idealIsInImage(pixel->x(), pixel->y());
  }

  /*! The ground point that the truth sees at \p pixel (ideal). */
  Eigen::Vector2d groundAt(const Eigen::Vector2d& pixel) const {
    const Eigen::Isometry3d camera_to_runway = runwayToCamera().inverse();
    const Eigen::Vector3d ray = camera_to_runway.linear() * (camera_.K().inverse() * pixel.homogeneous());
    const Eigen::Vector3d origin = camera_to_runway.translation();
    const Eigen::Vector3d ground = origin - origin.z() / ray.z() * ray;
    return ground.head<2>();
  }

  RefinementResult refine(const PoseVector& prior, const PoseRefiner::Options& options = PoseRefiner::Options()) {
    refiner_.setGeometry(camera_, base_to_camera_, beacons_);
    return refineNextFrame(prior, options);
  }

  /*! refine() on the same refiner as the last frame's: what it suspects it still suspects. */
  RefinementResult refineNextFrame(const PoseVector& prior,
                                   const PoseRefiner::Options& options = PoseRefiner::Options()) {
    field_.build(lights_.ideal, camera_.idealBoundsMin().x(), camera_.idealBoundsMin().y(), camera_.idealBoundsSize().x(),
                 camera_.idealBoundsSize().y(), 30.0);
    PoseMatrix covariance = PoseMatrix::Zero();
    // A weak prior: the fit is the lights' alone, to well below a millimetre.
    covariance.diagonal() << 1e4, 1e4, 1e4, std::pow(degToRad(10.0), 2), std::pow(degToRad(10.0), 2),
        std::pow(degToRad(10.0), 2);
    return refiner_.refine(prior, covariance, field_, lights_, nullptr, 1.0, options);
  }

  /*! A prior a few decimetres and hundredths of a degree off, within the association radius. */
  PoseVector perturbedPrior() const {
    PoseVector offset;
    offset << 0.4, -0.3, 0.2, degToRad(0.02), degToRad(-0.02), degToRad(0.03);
    return truth_ + offset;
  }

  void expectTruth(const RefinementResult& r) const {
    ASSERT_TRUE(r.converged);
    EXPECT_LT((r.pose.head<3>() - truth_.head<3>()).norm(), 1e-3) << r.pose.transpose();
    EXPECT_LT((r.pose.tail<3>() - truth_.tail<3>()).cwiseAbs().maxCoeff(), 1e-6) << r.pose.transpose();
  }

  /*! One light merged with a hot spot: the refinement leaves it out and fits the truth, and
   *  \p without_the_test (the test that caught it off) keeps it, which pulls the fit. */
  void expectOneMergedLightLeftOut(const PoseRefiner::Options& without_the_test) {
    const RefinementResult r = refine(perturbedPrior(), withoutOutlierTest());
    EXPECT_EQ(r.associated, static_cast<int>(lights_.size()) - 1);
    expectTruth(r);
    const RefinementResult pulled = refine(perturbedPrior(), without_the_test);
    ASSERT_TRUE(pulled.converged);
    EXPECT_EQ(pulled.associated, static_cast<int>(lights_.size()));
    EXPECT_GT((pulled.pose.head<3>() - truth_.head<3>()).norm(), 0.05) << "the merged light must pull the fit";
  }

  CameraModel camera_ = test::makeCamera(false);
  Eigen::Isometry3d base_to_camera_ = test::makeBaseToCamera();
  std::vector<Eigen::Vector2d> beacons_;
  FrameLights lights_;
  PoseVector truth_;
  PoseRefiner refiner_;
  NearestLightField field_;
};

TEST_F(PoseRefinerTest, FitsTheExactLightsFromAPerturbedPrior) {
  const RefinementResult r = refine(perturbedPrior());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
  expectTruth(r);
  EXPECT_LT(r.rms_residual_px, 1e-3);
}

// A beacon that the detector merged into its neighbour's blob has pulled the blob's centroid
// 0.7 px its way and lies 5 px from it: beyond the 3 px association radius, within it plus the
// blob's 3 px diameter. The blob is used by neither beacon, and the pose is the truth's.
// Associated to the nearer beacon, the blob would shift the pose by centimetres (checked below
// with the second beacon moved out of reach).
TEST_F(PoseRefinerTest, LeavesOutALightThatASecondBeaconFallsOn) {
  const Eigen::Vector2d merged_into = lights_.ideal[0];
  const Eigen::Vector2d away(0.0, -1.0);  // up the image: the beacon further along the runway
  beacons_.push_back(groundAt(merged_into + 5.7 * away));
  lights_.ideal[0] = merged_into + 0.7 * away;
  const RefinementResult r = refine(perturbedPrior());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()) - 1);
  expectTruth(r);

  beacons_.back() = groundAt(merged_into + 40.0 * away);  // its own blob would be far from this one
  const RefinementResult biased = refine(perturbedPrior());
  EXPECT_EQ(biased.associated, static_cast<int>(lights_.size()));
  EXPECT_GT((biased.pose.head<3>() - truth_.head<3>()).norm(), 2e-2);
}

TEST_F(PoseRefinerTest, KeepsNeighboursThatHaveTheirOwnLights) {
  const Eigen::Vector2d neighbour_pixel = lights_.ideal[0] + Eigen::Vector2d(0.0, -5.0);
  beacons_.push_back(groundAt(neighbour_pixel));
  lights_.add(neighbour_pixel, kLightRadiusPx, kBeaconAmplitude);
  const RefinementResult r = refine(perturbedPrior());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
  expectTruth(r);
}

// A dead beacon with a faint speck of ground texture 1.5 px from its projection: within the
// association radius, a twentieth of the beacons' amplitude. The speck is not taken for the
// beacon and the pose is the truth's; taken (the floor set to 0), it pulls the pose off.
TEST_F(PoseRefinerTest, LeavesOutAFaintLightNearADeadBeacon) {
  Eigen::Vector2d dead_pixel;
  beacons_.push_back(Eigen::Vector2d(beacons_[0].x() + 50.0, beacons_[0].y()));
  ASSERT_TRUE(project(beacons_.back(), &dead_pixel));
  lights_.add(dead_pixel + Eigen::Vector2d(1.2, -0.9), 1.0, kBeaconAmplitude / 20.0);
  const RefinementResult r = refine(perturbedPrior());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()) - 1);
  expectTruth(r);

  PoseRefiner::Options every_light;
  every_light.min_relative_amplitude = 0.0;
  const RefinementResult fooled = refine(perturbedPrior(), every_light);
  EXPECT_EQ(fooled.associated, static_cast<int>(lights_.size()));
  EXPECT_GT((fooled.pose.head<3>() - truth_.head<3>()).norm(), 1e-2);
}

// Far out a hot spot merged into a beacon's blob drew its centroid 0.8 px aside (clutter seed 9:
// 0.7 px, the fix 9 m along the line of sight). The beacon stands out of the others' 0.05 px
// scatter and is dropped; the fit without it is as good as the others' noise allows. Kept, it
// moves the pose by metres.
TEST_F(PoseRefinerTest, DropsALightThatStandsOutOfTheOthersFarOut) {
  lookFromFarOut();
  addCentroidNoise(0.05);
  const RefinementResult honest = refine(perturbedPrior());
  ASSERT_TRUE(honest.converged);
  EXPECT_EQ(honest.associated, static_cast<int>(lights_.size())) << "no honest light is dropped";
  EXPECT_EQ(honest.outliers, 0);
  const double honest_error = (honest.pose.head<3>() - truth_.head<3>()).norm();

  lights_.ideal[2] += Eigen::Vector2d(0.6, -0.5);
  const RefinementResult r = refine(perturbedPrior());
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()) - 1);
  EXPECT_EQ(r.outliers, 1);
  EXPECT_LT((r.pose.head<3>() - truth_.head<3>()).norm(), honest_error + 0.5) << r.pose.transpose();

  const RefinementResult kept = refine(perturbedPrior(), withoutOutlierTest());
  EXPECT_EQ(kept.associated, static_cast<int>(lights_.size()));
  EXPECT_GT((kept.pose.head<3>() - truth_.head<3>()).norm(), honest_error + 2.0) << kept.pose.transpose();
}

// Two merged lights, the second smaller: both go, one after the other.
TEST_F(PoseRefinerTest, DropsTwoLightsThatStandOutOneAfterTheOther) {
  lookFromFarOut();
  addCentroidNoise(0.05);
  lights_.ideal[2] += Eigen::Vector2d(0.6, -0.5);
  lights_.ideal[7] += Eigen::Vector2d(-0.3, 0.35);
  const RefinementResult r = refine(perturbedPrior());
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()) - 2);
  EXPECT_EQ(r.outliers, 2);
}

// A hot spot merged into a blob stays merged while the approach goes on. Once a light has been
// found off, a later frame's smaller offset (one that frame's test alone lets through) keeps it
// out; back on its beacon's projection it is readmitted; a new track forgets the suspicion.
TEST_F(PoseRefinerTest, KeepsASuspectOutUntilItAgreesWithTheOthersAgain) {
  lookFromFarOut();
  addCentroidNoise(0.05);
  const Eigen::Vector2d honest_light = lights_.ideal[2];
  const Eigen::Vector2d slight_offset(0.09, -0.07);
  lights_.ideal[2] = honest_light + slight_offset;
  ASSERT_EQ(refine(perturbedPrior()).outliers, 0) << "one frame's test alone keeps the slightly offset light";

  lights_.ideal[2] = honest_light + Eigen::Vector2d(0.6, -0.5);
  ASSERT_EQ(refine(perturbedPrior()).outliers, 1);
  lights_.ideal[2] = honest_light + slight_offset;
  const RefinementResult suspected = refineNextFrame(perturbedPrior());
  ASSERT_TRUE(suspected.converged);
  EXPECT_EQ(suspected.associated, static_cast<int>(lights_.size()) - 1);
  EXPECT_EQ(suspected.outliers, 1);
  ASSERT_TRUE(project(beacons_[2], &lights_.ideal[2]));  // exactly on its beacon's projection
  const RefinementResult readmitted = refineNextFrame(perturbedPrior());
  EXPECT_EQ(readmitted.associated, static_cast<int>(lights_.size()));
  EXPECT_EQ(readmitted.outliers, 0);

  lights_.ideal[2] = honest_light + Eigen::Vector2d(0.6, -0.5);
  ASSERT_EQ(refineNextFrame(perturbedPrior()).outliers, 1);
  refiner_.forgetSuspects();
  lights_.ideal[2] = honest_light + slight_offset;
  EXPECT_EQ(refineNextFrame(perturbedPrior()).outliers, 0) << "a new track starts without suspects";
}

// From 300 m the nearest beacons are 200 m away and the farthest 900 m: their blobs differ too
// much for one scatter to judge them all, and a light 0.8 px off is kept.
TEST_F(PoseRefinerTest, LeavesTheOutlierTestToLightsAlike) {
  addCentroidNoise(0.05);
  lights_.ideal[2] += Eigen::Vector2d(0.6, -0.5);
  const RefinementResult r = refine(perturbedPrior());
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
}

// Close in a hot spot merged into a beacon's blob makes the blob larger than its range gives and
// draws its centroid aside: the light is left out, and the others' fit is the truth. The
// near blobs, the largest, are kept: they are as large as their range gives.
TEST_F(PoseRefinerTest, LeavesOutABlobLargerThanItsRangeGivesCloseIn) {
  blobsShrinkingWithRange();
  lights_.radius_px[2] *= 1.5;
  lights_.ideal[2] += Eigen::Vector2d(0.8, -0.6);
  PoseRefiner::Options keep = withoutOutlierTest();
  keep.max_blob_growth = 0.0;
  expectOneMergedLightLeftOut(keep);
}

TEST_F(PoseRefinerTest, KeepsBlobsAsLargeAsTheirRangeGives) {
  blobsShrinkingWithRange();
  const RefinementResult r = refine(perturbedPrior(), withoutOutlierTest());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
  expectTruth(r);
}

// A hot spot merged into one beacon's blob (saturated, 4.5 px), its radius grown too little for
// the size line to see (1.1 of what its range gives), but drawn out towards the hot spot: its
// twin on the other row, at the same range, has a round blob, and the merged one is left out.
TEST_F(PoseRefinerTest, LeavesOutABlobDrawnOutBeyondItsPeersAtTheSameRange) {
  blobsShrinkingWithRange();
  for (double& r : lights_.radius_px) r *= 3.0;
  roundBlobs();
  const Eigen::Vector2d towards_hot_spot(0.8, -0.6);
  lights_.radius_px[2] *= 1.1;
  lights_.spread[2] += 4.0 * towards_hot_spot * towards_hot_spot.transpose();
  lights_.ideal[2] += towards_hot_spot;
  PoseRefiner::Options keep = withoutOutlierTest();
  keep.max_peer_spread_excess = 0.0;
  expectOneMergedLightLeftOut(keep);
}

// A blob of a few pixels: its moments swing with its sub-pixel phase by as much as a merged
// light's, so small blobs are not compared (far out a comparison dropped hundreds of honest
// lights an approach).
TEST_F(PoseRefinerTest, LeavesTheSpreadOfSmallBlobsAlone) {
  lookFromFarOut();
  roundBlobs();  // 1.5 px: 0.56 px^2 per axis
  const Eigen::Vector2d phase(0.6, 0.4);
  lights_.spread[5] += 1.5 * phase * phase.transpose();
  const RefinementResult r = refine(perturbedPrior(), withoutOutlierTest());
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
}

// Round blobs of the sizes their ranges give: twins differ only by their slightly different
// ranges, and every light is kept.
TEST_F(PoseRefinerTest, KeepsRoundBlobsOfPeersAtTheSameRange) {
  blobsShrinkingWithRange();
  for (double& r : lights_.radius_px) r *= 3.0;
  roundBlobs();
  const RefinementResult r = refine(perturbedPrior(), withoutOutlierTest());
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
  expectTruth(r);
}

// Far out every blob is a few pixels and the residual test judges the lights: the size test
// leaves them alone.
TEST_F(PoseRefinerTest, LeavesBlobSizesAloneFarOut) {
  lookFromFarOut();
  lights_.radius_px[2] *= 2.0;
  const RefinementResult r = refine(perturbedPrior(), withoutOutlierTest());
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.associated, static_cast<int>(lights_.size()));
}
