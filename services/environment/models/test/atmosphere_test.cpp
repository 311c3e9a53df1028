// Unit tests for the environment models. Expected numbers are computed here,
// by hand or from the published formulas written out below, never from the
// model under test.
// References:
//   NASA Glenn Research Center, "Mars Atmosphere Model - Metric Units"
//     (grc.nasa.gov); worked values from /work/shared/reference/mars-and-pathfinder.md.
//   NASA NSSDC Mars Fact Sheet (rho0 = 0.020 kg/m^3, H = 11.1 km, R = 191.18).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "edl/env/atmosphere.hpp"
#include "edl/env/blended_atmosphere.hpp"
#include "edl/env/exponential_atmosphere.hpp"
#include "edl/env/flight_condition.hpp"
#include "edl/env/glenn_mars_atmosphere.hpp"
#include "edl/env/wind.hpp"

namespace edl::env {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

AtmosphereQuery At(double alt) {
  AtmosphereQuery q;
  q.alt = alt;
  return q;
}

// Expects fn to throw std::invalid_argument whose message contains `text`.
void ExpectInvalid(const std::function<void()>& fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << "message: " << e.what();
  }
}

// Analytic gradients against 4th-order central finite differences
// (-f(h+2d) + 8 f(h+d) - 8 f(h-d) + f(h-2d)) / (12 d), relative 1e-6. The 4th-order
// stencil keeps truncation error far below 1e-6 even where da/dh is nearly 0.
void ExpectGradientsMatchFiniteDifference(const AtmosphereModel& m, double h, double step = 1.0) {
  SCOPED_TRACE(std::string(m.Name()) + " at h = " + std::to_string(h));
  const auto fd = [&](auto field) {
    const auto f = [&](double x) { return field(m.Evaluate(At(x))); };
    return (-f(h + 2.0 * step) + 8.0 * f(h + step) - 8.0 * f(h - step) + f(h - 2.0 * step)) / (12.0 * step);
  };
  const AtmosphereState s = m.Evaluate(At(h));
  const double fd_rho = fd([](const AtmosphereState& x) { return x.density; });
  const double fd_a = fd([](const AtmosphereState& x) { return x.speed_of_sound; });
  ASSERT_LT(fd_rho, 0.0);  // density falls with altitude for every model here
  EXPECT_NEAR(s.ddensity_dalt, fd_rho, 1e-6 * std::abs(fd_rho));
  EXPECT_NEAR(s.dspeed_of_sound_dalt, fd_a, 1e-6 * std::abs(fd_a) + 1e-13);
}

// Glenn fit written out independently (published equations, SI output).
struct GlennByHand {
  double t_k, p_pa, rho;
};
GlennByHand Glenn(double h) {
  const double t_c = h < 7000.0 ? -31.0 - 0.000998 * h : -23.4 - 0.00222 * h;
  const double p_kpa = 0.699 * std::exp(-0.00009 * h);
  return {t_c + 273.1, 1000.0 * p_kpa, p_kpa / (0.1921 * (t_c + 273.1))};
}

// ---------------------------------------------------------------- Glenn

TEST(GlennAtmosphereNominal, WorkedValueAtSeaLevel) {
  const AtmosphereState s = GlennMarsAtmosphere().Evaluate(At(0.0));
  EXPECT_NEAR(s.density, 1.50299e-2, 0.5e-7);
  EXPECT_NEAR(s.temperature, 242.1, 1e-12);  // -31 C + 273.1
  EXPECT_NEAR(s.pressure, 699.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.gas_constant, 192.1);
  EXPECT_DOUBLE_EQ(s.gamma, 1.29);
  EXPECT_NEAR(s.speed_of_sound, 244.93787, 1e-5);  // sqrt(1.29 * 192.1 * 242.1)
}

TEST(GlennAtmosphereNominal, WorkedValueAt10km) {
  const AtmosphereState s = GlennMarsAtmosphere().Evaluate(At(10000.0));
  EXPECT_NEAR(s.temperature - 273.1, -45.600, 0.5e-3);
  EXPECT_NEAR(s.temperature, 227.5, 0.5e-3);
  EXPECT_NEAR(s.pressure, 284.19, 0.005);  // 0.28419 kPa
  EXPECT_NEAR(s.density, 6.5028e-3, 0.5e-7);
  EXPECT_NEAR(s.speed_of_sound, 237.43746, 1e-5);  // sqrt(1.29 * 192.1 * 227.5)
}

TEST(GlennAtmosphereNominal, JustBelow7km) {
  // T = -31 - 0.000998 * 6999.9 = -37.9859002 C = 235.1140998 K
  // p = 0.699 exp(-0.00009 * 6999.9) kPa;  rho = p / (0.1921 T)
  const double h = 6999.9;
  const double t_k = -31.0 - 0.000998 * h + 273.1;
  const double p_kpa = 0.699 * std::exp(-0.00009 * h);
  const AtmosphereState s = GlennMarsAtmosphere().Evaluate(At(h));
  EXPECT_NEAR(t_k, 235.1140998, 1e-9);
  EXPECT_NEAR(s.temperature, 235.1140998, 1e-9);
  EXPECT_NEAR(s.pressure, 1000.0 * p_kpa, 1e-9);
  EXPECT_NEAR(s.pressure, 372.28502, 1e-5);
  EXPECT_NEAR(s.density, p_kpa / (0.1921 * t_k), 1e-15);
  EXPECT_NEAR(s.density, 8.2427005e-3, 1e-10);
}

TEST(GlennAtmosphereNominal, JustAbove7km) {
  // T = -23.4 - 0.00222 * 7000.1 = -38.940222 C = 234.159778 K
  const double h = 7000.1;
  const double t_k = -23.4 - 0.00222 * h + 273.1;
  const double p_kpa = 0.699 * std::exp(-0.00009 * h);
  const AtmosphereState s = GlennMarsAtmosphere().Evaluate(At(h));
  EXPECT_NEAR(s.temperature, 234.159778, 1e-9);
  EXPECT_NEAR(s.pressure, 1000.0 * p_kpa, 1e-9);
  EXPECT_NEAR(s.pressure, 372.27832, 1e-5);
  EXPECT_NEAR(s.density, p_kpa / (0.1921 * t_k), 1e-15);
  EXPECT_NEAR(s.density, 8.2761448e-3, 1e-10);
}

TEST(GlennAtmosphereNominal, PublishedTemperatureJumpAt7kmIsKept) {
  // Limits of the two laws at 7000 m: -37.986 C and -38.94 C: a 0.954 K drop.
  const GlennMarsAtmosphere m;
  const double below = m.Evaluate(At(std::nextafter(7000.0, 0.0))).temperature;
  const double at = m.Evaluate(At(7000.0)).temperature;
  EXPECT_NEAR(below - at, 0.954, 1e-9);
  EXPECT_NEAR(at, -38.94 + 273.1, 1e-9);
}

TEST(GlennAtmosphereNominal, IdealGasLawHoldsWithFitGasConstant) {
  const GlennMarsAtmosphere m;
  for (double h : {0.0, 5000.0, 12000.0, 35000.0}) {
    const GlennByHand g = Glenn(h);
    const AtmosphereState s = m.Evaluate(At(h));
    EXPECT_NEAR(s.density, g.rho, 1e-14 * g.rho / 1e-3);
    EXPECT_NEAR(s.pressure, s.density * 192.1 * s.temperature, 1e-9 * s.pressure);
  }
}

TEST(GlennAtmosphereNominal, GradientsMatchFiniteDifference) {
  const GlennMarsAtmosphere m;
  for (double h : {0.0, 3000.0, 6990.0, 7010.0, 10000.0, 25000.0, 39000.0}) {
    ExpectGradientsMatchFiniteDifference(m, h);
  }
  // Either side of the 7 km break with a stencil (h +- 2 step) that does not cross it.
  ExpectGradientsMatchFiniteDifference(m, 6999.9, 0.04);
  ExpectGradientsMatchFiniteDifference(m, 7000.1, 0.04);
}

TEST(GlennAtmosphereNominal, TemperatureGradientSignsFromLapseRates) {
  // a = sqrt(gamma R T): a'/a = T'/(2T) with T' = -0.000998 or -0.00222 K/m.
  const GlennMarsAtmosphere m;
  const AtmosphereState lo = m.Evaluate(At(1000.0));
  const AtmosphereState hi = m.Evaluate(At(20000.0));
  EXPECT_NEAR(lo.dspeed_of_sound_dalt, lo.speed_of_sound * -0.000998 / (2.0 * (-31.998 + 273.1)), 1e-15);
  EXPECT_NEAR(hi.dspeed_of_sound_dalt, hi.speed_of_sound * -0.00222 / (2.0 * (-67.8 + 273.1)), 1e-15);
}

TEST(GlennAtmosphereOffNominal, InvalidConfigThrowsNamingField) {
  ExpectInvalid([] { GlennMarsAtmosphere m({.gamma = 0.0}); }, "gamma must be > 0 (got 0)");
  ExpectInvalid([] { GlennMarsAtmosphere m({.gamma = kNaN}); }, "gamma");
  ExpectInvalid([] { GlennMarsAtmosphere m({.gamma = 1.29, .max_alt = -1.0}); }, "max_alt must be > 0");
  ExpectInvalid([] { GlennMarsAtmosphere m({.gamma = 1.29, .max_alt = kInf}); }, "max_alt");
  // The fit reaches 0 K at (273.1 - 23.4) / 0.00222 = 112477 m.
  ExpectInvalid([] { GlennMarsAtmosphere m({.gamma = 1.29, .max_alt = 120000.0}); }, "max_alt must be <");
  EXPECT_NO_THROW(GlennMarsAtmosphere({.gamma = 1.29, .max_alt = 100000.0}));
}

// ---------------------------------------------------------------- Exponential

TEST(ExponentialAtmosphereNominal, SurfaceValues) {
  const ExponentialAtmosphere m;
  const AtmosphereState s = m.Evaluate(At(0.0));
  EXPECT_DOUBLE_EQ(s.density, 0.020);
  EXPECT_NEAR(s.pressure, 802.956, 1e-9);         // 0.020 * 191.18 * 210
  EXPECT_NEAR(s.speed_of_sound, 227.57562, 1e-5);  // sqrt(1.29 * 191.18 * 210)
  EXPECT_DOUBLE_EQ(s.temperature, 210.0);
  EXPECT_DOUBLE_EQ(s.gas_constant, 191.18);
  EXPECT_DOUBLE_EQ(s.gamma, 1.29);
  EXPECT_NEAR(s.ddensity_dalt, -0.020 / 11100.0, 1e-18);
  EXPECT_EQ(m.Name(), "exponential");
}

TEST(ExponentialAtmosphereNominal, OneScaleHeightIsRho0OverE) {
  const AtmosphereState s = ExponentialAtmosphere().Evaluate(At(11100.0));
  EXPECT_NEAR(s.density, 0.020 / 2.718281828459045, 1e-16);
  EXPECT_NEAR(s.density, 7.3575888e-3, 1e-10);
  EXPECT_NEAR(s.pressure, 7.3575888e-3 * 191.18 * 210.0, 1e-5);
  EXPECT_DOUBLE_EQ(s.dspeed_of_sound_dalt, 0.0);
}

TEST(ExponentialAtmosphereNominal, CustomConfigUsed) {
  const ExponentialAtmosphere m({.rho0 = 0.015, .scale_height = 10000.0, .temperature = 200.0,
                                 .gas_constant = 188.9, .gamma = 1.3});
  const AtmosphereState s = m.Evaluate(At(20000.0));
  EXPECT_NEAR(s.density, 0.015 * std::exp(-2.0), 1e-16);
  EXPECT_NEAR(s.speed_of_sound, std::sqrt(1.3 * 188.9 * 200.0), 1e-12);
}

TEST(ExponentialAtmosphereNominal, GradientsMatchFiniteDifference) {
  const ExponentialAtmosphere m;
  for (double h : {0.0, 11100.0, 40000.0, 80000.0, 125000.0}) ExpectGradientsMatchFiniteDifference(m, h);
}

TEST(ExponentialAtmosphereOffNominal, NegativeScaleHeightThrows) {
  try {
    ExponentialAtmosphere m({.scale_height = -3.0});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "exponential atmosphere: scale_height must be > 0 (got -3)");
  }
}

TEST(ExponentialAtmosphereOffNominal, EveryFieldValidated) {
  ExpectInvalid([] { ExponentialAtmosphere m({.rho0 = 0.0}); }, "rho0 must be > 0 (got 0)");
  ExpectInvalid([] { ExponentialAtmosphere m({.rho0 = kNaN}); }, "rho0");
  ExpectInvalid([] { ExponentialAtmosphere m({.scale_height = kInf}); }, "scale_height");
  ExpectInvalid([] { ExponentialAtmosphere m({.temperature = -1.0}); }, "temperature must be > 0");
  ExpectInvalid([] { ExponentialAtmosphere m({.gas_constant = 0.0}); }, "gas_constant must be > 0");
  ExpectInvalid([] { ExponentialAtmosphere m({.gamma = kNaN}); }, "gamma must be > 0");
}

// ---------------------------------------------------------------- Blend

std::unique_ptr<BlendedAtmosphere> GlennToExponential(double start, double end) {
  return std::make_unique<BlendedAtmosphere>(std::make_unique<GlennMarsAtmosphere>(),
                                             std::make_unique<ExponentialAtmosphere>(), start, end);
}

void ExpectSameState(const AtmosphereState& a, const AtmosphereState& b) {
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.ddensity_dalt, b.ddensity_dalt);
  EXPECT_EQ(a.pressure, b.pressure);
  EXPECT_EQ(a.temperature, b.temperature);
  EXPECT_EQ(a.speed_of_sound, b.speed_of_sound);
  EXPECT_EQ(a.dspeed_of_sound_dalt, b.dspeed_of_sound_dalt);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.gas_constant, b.gas_constant);
}

TEST(BlendedAtmosphereNominal, NameJoinsComponents) {
  EXPECT_EQ(GlennToExponential(30e3, 50e3)->Name(), "glenn+exponential");
}

TEST(BlendedAtmosphereNominal, EqualsLowerBelowStartExactly) {
  const auto m = GlennToExponential(30e3, 50e3);
  const GlennMarsAtmosphere glenn;
  for (double h : {0.0, 6999.9, 7000.1, 10000.0, 29999.0, 30000.0}) {
    ExpectSameState(m->Evaluate(At(h)), glenn.Evaluate(At(h)));
  }
  EXPECT_NEAR(m->Evaluate(At(10000.0)).density, 6.5028e-3, 0.5e-7);  // Glenn worked value
}

TEST(BlendedAtmosphereNominal, EqualsUpperAboveEndExactly) {
  const auto m = GlennToExponential(30e3, 50e3);
  const ExponentialAtmosphere expo;
  for (double h : {50000.0, 50001.0, 80000.0, 130000.0}) {
    ExpectSameState(m->Evaluate(At(h)), expo.Evaluate(At(h)));
  }
  EXPECT_NEAR(m->Evaluate(At(55500.0)).density, 0.020 * std::exp(-5.0), 1e-17);  // 5 H
}

TEST(BlendedAtmosphereNominal, QuarterAndMidpointByHand) {
  const auto m = GlennToExponential(30e3, 50e3);
  // h = 35 km: s = 0.25, w = 3 s^2 - 2 s^3 = 0.15625. Glenn T = -23.4 - 77.7 + 273.1 = 172 K.
  {
    const double w = 0.15625;
    const GlennByHand g = Glenn(35000.0);
    const double rho_u = 0.020 * std::exp(-35000.0 / 11100.0);
    const AtmosphereState s = m->Evaluate(At(35000.0));
    EXPECT_NEAR(s.temperature, 172.0 + w * (210.0 - 172.0), 1e-9);
    EXPECT_NEAR(s.temperature, 177.9375, 1e-9);
    EXPECT_NEAR(s.gas_constant, 192.1 + w * (191.18 - 192.1), 1e-12);
    const double rho = std::exp((1.0 - w) * std::log(g.rho) + w * std::log(rho_u));
    EXPECT_NEAR(s.density, rho, 1e-12 * rho);
    EXPECT_NEAR(s.pressure, rho * (192.1 + w * (191.18 - 192.1)) * 177.9375, 1e-9 * s.pressure);
  }
  // h = 40 km: w = 0.5, density is the geometric mean; Glenn T = 160.9 K.
  {
    const GlennByHand g = Glenn(40000.0);
    const double rho_u = 0.020 * std::exp(-40000.0 / 11100.0);
    const AtmosphereState s = m->Evaluate(At(40000.0));
    EXPECT_NEAR(s.density, std::sqrt(g.rho * rho_u), 1e-12 * s.density);
    EXPECT_NEAR(s.temperature, 0.5 * (160.9 + 210.0), 1e-9);
    EXPECT_NEAR(s.gas_constant, 191.64, 1e-12);
    EXPECT_NEAR(s.speed_of_sound, std::sqrt(1.29 * 191.64 * 185.45), 1e-9);
    EXPECT_NEAR(s.pressure, s.density * 191.64 * 185.45, 1e-9 * s.pressure);
  }
}

TEST(BlendedAtmosphereNominal, ContinuousValueAndSlopeAtBothEnds) {
  // Probe 1 micrometre either side of each end: any jump in value or slope
  // would show far above these tolerances (the real change over 2 um is < 3e-9).
  const auto m = GlennToExponential(30e3, 50e3);
  for (double edge : {30e3, 50e3}) {
    SCOPED_TRACE(edge);
    const AtmosphereState a = m->Evaluate(At(edge - 1e-6));
    const AtmosphereState b = m->Evaluate(At(edge + 1e-6));
    EXPECT_NEAR(a.density, b.density, 1e-9 * a.density);
    EXPECT_NEAR(a.ddensity_dalt, b.ddensity_dalt, 1e-9 * std::abs(a.ddensity_dalt));
    EXPECT_NEAR(a.temperature, b.temperature, 1e-8);
    EXPECT_NEAR(a.pressure, b.pressure, 1e-9 * a.pressure);
    EXPECT_NEAR(a.speed_of_sound, b.speed_of_sound, 1e-8);
    EXPECT_NEAR(a.dspeed_of_sound_dalt, b.dspeed_of_sound_dalt, 1e-12);
  }
}

TEST(BlendedAtmosphereNominal, GradientsMatchFiniteDifferenceInsideBlend) {
  const auto m = GlennToExponential(30e3, 50e3);
  for (double h : {20000.0, 30010.0, 33000.0, 40000.0, 46000.0, 49990.0, 60000.0}) {
    ExpectGradientsMatchFiniteDifference(*m, h);
  }
  // A blend whose lower component has a varying speed of sound on both ends.
  const BlendedAtmosphere lo_hi(std::make_unique<ExponentialAtmosphere>(), std::make_unique<GlennMarsAtmosphere>(),
                                2000.0, 12000.0);
  for (double h : {2500.0, 6990.0, 7010.0, 11000.0}) ExpectGradientsMatchFiniteDifference(lo_hi, h);
}

TEST(BlendedAtmosphereNominal, DensityMonotoneGlennToExponential30To50km) {
  const auto m = GlennToExponential(30e3, 50e3);
  double prev = m->Evaluate(At(30e3)).density;
  for (double h = 30010.0; h <= 50000.0; h += 10.0) {
    const AtmosphereState s = m->Evaluate(At(h));
    ASSERT_LT(s.density, prev) << "h = " << h;
    ASSERT_LT(s.ddensity_dalt, 0.0) << "h = " << h;
    prev = s.density;
  }
}

TEST(BlendedAtmosphereNominal, FactoryBlendsBelowGlennValidityLimit) {
  const auto m = MakeGlennExponentialAtmosphere();
  EXPECT_EQ(m->Name(), "glenn+exponential");
  EXPECT_DOUBLE_EQ(m->blend_start_alt(), 30000.0);
  EXPECT_DOUBLE_EQ(m->blend_end_alt(), 40000.0);
  EXPECT_NEAR(m->Evaluate(At(10000.0)).density, 6.5028e-3, 0.5e-7);
  EXPECT_NEAR(m->Evaluate(At(44400.0)).density, 0.020 * std::exp(-4.0), 1e-17);
  double prev = m->Evaluate(At(30e3)).density;
  for (double h = 30010.0; h <= 50000.0; h += 10.0) {
    const double rho = m->Evaluate(At(h)).density;
    ASSERT_LT(rho, prev) << "h = " << h;
    prev = rho;
  }
}

TEST(BlendedAtmosphereOffNominal, InvalidArgumentsThrow) {
  ExpectInvalid([] { GlennToExponential(50e3, 50e3); }, "blend_start_alt must be < blend_end_alt");
  ExpectInvalid([] { GlennToExponential(50e3, 30e3); }, "blend_start_alt must be < blend_end_alt");
  ExpectInvalid([] { GlennToExponential(kNaN, 30e3); }, "blend_start_alt must be finite");
  ExpectInvalid([] { GlennToExponential(30e3, kInf); }, "blend_end_alt must be finite");
  ExpectInvalid([] { BlendedAtmosphere m(nullptr, std::make_unique<ExponentialAtmosphere>(), 0.0, 1.0); },
                "lower model");
  ExpectInvalid([] { BlendedAtmosphere m(std::make_unique<ExponentialAtmosphere>(), nullptr, 0.0, 1.0); },
                "upper model");
  ExpectInvalid([] { MakeGlennExponentialAtmosphere({}, {}, 0.0); }, "blend_width must be > 0");
}

// ---------------------------------------------------------------- Wind

TEST(WindNominal, NoWindIsZero) {
  const NoWind w;
  EXPECT_EQ(w.WindP({Vec3(3.4e6, 1.0e5, -2.0e5), 100.0}), Vec3::Zero());
  EXPECT_EQ(w.Name(), "none");
}

// ---------------------------------------------------------------- Flight condition

TEST(FlightConditionNominal, BodyAtRestInRotatingFrameHasZeroAirspeed) {
  const double w = 7.088218e-5;  // Mars rotation rate (NSSDC)
  const Vec3 p(1.2e6, -3.1e6, 0.8e6);
  const Vec3 v(w * 3.1e6, w * 1.2e6, 0.0);  // omega x p = w (-p_y, p_x, 0), by hand
  AtmosphereState atm;
  atm.density = 0.01;
  atm.speed_of_sound = 230.0;
  const FlightCondition fc = ComputeFlightCondition(p, v, w, Vec3::Zero(), atm);
  EXPECT_NEAR(fc.airspeed, 0.0, 1e-9);
  EXPECT_NEAR(fc.mach, 0.0, 1e-11);
  EXPECT_NEAR(fc.qbar, 0.0, 1e-15);
}

TEST(FlightConditionNominal, KnownCaseByHand) {
  // omega = 1e-4 rad/s, p = (3e6, 0, 1e6): omega x p = (0, 300, 0) (z is along the axis).
  // v = (0, 700, 0), wind = (-300, 0, 0): v_air = (300, 400, 0), |v_air| = 500.
  // a = 250 -> Mach 2; rho = 0.01 -> qbar = 0.5 * 0.01 * 500^2 = 1250 Pa.
  AtmosphereState atm;
  atm.density = 0.01;
  atm.speed_of_sound = 250.0;
  const FlightCondition fc =
      ComputeFlightCondition(Vec3(3e6, 0.0, 1e6), Vec3(0.0, 700.0, 0.0), 1e-4, Vec3(-300.0, 0.0, 0.0), atm);
  EXPECT_NEAR(fc.v_air_N.x(), 300.0, 1e-9);
  EXPECT_NEAR(fc.v_air_N.y(), 400.0, 1e-9);
  EXPECT_NEAR(fc.v_air_N.z(), 0.0, 1e-9);
  EXPECT_NEAR(fc.airspeed, 500.0, 1e-9);
  EXPECT_NEAR(fc.mach, 2.0, 1e-12);
  EXPECT_NEAR(fc.qbar, 1250.0, 1e-8);
}

TEST(FlightConditionOffNominal, ZeroSpeedOfSoundGivesZeroMach) {
  const FlightCondition fc =
      ComputeFlightCondition(Vec3(3e6, 0.0, 0.0), Vec3(100.0, 0.0, 0.0), 0.0, Vec3::Zero(), AtmosphereState{});
  EXPECT_NEAR(fc.airspeed, 100.0, 1e-12);
  EXPECT_EQ(fc.mach, 0.0);
  EXPECT_EQ(fc.qbar, 0.0);
}

}  // namespace
}  // namespace edl::env
