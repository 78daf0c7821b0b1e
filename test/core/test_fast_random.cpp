#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "beacon_landing/core/fast_random.hpp"

using beacon_landing::FastRandom;

namespace {
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(FastRandom, BulkDeviatesAreTheSingleOnesInOrder) {
  // From every point of a draw (0 to 3 deviates of it already taken) and for counts that do and
  // do not fill whole draws, gaussians() must give what as many gaussian() calls give, and leave
  // the generator where they leave it.
  for (int taken = 0; taken < 5; ++taken) {
    for (int count : {0, 1, 3, 4, 5, 9, 17, 2304}) {
      FastRandom bulk(42), single(42);
      for (int k = 0; k < taken; ++k) ASSERT_TRUE(sameBits(bulk.gaussian(), single.gaussian()));
      std::vector<double> drawn(static_cast<size_t>(count) + 1, -99.0);
      bulk.gaussians(drawn.data(), count);
      for (int k = 0; k < count; ++k)
        ASSERT_TRUE(sameBits(drawn[static_cast<size_t>(k)], single.gaussian())) << taken << " " << count << " " << k;
      EXPECT_EQ(drawn[static_cast<size_t>(count)], -99.0) << "wrote past the count";
      for (int k = 0; k < 9; ++k) ASSERT_TRUE(sameBits(bulk.gaussian(), single.gaussian())) << "state after the bulk";
      EXPECT_EQ(bulk.uniform(), single.uniform());
    }
  }
}

TEST(FastRandom, DeviatesAreStandardNormal) {
  FastRandom rng(5);
  constexpr int kCount = 1 << 20;
  std::vector<double> d(kCount);
  rng.gaussians(d.data(), kCount);
  double sum = 0.0, sum_sq = 0.0;
  int beyond_two = 0;
  for (double v : d) {
    sum += v;
    sum_sq += v * v;
    beyond_two += std::abs(v) > 2.0;
  }
  const double mean = sum / kCount, variance = sum_sq / kCount - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(variance, 1.0, 0.01);
  EXPECT_NEAR(static_cast<double>(beyond_two) / kCount, 0.0455, 0.002);  // two-sided tail of N(0, 1)
}
