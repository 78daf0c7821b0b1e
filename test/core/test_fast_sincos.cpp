#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "beacon_landing/core/fast_sincos.hpp"
#include "beacon_landing/core/geometry.hpp"

using beacon_landing::fastSinCos;
using beacon_landing::SinCos;

TEST(FastSinCos, MatchesLibmOverTheSupportedRange) {
  std::mt19937_64 rng(3);
  for (double range : {0.01, 1.0, beacon_landing::kPi, 10.0, 1e5}) {
    std::uniform_real_distribution<double> angle(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double a = angle(rng);
      const SinCos sc = fastSinCos(a);
      ASSERT_NEAR(sc.sin, std::sin(a), 3e-16) << a;
      ASSERT_NEAR(sc.cos, std::cos(a), 3e-16) << a;
    }
  }
}

TEST(FastSinCos, QuadrantBoundariesHaveTheRightSigns) {
  const double pi = beacon_landing::kPi;
  for (double a : {0.0, pi / 4, pi / 2, 3 * pi / 4, pi, -pi / 2, -pi, 5 * pi / 4, -7 * pi / 4}) {
    const SinCos sc = fastSinCos(a);
    EXPECT_NEAR(sc.sin, std::sin(a), 3e-16) << a;
    EXPECT_NEAR(sc.cos, std::cos(a), 3e-16) << a;
    EXPECT_NEAR(sc.sin * sc.sin + sc.cos * sc.cos, 1.0, 4e-16) << a;
  }
}
