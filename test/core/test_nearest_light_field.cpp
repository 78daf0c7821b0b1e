#include <gtest/gtest.h>

#include <random>

#include "beacon_landing/core/nearest_light_field.hpp"

using beacon_landing::NearestLightField;

namespace {
/*! The field's answer at \p q, distance and index, must be the brute force's. */
void expectBruteForceAnswer(const NearestLightField& field, const std::vector<Eigen::Vector2d>& lights,
                            const Eigen::Vector2d& q, double cap, int frame) {
  double best = cap;
  int best_index = -1;
  for (size_t i = 0; i < lights.size(); ++i) {
    const double d = (lights[i] - q).norm();
    if (d < best) {
      best = d;
      best_index = static_cast<int>(i);
    }
  }
  int index = -2;
  ASSERT_NEAR(field.nearest(q.x(), q.y(), &index), best, 1e-9) << "frame " << frame << " at " << q.transpose();
  ASSERT_EQ(index, best_index) << "frame " << frame << " at " << q.transpose();
}
}  // namespace

TEST(NearestLightField, EqualsBruteForceUpToTheCap) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-20.0, 660.0), v(-20.0, 530.0);
  std::uniform_real_distribution<double> inside_u(-10.0, 649.99), inside_v(-10.0, 519.99);
  // Caps below four cells of the minimum size, and whole and fractional numbers of cells: the
  // cells build() visits around a light follow from the cap.
  for (double cap : {6.0, 13.0, 40.0, 100.0}) {
    for (int lights_count : {0, 1, 5, 64}) {
      std::vector<Eigen::Vector2d> lights;
      for (int i = 0; i < lights_count; ++i) lights.emplace_back(u(rng), v(rng));
      NearestLightField field;
      field.build(lights, -10.0, -10.0, 660.0, 530.0, cap);
      for (int q = 0; q < 20000; ++q) {
        const double qu = inside_u(rng), qv = inside_v(rng);
        double best = cap;
        for (const auto& p : lights) best = std::min(best, (p - Eigen::Vector2d(qu, qv)).norm());
        ASSERT_NEAR(field.distance(qu, qv), best, 1e-9)
            << lights_count << " lights at " << qu << "," << qv << ", cap " << cap;
      }
    }
  }
}

TEST(NearestLightField, OutsideTheRectangleIsTheCap) {
  NearestLightField field;
  field.build({Eigen::Vector2d(5.0, 5.0)}, 0.0, 0.0, 100.0, 100.0, 30.0);
  EXPECT_DOUBLE_EQ(field.distance(-1.0, 5.0), 30.0);
  EXPECT_DOUBLE_EQ(field.distance(5.0, 100.5), 30.0);
  EXPECT_NEAR(field.distance(8.0, 9.0), 5.0, 1e-12);
}

// Queries remember each fine cell's sole light until the next build: a rebuilt field must answer
// for its own lights at every point an earlier build's queries visited, repeatedly.
TEST(NearestLightField, RebuiltFieldForgetsTheEarlierLights) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 640.0), v(0.0, 512.0), jitter(-4.0, 4.0);
  NearestLightField field;
  const double cap = 48.0;
  std::vector<Eigen::Vector2d> queries;
  for (int q = 0; q < 300; ++q) queries.emplace_back(u(rng), v(rng));
  for (int frame = 0; frame < 5; ++frame) {
    std::vector<Eigen::Vector2d> lights;
    for (int i = 0; i < 40; ++i) lights.emplace_back(u(rng), v(rng));
    field.build(lights, -10.0, -10.0, 660.0, 530.0, cap);
    for (int pass = 0; pass < 3; ++pass) {
      for (const Eigen::Vector2d& centre : queries) {
        const Eigen::Vector2d q = centre + Eigen::Vector2d(jitter(rng), jitter(rng));
        expectBruteForceAnswer(field, lights, q, cap, frame);
        if (HasFatalFailure()) return;
      }
    }
  }
}

// Lights a few pixels apart, as a distant beacon row images: Voronoi edges cross many of the
// 1 px fine cells the queries visit, which then remember two lights (or fall back to the lists
// where three regions meet). Every answer, first query of a cell or repeated, is the brute force's.
TEST(NearestLightField, ClusteredLightsAnswerExactlyAcrossVoronoiEdges) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> centre_u(40.0, 600.0), centre_v(40.0, 470.0), offset(-4.0, 4.0),
      near(-7.0, 7.0);
  NearestLightField field;
  const double cap = 48.0;
  for (int frame = 0; frame < 4; ++frame) {
    std::vector<Eigen::Vector2d> lights;
    std::vector<Eigen::Vector2d> centres;
    for (int cluster = 0; cluster < 12; ++cluster) {
      const Eigen::Vector2d c(centre_u(rng), centre_v(rng));
      centres.push_back(c);
      for (int k = 0; k < 3; ++k) lights.push_back(c + Eigen::Vector2d(offset(rng), offset(rng)));
    }
    field.build(lights, -10.0, -10.0, 660.0, 530.0, cap);
    for (int pass = 0; pass < 2; ++pass) {
      for (int q = 0; q < 6000; ++q) {
        const Eigen::Vector2d p = centres[static_cast<size_t>(q) % centres.size()] + Eigen::Vector2d(near(rng), near(rng));
        expectBruteForceAnswer(field, lights, p, cap, frame);
        if (HasFatalFailure()) return;
      }
    }
  }
}
