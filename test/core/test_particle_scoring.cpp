// The kernels of BeaconLikelihood::accumulate must give the same bits: random clouds on a
// synthetic frame, scored by the AVX2 kernel and by the portable one. Their single precision
// must give the costs that the paper's formula gives in double precision.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "beacon_landing/core/beacon_likelihood.hpp"
#include "beacon_landing/core/particle_scoring.hpp"
#include "synthetic_scene.hpp"

namespace beacon_landing {
namespace {

using Kernel = BeaconLikelihood::Kernel;

struct Scene {
  CameraModel camera;
  Eigen::Isometry3d base_to_camera = test::makeBaseToCamera();
  RunwayModel runway = test::makeRunway();
  test::TruthPose truth = test::approachPose(6.0);
  BeaconLikelihood likelihood;
  std::vector<Eigen::Vector2d> lights;
  NearestLightField field;

  /*! The beacons' true projections plus \p clutter uniform lights over the ideal image; the
   *  runway frame's origin \p offset away from the beacons' (the same frame, moved). */
  Scene(bool distorted, int clutter, std::mt19937* rng, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero())
      : camera(test::makeCamera(distorted)) {
    for (Eigen::Vector2d& b : runway.beacons) b += offset;
    truth.position.head<2>() += offset;
    likelihood.setBeacons(runway.beacons);
    likelihood.prepare(camera, base_to_camera, truth.roll, truth.pitch);
    std::vector<Eigen::Vector2d> ideal;
    std::vector<bool> visible;
    likelihood.project(truth.position, truth.yaw, Eigen::Vector2d::Zero(), &ideal, &visible);
    for (size_t b = 0; b < ideal.size(); ++b)
      if (visible[b]) lights.push_back(ideal[b]);
    const Eigen::Vector2d lo = camera.idealBoundsMin(), size = camera.idealBoundsSize();
    std::uniform_real_distribution<double> fu(lo.x(), lo.x() + size.x()), fv(lo.y(), lo.y() + size.y());
    for (int i = 0; i < clutter; ++i) lights.emplace_back(fu(*rng), fv(*rng));
  }

  void buildField() {
    field.build(lights, camera.idealBoundsMin().x(), camera.idealBoundsMin().y(), camera.idealBoundsSize().x(),
                camera.idealBoundsSize().y(), 48.0);
  }
};

/*! Half the cloud near the truth (beacons on and between lights, in clear, ambiguous and empty
 *  fine cells), a quarter far off (beacons outside the image), a quarter turned away (beacons
 *  behind the camera); random prior log weights. An odd count leaves a short last group. */
ParticleSet randomCloud(const test::TruthPose& truth, int n, std::mt19937* rng) {
  ParticleSet p;
  p.resize(n);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> kinds(0, 3);
  for (int i = 0; i < n; ++i) {
    const int kind = kinds(*rng);  // not by index: every lane meets every kind
    const double spread = kind == 2 ? 80.0 : 1.0;
    p.x[i] = truth.position.x() + 5.0 * spread * g(*rng);
    p.y[i] = truth.position.y() + spread * g(*rng);
    p.z[i] = std::max(0.5, truth.position.z() + spread * g(*rng));
    p.yaw[i] = wrapAngle(truth.yaw + (kind == 3 ? kPi * unit(*rng) + 0.5 * kPi : degToRad(0.5 * spread) * g(*rng)));
    p.roll_offset[i] = clampAttitudeOffset(degToRad(1.5) * g(*rng));
    p.pitch_offset[i] = clampAttitudeOffset(degToRad(1.5) * g(*rng));
    p.log_weight[i] = -10.0 * unit(*rng);
  }
  return p;
}

std::string bitsOf(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  char text[64];
  std::snprintf(text, sizeof text, "%.17g (0x%016llx)", x, static_cast<unsigned long long>(bits));
  return text;
}

void expectSameBits(const ParticleSet& a, const ParticleSet& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  int differing = 0;
  for (int i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a.log_weight[i], &b.log_weight[i], sizeof(double)) == 0) continue;
    if (++differing <= 3)
      ADD_FAILURE() << what << ": particle " << i << ": AVX2 " << bitsOf(a.log_weight[i]) << ", portable "
                    << bitsOf(b.log_weight[i]);
  }
  EXPECT_EQ(differing, 0) << what;
}

/*! Scores the cloud with both kernels, once each with the memo stale (first after the build)
 *  and once with it current, and expects the same bits every time. */
void expectKernelsAgree(Scene* scene, const ParticleSet& cloud, const LikelihoodParameters& lp,
                        const std::string& what) {
  ParticleSet avx2 = cloud, portable = cloud;
  scene->buildField();
  scene->likelihood.accumulate(scene->field, lp, &avx2, Kernel::kAvx2);
  scene->likelihood.accumulate(scene->field, lp, &portable, Kernel::kScalar);
  expectSameBits(avx2, portable, what + ", AVX2 on the stale memo");
  avx2 = cloud;
  portable = cloud;
  scene->buildField();
  scene->likelihood.accumulate(scene->field, lp, &portable, Kernel::kScalar);
  scene->likelihood.accumulate(scene->field, lp, &avx2, Kernel::kAvx2);
  expectSameBits(avx2, portable, what + ", AVX2 on the current memo");
}

/*! What the cloud's beacons met: behind the camera, outside the image, in view. */
struct Coverage {
  int behind = 0, outside = 0, in_view = 0;
};
Coverage coverageOf(const Scene& scene, const ParticleSet& p) {
  Coverage c;
  std::vector<Eigen::Vector2d> ideal;
  std::vector<bool> visible;
  std::vector<double> depth;
  for (int i = 0; i < p.size(); ++i) {
    scene.likelihood.project({p.x[i], p.y[i], p.z[i]}, p.yaw[i], {p.roll_offset[i], p.pitch_offset[i]}, &ideal,
                             &visible, &depth);
    for (size_t b = 0; b < ideal.size(); ++b) {
      if (depth[b] < scoring::kMinDepthM)
        ++c.behind;
      else
        ++(visible[b] ? c.in_view : c.outside);
    }
  }
  return c;
}

/*! Fine cells resolved in the current build that satisfy \p holds. */
template <typename Predicate>
int currentFineCells(const NearestLightField& field, Predicate holds) {
  const NearestLightField::MemoView m = field.memoView();
  const int cells = m.fine_cols * m.rows * NearestLightField::kFinePerCell;
  int count = 0;
  for (int i = 0; i < cells; ++i) count += m.fine[i].epoch == m.epoch && holds(m.fine[i]);
  return count;
}

int currentFineCellsWith(const NearestLightField& field, std::int16_t light) {
  return currentFineCells(field, [light](const NearestLightField::FineCell& f) { return f.light == light; });
}

/*! The log-weight change of particle \p i by the paper's formula, in double precision and the
 *  plainest form: every beacon projected, the distance to its nearest light (the cap when it
 *  is not in view), d / (d + P), and the reverse term over the claimed lights. */
double referenceLogWeightChange(const Scene& scene, const ParticleSet& p, int i, const LikelihoodParameters& lp) {
  std::vector<Eigen::Vector2d> ideal;
  std::vector<bool> visible;
  scene.likelihood.project({p.x[i], p.y[i], p.z[i]}, p.yaw[i], {p.roll_offset[i], p.pitch_offset[i]}, &ideal,
                           &visible);
  double total = 0.0;
  std::uint64_t claimed = 0;
  for (size_t b = 0; b < ideal.size(); ++b) {
    int light = -1;
    const double d = visible[b] ? scene.field.nearest(ideal[b].x(), ideal[b].y(), &light) : scene.field.cap();
    total += d / (d + lp.p_px);
    if (light >= 0 && light < 64 && d <= lp.match_radius_px) claimed |= std::uint64_t{1} << light;
  }
  int claimed_count = 0;
  for (; claimed != 0; claimed &= claimed - 1) ++claimed_count;
  const int unexplained = std::min(scene.field.lightCount(), 64) - claimed_count;
  return -lp.gain * (total + lp.unexplained_light_cost * unexplained);
}

TEST(ParticleScoringPrecision, SinglePrecisionCostsMatchDoublePrecision) {
  std::mt19937 rng(13);
  const LikelihoodParameters lp;
  // The runway frame where the test builds it, and 100 km away: the single-precision kernels
  // must not lose the beacons to the frame's offset.
  for (const Eigen::Vector2d& offset : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1e5, -7e4)}) {
    for (bool distorted : {false, true}) {
      Scene scene(distorted, 30, &rng, offset);
      scene.buildField();
      const ParticleSet cloud = randomCloud(scene.truth, 2001, &rng);
      for (const Kernel kernel : {Kernel::kScalar, Kernel::kAuto}) {
        ParticleSet scored = cloud;
        scene.likelihood.accumulate(scene.field, lp, &scored, kernel);
        double worst = 0.0;
        for (int i = 0; i < cloud.size(); ++i) {
          const double change = scored.log_weight[i] - cloud.log_weight[i];
          worst = std::max(worst, std::abs(change - referenceLogWeightChange(scene, cloud, i, lp)));
        }
        // A 1e-3 px error in a distance moves its cost by at most 1e-3.
        EXPECT_LT(worst, 1e-3) << (distorted ? "distorted" : "pinhole") << " camera, offset " << offset.transpose()
                               << ", kernel " << static_cast<int>(kernel);
      }
    }
  }
}

class ParticleScoring : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!BeaconLikelihood::kernelAvailable(Kernel::kAvx2)) GTEST_SKIP() << "no AVX2 kernel on this build or CPU";
  }
};

TEST_F(ParticleScoring, AvxKernelGivesThePortableBits) {
  std::mt19937 rng(11);
  LikelihoodParameters q_one;
  LikelihoodParameters q_other;  // another cost shape: std::pow per lane
  q_other.p_px = 2.5;
  q_other.q = 0.6;
  q_other.gain = 0.7;
  q_other.match_radius_px = 4.0;
  for (bool distorted : {false, true}) {
    // No lights; fewer than the 64 claimable ones; more than 64 (the reverse term's cut).
    for (int clutter : {-1, 20, 150}) {
      Scene scene(distorted, std::max(clutter, 0), &rng);
      if (clutter < 0) scene.lights.clear();
      const ParticleSet cloud = randomCloud(scene.truth, 1003, &rng);
      for (const LikelihoodParameters* lp : {&q_one, &q_other}) {
        const std::string what = std::string(distorted ? "distorted" : "pinhole") + " camera, " +
                                 std::to_string(scene.lights.size()) + " lights, q " + std::to_string(lp->q);
        expectKernelsAgree(&scene, cloud, *lp, what);
      }
      if (clutter == 150) {
        // The cases the lanes hand to the portable query, or settle themselves, all occurred.
        EXPECT_GT(currentFineCellsWith(scene.field, NearestLightField::kAmbiguous), 0);
        EXPECT_GT(currentFineCellsWith(scene.field, NearestLightField::kNoLight), 0);
        // Cells of one light (which the lanes take without the second candidate) and of two.
        EXPECT_GT(currentFineCells(scene.field, [](const NearestLightField::FineCell& f) {
                    return f.light >= 0 && f.other == f.light;
                  }), 0);
        EXPECT_GT(currentFineCells(scene.field, [](const NearestLightField::FineCell& f) {
                    return f.light >= 0 && f.other != f.light;
                  }), 0);
        const Coverage c = coverageOf(scene, cloud);
        EXPECT_GT(c.behind, 100);
        EXPECT_GT(c.outside, 100);
        EXPECT_GT(c.in_view, 1000);
      }
    }
  }
}

TEST_F(ParticleScoring, AvxKernelGivesThePortableBitsWithoutTheMemo) {
  // More lights than a FineCell can index: every query goes to the coarse lists.
  std::mt19937 rng(12);
  Scene scene(false, 33000, &rng);
  scene.buildField();
  ASSERT_FALSE(scene.field.memoView().enabled);
  expectKernelsAgree(&scene, randomCloud(scene.truth, 203, &rng), LikelihoodParameters(), "33000 lights");
}

}  // namespace
}  // namespace beacon_landing
