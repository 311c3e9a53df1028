// Integrators against closed-form solutions:
//   y' = y cos t, y(0) = 1  ->  y = exp(sin t)
//   harmonic oscillator x'' = -x  ->  x = cos t
// Order of convergence of the fixed-step methods: the error ratio when halving
// the step is 2^p (p = 4 for RK4, 8 for Fehlberg's order-8 weights).
#include "edl/dyn/integrator.hpp"
#include "edl/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace edl::dyn {
namespace {

using Method = IntegratorConfig::Method;
using test::InvalidArgumentMessage;

const OdeRhs kExpSin = [](double t, const Eigen::Ref<const Eigen::VectorXd>& y,
                          Eigen::Ref<Eigen::VectorXd> dy) { dy(0) = y(0) * std::cos(t); };

const OdeRhs kOscillator = [](double, const Eigen::Ref<const Eigen::VectorXd>& y,
                              Eigen::Ref<Eigen::VectorXd> dy) {
  for (Eigen::Index i = 0; i + 1 < y.size(); i += 2) {
    dy(i) = y(i + 1);
    dy(i + 1) = -y(i);
  }
};

double FixedStepError(Method m, int substeps, double t1) {
  IntegratorConfig c;
  c.method = m;
  c.substeps = substeps;
  auto integ = MakeIntegrator(c);
  Eigen::VectorXd y(1);
  y << 1.0;
  const Effort e = integ->Advance(kExpSin, 0.0, t1, y, true);
  EXPECT_EQ(e.internal_steps, static_cast<std::uint64_t>(substeps));
  EXPECT_EQ(e.rhs_evals, static_cast<std::uint64_t>(substeps) * (m == Method::kRk4 ? 4u : 13u));
  return std::abs(y(0) - std::exp(std::sin(t1)));
}

TEST(IntegratorNominal, Rk4IsFourthOrder) {
  // h = 1/16 and 1/32 s (coarser steps are pre-asymptotic on this problem:
  // the error changes sign near h = 0.25).
  const double e1 = FixedStepError(Method::kRk4, 80, 5.0);
  const double e2 = FixedStepError(Method::kRk4, 160, 5.0);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 4.0, 0.15) << "errors " << e1 << " " << e2;
}

TEST(IntegratorNominal, Rk8IsEighthOrder) {
  // h = 1/4 and 1/8 s: errors ~4e-12 and ~1.5e-14, above round-off (~1e-16).
  const double e1 = FixedStepError(Method::kRk8, 20, 5.0);
  const double e2 = FixedStepError(Method::kRk8, 40, 5.0);
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 8.0, 0.4) << "errors " << e1 << " " << e2;
}

class AdaptiveTest : public ::testing::TestWithParam<Method> {};

TEST_P(AdaptiveTest, MeetsToleranceOnClosedFormAndCountsEffort) {
  IntegratorConfig c;
  c.method = GetParam();
  c.rtol = 1e-10;
  c.atol = 1e-12;
  auto integ = MakeIntegrator(c);
  Eigen::VectorXd y(1);
  y << 1.0;
  Effort total;
  // Twenty major steps of 0.5 s, continuing without restarts after the first.
  for (int k = 0; k < 20; ++k) {
    total += integ->Advance(kExpSin, 0.5 * k, 0.5 * (k + 1), y, k == 0);
  }
  EXPECT_NEAR(y(0), std::exp(std::sin(10.0)), 1e-7);
  EXPECT_GT(total.rhs_evals, 0u);
  EXPECT_GT(total.internal_steps, 0u);
  EXPECT_GE(total.rhs_evals, total.internal_steps);
}

TEST_P(AdaptiveTest, StateSizeMayChangeBetweenCalls) {
  IntegratorConfig c;
  c.method = GetParam();
  auto integ = MakeIntegrator(c);
  Eigen::VectorXd y(2);
  y << 1.0, 0.0;
  integ->Advance(kOscillator, 0.0, 1.0, y, false);
  EXPECT_NEAR(y(0), std::cos(1.0), 1e-6);
  Eigen::VectorXd y4(4);
  y4 << y(0), y(1), 0.0, 1.0;  // second oscillator x = sin t from t = 1 on: x(1) = 0, x' = 1
  integ->Advance(kOscillator, 1.0, 2.0, y4, false);
  EXPECT_NEAR(y4(0), std::cos(2.0), 1e-6);
  EXPECT_NEAR(y4(2), std::sin(1.0), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Sundials, AdaptiveTest,
                         ::testing::Values(Method::kCvodeAdams, Method::kCvodeBdf, Method::kArkodeErk),
                         [](const auto& p) { return std::string(MethodName(p.param)); });

// Tolerance proportionality: tightening rtol by 1e4 cuts the global error by
// at least 1e3, for both ERK tables.
TEST(IntegratorNominal, ArkodeErrorFollowsTheTolerance) {
  for (int order : {5, 8}) {
    double err[2];
    for (int k = 0; k < 2; ++k) {
      IntegratorConfig c;
      c.method = Method::kArkodeErk;
      c.arkode_order = order;
      c.rtol = k == 0 ? 1e-7 : 1e-11;
      c.atol = 1e-2 * c.rtol;
      auto integ = MakeIntegrator(c);
      Eigen::VectorXd y(1);
      y << 1.0;
      integ->Advance(kExpSin, 0.0, 10.0, y, true);
      err[k] = std::abs(y(0) - std::exp(std::sin(10.0)));
    }
    EXPECT_LT(err[0], 1e-5) << order;
    EXPECT_GT(err[0] / err[1], 1e3) << order << ": " << err[0] << " " << err[1];
  }
}

TEST(IntegratorOffNominal, RhsExceptionPropagates) {
  for (Method m : {Method::kRk4, Method::kCvodeAdams, Method::kArkodeErk}) {
    IntegratorConfig c;
    c.method = m;
    c.substeps = 100;
    auto integ = MakeIntegrator(c);
    Eigen::VectorXd y(1);
    y << 1.0;
    const OdeRhs bad = [](double t, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> dy) {
      if (t > 0.5) throw std::invalid_argument("loads: bad state");
      dy(0) = 0.0;
    };
    EXPECT_THROW(integ->Advance(bad, 0.0, 1.0, y, true), std::invalid_argument) << MethodName(m);
    // Usable again afterwards.
    y << 1.0;
    integ->Advance(kExpSin, 0.0, 1.0, y, true);
    EXPECT_NEAR(y(0), std::exp(std::sin(1.0)), 1e-5);
  }
}

TEST(IntegratorOffNominal, NonFiniteRhsFailsTheSundialsSolver) {
  IntegratorConfig c;
  c.method = Method::kCvodeBdf;
  auto integ = MakeIntegrator(c);
  Eigen::VectorXd y(1);
  y << 1.0;
  const OdeRhs nan = [](double, const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd> dy) {
    dy(0) = std::nan("");
  };
  EXPECT_THROW(integ->Advance(nan, 0.0, 1.0, y, true), std::runtime_error);
}

TEST(IntegratorOffNominal, InvalidConfigThrowsNamingTheField) {
  IntegratorConfig c;
  c.substeps = 0;
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("integrator.substeps"), std::string::npos);
  c = IntegratorConfig{};
  c.rtol = -1.0;
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("rtol"), std::string::npos);
  c = IntegratorConfig{};
  c.atol = 0.0;
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("atol"), std::string::npos);
  c = IntegratorConfig{};
  c.arkode_order = 7;
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("arkode_order"), std::string::npos);
  c = IntegratorConfig{};
  c.max_internal_step = -1.0;
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("max_internal_step"), std::string::npos);
  c = IntegratorConfig{};
  c.method = static_cast<Method>(42);
  EXPECT_NE(InvalidArgumentMessage([&] { MakeIntegrator(c); }).find("method"), std::string::npos);
}

}  // namespace
}  // namespace edl::dyn
