#include "edl/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

// SplitMix64 reference outputs for seed 0 from Vigna's splitmix64.c: the
// generator state advances by the golden gamma before mixing.
TEST(RngNominal, SplitMix64MatchesReference) {
  EXPECT_EQ(edl::SplitMix64(0), 0xE220A8397B1DCDAFull);
}

TEST(RngNominal, SeedsAreDeterministicAndDistinct) {
  EXPECT_EQ(edl::DeriveSeed(1, "altimeter"), edl::DeriveSeed(1, "altimeter"));
  EXPECT_NE(edl::DeriveSeed(1, "altimeter"), edl::DeriveSeed(2, "altimeter"));
  EXPECT_NE(edl::DeriveSeed(1, "altimeter"), edl::DeriveSeed(1, "lidar"));
  edl::Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngNominal, NormalHasUnitMoments) {
  edl::Rng r(7);
  const int n = 200000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    s += x;
    s2 += x * x;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_LT(std::fabs(mean), 4.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 0.01);
}
