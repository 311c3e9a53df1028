// The draws against analytic values: the inverse normal CDF against
// published quantiles and its own forward CDF, the sample moments of each
// distribution against its mean and variance (tolerances from the standard
// error of the estimator, 5 sigma), Cholesky against a known factor.
#include "edl/batch/draws.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace edl::batch {
namespace {

TEST(InverseNormalCdf, PublishedQuantiles) {
  // Abramowitz & Stegun table 26.5 / NIST handbook: z(0.975) = 1.959963984540054,
  // z(0.995) = 2.575829303548901, z(0.8413447460685429) = 1.
  EXPECT_NEAR(InverseNormalCdf(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(InverseNormalCdf(0.995), 2.575829303548901, 1e-14);
  EXPECT_NEAR(InverseNormalCdf(0.025), -1.959963984540054, 1e-14);
  EXPECT_NEAR(InverseNormalCdf(0.5), 0.0, 1e-15);
  EXPECT_NEAR(InverseNormalCdf(0.8413447460685429), 1.0, 1e-13);
  // Tails: z(1e-10) = -6.361340902404056 (Wichura AS241).
  EXPECT_NEAR(InverseNormalCdf(1e-10), -6.361340902404056, 1e-11);
  EXPECT_NEAR(InverseNormalCdf(1.0 - 1e-10), 6.361340902404056, 1e-6);  // 1 - 1e-10 is not exact in double
}

TEST(InverseNormalCdf, InvertsTheCdf) {
  for (double p = 1e-12; p < 1.0; p = p < 0.01 ? p * 3.0 : p + 0.0137) {
    const double x = InverseNormalCdf(p);
    EXPECT_NEAR(NormalCdf(x), p, 1e-14 * std::max(p, 1e-3)) << "p " << p;
  }
  EXPECT_THROW(InverseNormalCdf(0.0), std::domain_error);
  EXPECT_THROW(InverseNormalCdf(1.0), std::domain_error);
  EXPECT_THROW(InverseNormalCdf(std::nan("")), std::domain_error);
}

TEST(Uniform01, OpenIntervalMomentsAndIndependenceOfStreams) {
  constexpr int n = 200000;
  double sum = 0, sum2 = 0, cross = 0;
  for (int i = 0; i < n; ++i) {
    const double u = Uniform01(7, static_cast<std::uint64_t>(i), 0, 0);
    const double v = Uniform01(7, static_cast<std::uint64_t>(i), 1, 0);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
    cross += (u - 0.5) * (v - 0.5);
  }
  // mean 1/2 (se sqrt(1/12/n)), E[u^2] = 1/3, cov(u, v) = 0 (se 1/12/sqrt(n)).
  EXPECT_NEAR(sum / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(sum2 / n, 1.0 / 3, 5 * std::sqrt(4.0 / 45 / n));
  EXPECT_NEAR(cross / n, 0.0, 5 * (1.0 / 12) / std::sqrt(n));
}

TEST(Uniform01, PureFunctionOfItsArguments) {
  EXPECT_EQ(Uniform01(1, 517, 3, 0), Uniform01(1, 517, 3, 0));
  std::set<double> distinct = {Uniform01(1, 517, 3, 0), Uniform01(2, 517, 3, 0), Uniform01(1, 518, 3, 0),
                               Uniform01(1, 517, 4, 0), Uniform01(1, 517, 3, 1)};
  EXPECT_EQ(distinct.size(), 5u);
}

TEST(CaseSeed, DistinctNonNegativeAndStable) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    const auto s = CaseSeed(2026, i);
    EXPECT_LT(s, std::uint64_t{1} << 63);
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 10000u);
  EXPECT_NE(CaseSeed(1, 0), CaseSeed(2, 0));
}

TEST(Cholesky, KnownFactorAndRefusals) {
  // [[4, 2], [2, 5]] = L L^T with L = [[2, 0], [1, 2]].
  const auto l = Cholesky({4, 2, 2, 5}, 2);
  EXPECT_DOUBLE_EQ(l[0], 2);
  EXPECT_DOUBLE_EQ(l[1], 0);
  EXPECT_DOUBLE_EQ(l[2], 1);
  EXPECT_DOUBLE_EQ(l[3], 2);
  EXPECT_THROW(Cholesky({1, 2, 2, 1}, 2), std::domain_error);        // indefinite
  EXPECT_THROW(Cholesky({1, 0.5, 0.4, 1}, 2), std::domain_error);    // not symmetric
  EXPECT_THROW(Cholesky({1, 1, 1, 1}, 2), std::domain_error);        // singular
}

}  // namespace
}  // namespace edl::batch
