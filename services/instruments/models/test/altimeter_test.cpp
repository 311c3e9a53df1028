#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/instruments/altimeter.hpp"

namespace edl::instruments {
namespace {

struct Stats {
  double mean;
  double std;
};

// Two-pass sample mean and standard deviation of n readings of true_range.
Stats Sample(const Altimeter& alt, double true_range, std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<double> x;
  x.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const AltimeterReading r = alt.Measure(true_range, rng);
    EXPECT_TRUE(r.valid);
    x.push_back(r.range);
  }
  const double dn = static_cast<double>(n);
  double sum = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / dn;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / (dn - 1.0))};
}

TEST(Altimeter, Nominal_InRangeValidWithSigma) {
  const Altimeter alt(AltimeterConfig{});
  Rng rng(1);
  const AltimeterReading r = alt.Measure(1500.0, rng);
  EXPECT_TRUE(r.valid);
  EXPECT_DOUBLE_EQ(r.true_range, 1500.0);
  EXPECT_DOUBLE_EQ(r.sigma, 1.0);
  EXPECT_LT(std::fabs(r.range - 1500.0), 10.0);
  // Edges are inclusive.
  EXPECT_TRUE(alt.Measure(0.0, rng).valid);
  EXPECT_TRUE(alt.Measure(20000.0, rng).valid);
}

TEST(Altimeter, OffNominal_OutOfRangeInvalid) {
  AltimeterConfig c;
  c.min_range = 10.0;
  c.max_range = 5000.0;
  const Altimeter alt(c);
  Rng rng(2);
  for (double tr : {9.999, 5000.001, -1.0, 1e9, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const AltimeterReading r = alt.Measure(tr, rng);
    EXPECT_FALSE(r.valid) << tr;
    EXPECT_TRUE(std::isnan(r.range)) << tr;
  }
}

TEST(Altimeter, Nominal_DrawEveryCallSoSequenceIndependentOfValidity) {
  AltimeterConfig c;
  c.max_range = 1000.0;
  const Altimeter alt(c);
  Rng a(7), b(7);
  // Sequence a interleaves invalid readings; b uses valid ones; the next
  // valid readings must coincide.
  for (int i = 0; i < 5; ++i) {
    alt.Measure(i % 2 ? 1e6 : 500.0, a);
    alt.Measure(500.0, b);
  }
  EXPECT_DOUBLE_EQ(alt.Measure(500.0, a).range, alt.Measure(500.0, b).range);
}

TEST(Altimeter, Nominal_SeededDeterminism) {
  const Altimeter alt(AltimeterConfig{});
  Rng a(DeriveSeed(42, "radar_altimeter")), b(DeriveSeed(42, "radar_altimeter"));
  Rng c(DeriveSeed(43, "radar_altimeter"));
  std::vector<double> sa, sb, sc;
  for (int i = 0; i < 100; ++i) {
    sa.push_back(alt.Measure(1000.0, a).range);
    sb.push_back(alt.Measure(1000.0, b).range);
    sc.push_back(alt.Measure(1000.0, c).range);
  }
  EXPECT_EQ(sa, sb);
  int same = 0;
  for (int i = 0; i < 100; ++i) same += sa[i] == sc[i] ? 1 : 0;
  EXPECT_EQ(same, 0);
}

TEST(Altimeter, Nominal_StatisticsMeanAndSigma) {
  AltimeterConfig c;
  c.noise_sigma = 2.5;
  c.bias = 3.0;
  const Altimeter alt(c);
  constexpr int kN = 200000;
  const double truth = 1234.0;
  const Stats s = Sample(alt, truth, 12345, kN);
  EXPECT_NEAR(s.mean, truth + 3.0, 4.0 * 2.5 / std::sqrt(static_cast<double>(kN)));
  EXPECT_NEAR(s.std, 2.5, 0.01 * 2.5);
}

TEST(Altimeter, Nominal_NoiseFractionScaling) {
  AltimeterConfig c;
  c.noise_sigma = 3.0;
  c.noise_fraction = 0.002;  // 0.2 % of range
  const Altimeter alt(c);
  Rng rng(9);
  // sigma = hypot(3, 0.002 * 2000) = hypot(3, 4) = 5.
  EXPECT_DOUBLE_EQ(alt.Measure(2000.0, rng).sigma, 5.0);
  EXPECT_DOUBLE_EQ(alt.Measure(0.0, rng).sigma, 3.0);
  // sigma = hypot(3, 0.002 * 20000) = hypot(3, 40).
  const double sig = std::hypot(3.0, 40.0);
  EXPECT_DOUBLE_EQ(alt.Measure(20000.0, rng).sigma, sig);
  constexpr int kN = 200000;
  const Stats s = Sample(alt, 20000.0, 77, kN);
  EXPECT_NEAR(s.mean, 20000.0, 4.0 * sig / std::sqrt(static_cast<double>(kN)));
  EXPECT_NEAR(s.std, sig, 0.01 * sig);
}

TEST(Altimeter, OffNominal_InvalidConfigNamesField) {
  auto expect_field = [](AltimeterConfig c, const std::string& field) {
    try {
      Altimeter a(c);
      ADD_FAILURE() << "no exception for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  AltimeterConfig c;
  c.name = "";
  expect_field(c, "name");
  c = {};
  c.noise_sigma = -1.0;
  expect_field(c, "noise_sigma");
  c = {};
  c.noise_fraction = std::nan("");
  expect_field(c, "noise_fraction");
  c = {};
  c.bias = std::numeric_limits<double>::infinity();
  expect_field(c, "bias");
  c = {};
  c.min_range = -5.0;
  expect_field(c, "min_range");
  c = {};
  c.max_range = 0.0;
  expect_field(c, "max_range");
}

}  // namespace
}  // namespace edl::instruments
