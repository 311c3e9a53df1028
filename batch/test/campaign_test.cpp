// Campaign files: the cases they make (grid order, Monte Carlo moments
// against each distribution's analytic mean and variance, correlations,
// case independence), and the refusals of bad files (file:line: key).
#include "edl/batch/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include "edl/batch/draws.hpp"

namespace fs = std::filesystem;

namespace edl::batch {
namespace {

const std::string kScenario = std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml";
constexpr const char* kFpa = "vehicle.bodies[0].initial_state.fpa_deg";
constexpr const char* kMass = "vehicle.bodies[0].mass_kg";

class CampaignFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("edl_campaign_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& text, const std::string& name = "c.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "scenario: " << kScenario << "\nseed: 11\n" << text;
    return p.string();
  }
  Campaign Load(const std::string& text) { return LoadCampaign(Write(text), 2); }
  std::string ErrorOf(const std::string& text) {
    try {
      Load(text);
    } catch (const CampaignError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }
  fs::path dir_;
};

const char* kOut = "outputs:\n  - {name: peak_g, summary: peak_deceleration_g}\n";

double Num(const Value& v) { return std::get<double>(v); }

TEST_F(CampaignFiles, GridIsFullFactorialLastAxisFastest) {
  const Campaign c = Load(std::string("vary:\n  grid:\n    - {key: \"") + kFpa +
                          "\", values: [-14.5, -14.0]}\n    - {key: \"" + kMass + "\", from: 140, to: 150, count: 3}\n" + kOut);
  ASSERT_EQ(c.mode, Mode::kGrid);
  ASSERT_EQ(c.cases, 6u);
  const double fpa[] = {-14.5, -14.5, -14.5, -14.0, -14.0, -14.0};
  const double mass[] = {140, 145, 150, 140, 145, 150};
  for (std::size_t i = 0; i < 6; ++i) {
    const Case k = MakeCase(c, i);
    EXPECT_EQ(Num(k.params[0].second), fpa[i]);
    EXPECT_EQ(Num(k.params[1].second), mass[i]);
    EXPECT_EQ(k.grid_index[0], i / 3);
    EXPECT_EQ(k.grid_index[1], i % 3);
    EXPECT_EQ(k.seed, 11u);  // a trade study: every case the campaign seed
  }
  const auto ov = MakeCase(c, 4).Overrides(c);
  ASSERT_EQ(ov.size(), 3u);
  EXPECT_EQ(ov[0], std::string(kFpa) + "=-14");
  EXPECT_EQ(ov[1], std::string(kMass) + "=145");
  EXPECT_EQ(ov[2], "seed=11");
  const Campaign own = Load(std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [1, 2]}\n" + kOut +
                            "execution: {run_seed: per_case}\n");
  EXPECT_EQ(MakeCase(own, 1).seed, CaseSeed(11, 1));
  const Campaign s = Load(std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", from: 140, to: 141, step: 0.25}\n" + kOut);
  ASSERT_EQ(s.cases, 5u);
  EXPECT_EQ(Num(MakeCase(s, 4).params[0].second), 141.0);
}

TEST_F(CampaignFiles, ListAndFixedOverrides) {
  const Campaign c = Load(std::string("set: {run.publish: none}\nvary:\n  list:\n    - {\"") + kMass + "\": 140}\n    - {\"" + kMass +
                          "\": 150, atmosphere.model: exponential}\n" + kOut);
  ASSERT_EQ(c.cases, 2u);
  const auto ov = MakeCase(c, 1).Overrides(c);
  ASSERT_EQ(ov.size(), 4u);
  EXPECT_EQ(ov[0], "run.publish=none");
  EXPECT_EQ(ov[2], "atmosphere.model=exponential");
  EXPECT_EQ(c.InputKeys().size(), 2u);
}

// Sample mean and variance of one parameter over n cases.
struct Moments {
  double mean, var, min, max;
};
Moments Of(const Campaign& c, std::size_t param) {
  double s = 0, s2 = 0, lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < c.cases; ++i) {
    const double x = Num(MakeCase(c, i).params[param].second);
    s += x;
    s2 += x * x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  const double n = static_cast<double>(c.cases);
  return {s / n, (s2 - s * s / n) / (n - 1), lo, hi};
}

TEST_F(CampaignFiles, MonteCarloMomentsMatchEachDistribution) {
  const Campaign c = Load(std::string("cases: 40000\nvary:\n  montecarlo:\n") +
                          "    - {key: \"" + kFpa + "\", normal: {mean: -14.06, sigma: 0.05}}\n"
                          "    - {key: \"" + kMass + "\", truncated_normal: {mean: 146.3, sigma: 2, min: 145, max: 150}}\n"
                          "    - {key: \"vehicle.bodies[1].mass_kg\", uniform: {min: 60, max: 68}}\n"
                          "    - {key: \"vehicle.bodies[2].mass_kg\", lognormal: {mu: 5.89, sigma: 0.02}}\n"
                          "    - {key: atmosphere.model, discrete: {values: [exponential, glenn+exponential], weights: [1, 3]}}\n"
                          "    - {keys: [\"vehicle.bodies[0].initial_state.lat_deg\", \"vehicle.bodies[0].initial_state.lon_deg\"],"
                          " correlated_normal: {mean: [22.63, 338.17], sigma: [0.1, 0.2], correlation: [[1, 0.6], [0.6, 1]]}}\n" +
                          kOut);
  const double n = static_cast<double>(c.cases);
  // Normal: mean se sigma/sqrt(n); variance se sigma^2 sqrt(2/(n-1)).
  const Moments a = Of(c, 0);
  EXPECT_NEAR(a.mean, -14.06, 5 * 0.05 / std::sqrt(n));
  EXPECT_NEAR(a.var, 0.0025, 5 * 0.0025 * std::sqrt(2 / (n - 1)));
  // Truncated normal on [a, b] = mu + sigma [alpha, beta]: mean mu + sigma (phi(alpha) - phi(beta)) / Z.
  const double al = (145 - 146.3) / 2, be = (150 - 146.3) / 2;
  const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  const double z = NormalCdf(be) - NormalCdf(al);
  const double tmean = 146.3 + 2 * (phi(al) - phi(be)) / z;
  const double tvar = 4 * (1 + (al * phi(al) - be * phi(be)) / z - std::pow((phi(al) - phi(be)) / z, 2));
  const Moments b = Of(c, 1);
  EXPECT_GE(b.min, 145.0);
  EXPECT_LE(b.max, 150.0);
  EXPECT_NEAR(b.mean, tmean, 5 * std::sqrt(tvar / n));
  EXPECT_NEAR(b.var, tvar, 5 * tvar * std::sqrt(2 / (n - 1)));  // conservative (kurtosis < 3)
  // Uniform: mean 64, variance 64/12.
  const Moments u = Of(c, 2);
  EXPECT_NEAR(u.mean, 64, 5 * std::sqrt(64.0 / 12 / n));
  EXPECT_NEAR(u.var, 64.0 / 12, 5 * (64.0 / 12) * std::sqrt(0.8 / n));
  EXPECT_GT(u.min, 60.0);
  EXPECT_LT(u.max, 68.0);
  // Log-normal: mean exp(mu + s^2/2), variance (exp(s^2) - 1) exp(2 mu + s^2).
  const double lm = std::exp(5.89 + 0.0002), lv = (std::exp(0.0004) - 1) * std::exp(2 * 5.89 + 0.0004);
  const Moments l = Of(c, 3);
  EXPECT_NEAR(l.mean, lm, 5 * std::sqrt(lv / n));
  EXPECT_NEAR(l.var, lv, 5 * lv * std::sqrt(2.1 / (n - 1)));
  // Discrete: frequency of the second value 3/4 (binomial se).
  std::size_t second = 0;
  for (std::size_t i = 0; i < c.cases; ++i) second += std::get<std::string>(MakeCase(c, i).params[4].second) == "glenn+exponential";
  EXPECT_NEAR(static_cast<double>(second) / n, 0.75, 5 * std::sqrt(0.75 * 0.25 / n));
  // Correlated: means, sigmas and the correlation 0.6 (se (1 - r^2)/sqrt(n)).
  const Moments x = Of(c, 5), y = Of(c, 6);
  EXPECT_NEAR(x.mean, 22.63, 5 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(y.mean, 338.17, 5 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(x.var), 0.1, 5 * 0.1 / std::sqrt(2 * n));
  EXPECT_NEAR(std::sqrt(y.var), 0.2, 5 * 0.2 / std::sqrt(2 * n));
  double cxy = 0;
  for (std::size_t i = 0; i < c.cases; ++i) {
    const Case k = MakeCase(c, i);
    cxy += (Num(k.params[5].second) - x.mean) * (Num(k.params[6].second) - y.mean);
  }
  const double r = cxy / (n - 1) / std::sqrt(x.var * y.var);
  EXPECT_NEAR(r, 0.6, 5 * (1 - 0.36) / std::sqrt(n));
}

TEST_F(CampaignFiles, ACaseIsTheSameWhateverElseTheCampaignHas) {
  const std::string p1 = std::string("vary:\n  montecarlo:\n    - {key: \"") + kFpa + "\", normal: {mean: -14.06, sigma: 0.05}}\n";
  const Campaign small = Load("cases: 600\n" + p1 + kOut);
  const Campaign big = Load("cases: 1000\n" + p1 + "    - {key: \"" + kMass + "\", uniform: {min: 140, max: 150}}\n" + kOut);
  const Case a = MakeCase(small, 517), b = MakeCase(big, 517);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(Num(a.params[0].second), Num(b.params[0].second));
  EXPECT_NE(Num(MakeCase(small, 516).params[0].second), Num(a.params[0].second));
}

TEST_F(CampaignFiles, BadFilesAreRefusedNamingWhere) {
  const std::string grid = std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [140]}\n";
  struct Bad {
    std::string text;
    std::string says;
  };
  const std::vector<Bad> bad = {
      {grid, "outputs: missing required key"},
      {std::string("vary: {}\n") + kOut, "vary: takes exactly one of grid, list or montecarlo"},
      {std::string("vary:\n  montecarlo:\n    - {key: \"") + kMass + "\", normal: {mean: 1, sigma: 1}}\n" + kOut,
       "cases: missing required key"},
      {grid + "cases: 3\n" + kOut, "cases: N is the number of Monte Carlo draws"},
      {std::string("cases: 3\nvary:\n  montecarlo:\n    - {key: \"") + kMass + "\", normal: {mean: 1, sigma: -1}}\n" + kOut, "sigma"},
      {std::string("cases: 3\nvary:\n  montecarlo:\n    - {key: \"") + kMass + "\", gaussian: {mean: 1, sigma: 1}}\n" + kOut,
       "exactly one distribution"},
      {std::string("cases: 3\nvary:\n  montecarlo:\n    - {keys: [a.b, c.d], correlated_normal: {mean: [0, 0], covariance: [[1, 2], [2, 1]]}}\n") + kOut,
       "not positive definite"},
      {std::string("cases: 3\nvary:\n  montecarlo:\n    - {key: \"") + kMass + "\", truncated_normal: {mean: 0, sigma: 1, min: 20, max: 30}}\n" + kOut,
       "less than 1e-12"},
      {std::string("vary:\n  grid:\n    - {key: \"vehicle.bodies[0].mas_kg\", values: [140]}\n") + kOut, "mas_kg"},
      {std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [heavy]}\n" + kOut, "heavy"},
      {grid + "outputs:\n  - {name: x, expr: \"y + 1\"}\n", "unknown name 'y'"},
      {grid + "outputs:\n  - {name: x, column: lat_deg}\n", "expected BODY.COLUMN"},
      {grid + "outputs:\n  - {name: sqrt, summary: steps}\n", "reserved"},
      {grid + "outputs:\n  - {name: a, summary: steps}\n  - {name: a, summary: steps}\n", "defined twice"},
      {grid + kOut + "resources:\n  hosts:\n    - {name: h, slots: 1, prefix: \"\"}\n", "prefix"},
      {grid + kOut + "execution: {timeout_s: 0}\n", "timeout_s"},
      {grid + kOut + "extra: 1\n", "extra"},
      {std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [1]}\n    - {key: \"" + kMass + "\", values: [2]}\n" + kOut,
       "varied twice"},
  };
  for (const Bad& b : bad) {
    const std::string e = ErrorOf(b.text);
    EXPECT_NE(e.find(b.says), std::string::npos) << "error: " << e << "\nexpected to contain: " << b.says;
    EXPECT_NE(e.find("c.yaml"), std::string::npos) << e;  // names the file
  }
  EXPECT_NE(ErrorOf(std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [heavy]}\n" + kOut).find("c.yaml:"),
            std::string::npos);
  EXPECT_THROW(LoadCampaign((dir_ / "absent.yaml").string(), 1), CampaignError);
}

TEST_F(CampaignFiles, ResourcesDefaultToOneSlotPerCore) {
  const Campaign c = Load(std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [140]}\n" + kOut);
  ASSERT_EQ(c.hosts.size(), 1u);
  EXPECT_EQ(c.hosts[0].name, "local");
  EXPECT_EQ(c.hosts[0].slots, 2);
  const Campaign h = Load(std::string("vary:\n  grid:\n    - {key: \"") + kMass + "\", values: [140]}\n" + kOut +
                          "resources:\n  local: {slots: 1}\n  hosts:\n    - {name: ns2, slots: 2, prefix: ip netns exec ns2}\n");
  ASSERT_EQ(h.hosts.size(), 2u);
  EXPECT_EQ(h.hosts[1].prefix, (std::vector<std::string>{"ip", "netns", "exec", "ns2"}));
}

}  // namespace
}  // namespace edl::batch
