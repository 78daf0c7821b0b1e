#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "beacon_landing/core/fast_exp.hpp"

using beacon_landing::fastExpNonPositive;

namespace {
/*! |a - b| in units of b's last place. */
double ulps(double a, double b) { return std::abs(a - b) / (std::nextafter(b, 2.0 * b + 1.0) - b); }
}  // namespace

TEST(FastExp, MatchesLibmWithinOneUlpOverTheNormalRange) {
  std::mt19937_64 rng(4);
  for (double range : {1e-12, 1e-3, 1.0, 40.0, 708.0}) {
    std::uniform_real_distribution<double> x(-range, 0.0);
    for (int i = 0; i < 200000; ++i) {
      const double a = x(rng);
      ASSERT_LE(ulps(fastExpNonPositive(a), std::exp(a)), 1.0) << a;
    }
  }
  // The reduction's boundaries, where n steps by one.
  for (int n = 0; n <= 1020; ++n) {
    const double boundary = -(n + 0.5) * std::log(2.0);
    for (double a : {std::nextafter(boundary, 0.0), boundary, std::nextafter(boundary, -1.0)})
      ASSERT_LE(ulps(fastExpNonPositive(a), std::exp(a)), 1.0) << a;
  }
  EXPECT_EQ(fastExpNonPositive(0.0), 1.0);
  EXPECT_EQ(fastExpNonPositive(-0.0), 1.0);
}

TEST(FastExp, GivesZeroWhereTheResultWouldNotBeNormalAndForNaN) {
  EXPECT_GT(fastExpNonPositive(-708.0), 0.0);
  EXPECT_EQ(fastExpNonPositive(-708.5), 0.0);
  EXPECT_EQ(fastExpNonPositive(-1e300), 0.0);
  EXPECT_EQ(fastExpNonPositive(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(fastExpNonPositive(std::numeric_limits<double>::quiet_NaN()), 0.0);
}
