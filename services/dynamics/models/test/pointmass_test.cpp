// Unit tests for edl_pointmass. Expected values are computed independently
// (closed forms, hand arithmetic, reference tables), never from the model.
// Mars constants: NSSDC Mars Fact Sheet; Pathfinder CD table and reference
// area: Spencer et al., J. Spacecraft and Rockets 36(3), 1999 (both as in
// /work/shared/reference/mars-and-pathfinder.md).
#include "edl/dyn/local_atmosphere.hpp"
#include "edl/dyn/mach_table.hpp"
#include "edl/dyn/pointmass.hpp"

#include <gtest/gtest.h>

#include "edl/test_util.hpp"
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace edl::dyn {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMarsGm = 4.282837e13;   // NSSDC
constexpr double kMarsR = 3389.5e3;       // NSSDC mean radius
constexpr double kMarsW = 7.088218e-5;    // NSSDC rotation rate

using edl::test::InvalidArgumentMessage;

std::string WriteTempFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("edl_pointmass_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

PointMassConfig VacuumConfig() {
  PointMassConfig c;
  c.cd_table = MachTable({0.0}, {1.5});
  return c;
}

// ---------------------------------------------------------------- MachTable

TEST(MachTableNominal, InterpolatesOnAndBetweenGridPoints) {
  const MachTable t({2.0, 3.0, 5.0}, {1.0, 1.6, 1.2});
  EXPECT_DOUBLE_EQ(t.Evaluate(2.0), 1.0);
  EXPECT_DOUBLE_EQ(t.Evaluate(3.0), 1.6);
  EXPECT_DOUBLE_EQ(t.Evaluate(5.0), 1.2);
  EXPECT_NEAR(t.Evaluate(2.5), 1.3, 1e-15);   // (1.0 + 1.6) / 2
  EXPECT_NEAR(t.Evaluate(4.5), 1.3, 1e-15);   // 1.6 + 0.75 * (1.2 - 1.6)
  EXPECT_NEAR(t.Evaluate(2.25), 1.15, 1e-15);
}

TEST(MachTableNominal, HoldsEndValuesBeyondTheTable) {
  const MachTable t({2.0, 3.0, 5.0}, {1.0, 1.6, 1.2});
  EXPECT_EQ(t.Evaluate(0.0), 1.0);
  EXPECT_EQ(t.Evaluate(-3.0), 1.0);
  EXPECT_EQ(t.Evaluate(40.0), 1.2);
  const MachTable one({7.0}, {0.9});
  EXPECT_EQ(one.Evaluate(1.0), 0.9);
  EXPECT_EQ(one.Evaluate(70.0), 0.9);
  EXPECT_TRUE(std::isnan(t.Evaluate(kNaN)));
}

TEST(MachTableOffNominal, NonIncreasingMachThrows) {
  const std::string equal =
      InvalidArgumentMessage([] { MachTable({1.0, 2.0, 2.0}, {1.0, 1.0, 1.0}); });
  EXPECT_NE(equal.find("row 2"), std::string::npos) << equal;
  EXPECT_NE(equal.find("increasing"), std::string::npos) << equal;
  const std::string down = InvalidArgumentMessage([] { MachTable({3.0, 2.0}, {1.0, 1.0}); });
  EXPECT_NE(down.find("row 1"), std::string::npos) << down;
}

TEST(MachTableOffNominal, BadValuesThrow) {
  EXPECT_THROW(MachTable({}, {}), std::invalid_argument);
  EXPECT_THROW(MachTable({1.0, 2.0}, {1.0}), std::invalid_argument);
  const std::string neg = InvalidArgumentMessage([] { MachTable({1.0, 2.0}, {1.0, -0.1}); });
  EXPECT_NE(neg.find("row 1"), std::string::npos) << neg;
  const std::string nan = InvalidArgumentMessage([] { MachTable({kNaN}, {1.0}); });
  EXPECT_NE(nan.find("row 0"), std::string::npos) << nan;
  EXPECT_THROW(MachTable({1.0}, {std::numeric_limits<double>::infinity()}), std::invalid_argument);
  EXPECT_THROW(MachTable().Evaluate(1.0), std::logic_error);
}

TEST(MachTableNominal, CsvWithCommentsAndBlankLinesLoads) {
  const std::string path = WriteTempFile("ok.csv",
                                         "# a comment\n"
                                         "\n"
                                         " mach , cd \r\n"
                                         "1, 2.5   # inline comment\n"
                                         "\n"
                                         "3,+1.5e0\n");
  const MachTable t = MachTable::FromCsvFile(path);
  EXPECT_EQ(t.mach(), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(t.cd(), (std::vector<double>{2.5, 1.5}));
  EXPECT_NEAR(t.Evaluate(2.0), 2.0, 1e-15);
  std::filesystem::remove(path);
}

TEST(MachTableOffNominal, CsvMissingFileNamesPath) {
  const std::string path = "/nonexistent/dir/no_such_cd.csv";
  const std::string msg = InvalidArgumentMessage([&] { MachTable::FromCsvFile(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
}

TEST(MachTableOffNominal, CsvBadRowNamesFileAndLine) {
  const std::string path = WriteTempFile("bad.csv",
                                         "# line 1\n"
                                         "mach,cd\n"
                                         "1.0,1.5\n"
                                         "\n"
                                         "# line 5\n"
                                         "1.2,1.5\n"
                                         "1.5,abc\n");
  const std::string msg = InvalidArgumentMessage([&] { MachTable::FromCsvFile(path); });
  EXPECT_EQ(msg, path + ":7: expected 2 numbers 'mach,cd', got '1.5,abc'");
  std::filesystem::remove(path);

  const std::string three = WriteTempFile("three.csv", "mach,cd\n1,2,3\n");
  EXPECT_NE(InvalidArgumentMessage([&] { MachTable::FromCsvFile(three); }).find(three + ":2:"),
            std::string::npos);
  std::filesystem::remove(three);

  const std::string noheader = WriteTempFile("noheader.csv", "1.0,1.5\n");
  EXPECT_NE(InvalidArgumentMessage([&] { MachTable::FromCsvFile(noheader); })
                .find(noheader + ":1: expected header"),
            std::string::npos);
  std::filesystem::remove(noheader);
}

TEST(MachTableOffNominal, CsvNonIncreasingMachNamesLine) {
  const std::string path = WriteTempFile("dec.csv", "mach,cd\n1,1\n2,1\n2,1.1\n");
  const std::string msg = InvalidArgumentMessage([&] { MachTable::FromCsvFile(path); });
  EXPECT_NE(msg.find(path + ":4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("increasing"), std::string::npos) << msg;
  std::filesystem::remove(path);
}

TEST(MachTableNominal, PathfinderCsvEqualsReference) {
  // Spencer et al. 1999, pre-flight aerodatabase along the flown path.
  const std::vector<double> mach{1.8, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20};
  const std::vector<double> cd{1.548, 1.551, 1.584, 1.610, 1.616, 1.612,
                               1.621, 1.646, 1.669, 1.701, 1.706};
  const MachTable t = MachTable::FromCsvFile(std::string(EDL_SCENARIO_DATA_DIR) +
                                             "/pathfinder_cd.csv");
  EXPECT_EQ(t.mach(), mach);
  EXPECT_EQ(t.cd(), cd);
  EXPECT_NEAR(t.Evaluate(7.0), 0.5 * (1.612 + 1.621), 1e-15);
}

// ---------------------------------------------------------- LocalAtmosphere

TEST(LocalAtmosphereNominal, ExponentialProfileIsExtrapolatedExactly) {
  const double rho0 = 0.020, H = 11.1e3;  // NSSDC exponential Mars atmosphere
  LocalAtmosphere a;
  a.alt0 = 30e3;
  a.density = rho0 * std::exp(-a.alt0 / H);
  a.ddensity_dalt = -a.density / H;
  for (double alt : {0.0, 25e3, 30e3, 31.5e3, 60e3, 125e3}) {
    const double expected = rho0 * std::exp(-alt / H);
    EXPECT_NEAR(a.DensityAt(alt), expected, 1e-13 * expected) << alt;
  }
}

TEST(LocalAtmosphereNominal, ZeroDensityStaysZeroAndSoundSpeedIsLinearFloored) {
  LocalAtmosphere a;
  a.density = 0.0;
  a.ddensity_dalt = 1e-3;
  EXPECT_EQ(a.DensityAt(-5e3), 0.0);
  EXPECT_EQ(a.DensityAt(5e3), 0.0);
  a.alt0 = 1000.0;
  a.speed_of_sound = 230.0;
  a.dspeed_of_sound_dalt = -0.002;
  EXPECT_NEAR(a.SpeedOfSoundAt(6000.0), 220.0, 1e-12);
  EXPECT_NEAR(a.SpeedOfSoundAt(0.0), 232.0, 1e-12);
  EXPECT_EQ(a.SpeedOfSoundAt(1e9), LocalAtmosphere::kMinSpeedOfSound);
}

// ------------------------------------------------------------ configuration

TEST(PointMassOffNominal, InvalidConfigNamesField) {
  auto msg = [](auto mutate) {
    PointMassConfig c = VacuumConfig();
    mutate(c);
    return InvalidArgumentMessage([&] { PointMassDynamics d(c); });
  };
  EXPECT_NE(msg([](PointMassConfig& c) { c.reference_area = 0.0; }).find("reference_area"),
            std::string::npos);
  EXPECT_NE(msg([](PointMassConfig& c) { c.substeps = 0; }).find("substeps"), std::string::npos);
  EXPECT_NE(msg([](PointMassConfig& c) { c.planet.gm = -1.0; }).find("planet.gm"),
            std::string::npos);
  EXPECT_NE(msg([](PointMassConfig& c) { c.planet.reference_radius = kNaN; })
                .find("planet.reference_radius"),
            std::string::npos);
  EXPECT_NE(msg([](PointMassConfig& c) { c.cd_table = MachTable(); }).find("cd_table"),
            std::string::npos);
  const std::string chute = msg([](PointMassConfig& c) {
    c.parachutes = {{"drogue", 0.5, 10.0, 1.0}, {"main", 0.6, -2.0, 1.0}};
  });
  EXPECT_NE(chute.find("parachutes[1] ('main').area"), std::string::npos) << chute;
  EXPECT_NE(msg([](PointMassConfig& c) { c.parachutes = {{"d", 0.5, 10.0, -1.0}}; })
                .find("inflation_time"),
            std::string::npos);
  EXPECT_EQ(msg([](PointMassConfig& c) { c.planet.gm = 0.0; }), "");  // no gravity: allowed
}

TEST(PointMassOffNominal, InvalidStepInputsThrow) {
  PointMassConfig c = VacuumConfig();
  c.parachutes = {{"main", 0.6, 10.0, 1.0}};
  const PointMassDynamics d(c);
  const PointMassState s{Vec3(kMarsR + 1e5, 0, 0), Vec3(0, 3000, 0), 500.0};
  StepInputs in;
  EXPECT_NO_THROW(d.Step(s, 0.0, 1.0, in, nullptr));
  in.parachute_deploy_time = {1.0, 2.0};
  EXPECT_THROW(d.Step(s, 0.0, 1.0, in, nullptr), std::invalid_argument);
  in.parachute_deploy_time = {kNaN};
  EXPECT_THROW(d.Step(s, 0.0, 0.0, in, nullptr), std::invalid_argument);
  EXPECT_THROW(d.Step(s, 0.0, kNaN, in, nullptr), std::invalid_argument);
  PointMassState massless = s;
  massless.mass = 0.0;
  EXPECT_THROW(d.Step(massless, 0.0, 1.0, in, nullptr), std::invalid_argument);
  in.atmosphere.density = -1.0;
  EXPECT_THROW(d.EvaluateLoads(s, 0.0, in), std::invalid_argument);
}

// ------------------------------------------------------------ gravity, orbit

TEST(PointMassNominal, GravityIsInverseSquare) {
  const PointMassDynamics d(VacuumConfig());
  const Vec3 p(1.0e6, -2.0e6, 3.0e6);
  const double r = std::sqrt(1.0 + 4.0 + 9.0) * 1e6;
  const double g = kMarsGm / (r * r);
  const auto der = d.EvaluateDerivative({p, Vec3(1, 2, 3), 100.0}, 0.0, StepInputs{});
  const Vec3 expected = -g * p / r;
  EXPECT_NEAR((der.dv_N - expected).norm(), 0.0, 1e-14 * g);
  EXPECT_EQ(der.dp_N, Vec3(1, 2, 3));
  EXPECT_EQ(der.dmass, 0.0);
}

// Circular 400 km orbit, inclined 30 deg: Step(dt = 1 s) with 10 RK4
// sub-steps (h = 0.1 s) closes after 10 periods to well under 1 m.
TEST(PointMassNominal, CircularOrbitClosesAfterTenPeriods) {
  const PointMassDynamics d(VacuumConfig());
  const double r = kMarsR + 400e3;
  const double v = std::sqrt(kMarsGm / r);
  const double period = 2.0 * kPi * std::sqrt(r * r * r / kMarsGm);
  const double inc = 30.0 * kDegToRad;
  const PointMassState s0{Vec3(r, 0, 0), Vec3(0, v * std::cos(inc), v * std::sin(inc)), 585.3};
  const StepInputs in;  // vacuum
  const double t_end = 10.0 * period;
  const double dt = 1.0;
  PointMassState s = s0;
  double t = 0.0;
  PointMassDynamics::Effort effort{};
  while (t < t_end) {
    const double step = std::min(dt, t_end - t);
    if (step <= 0.0) break;
    s = d.Step(s, t, step, in, &effort);
    t += step;
  }
  EXPECT_EQ(effort.substeps, 10u);
  EXPECT_EQ(effort.rhs_evals, 40u);
  RecordProperty("closure_m", std::to_string((s.p_N - s0.p_N).norm()));
  EXPECT_LT((s.p_N - s0.p_N).norm(), 1.0);
  EXPECT_LT((s.v_N - s0.v_N).norm(), 1e-3);
  EXPECT_EQ(s.mass, s0.mass);
}

// Eccentric orbit (periapsis 400 km, apoapsis 4000 km altitude): specific
// energy and angular momentum after one period equal their initial values
// (computed from the initial state by hand formulas) to 1e-10 relative.
TEST(PointMassNominal, EccentricOrbitConservesEnergyAndAngularMomentum) {
  const PointMassDynamics d(VacuumConfig());
  const double rp = kMarsR + 400e3, ra = kMarsR + 4000e3;
  const double a = 0.5 * (rp + ra);
  const double vp = std::sqrt(kMarsGm * (2.0 / rp - 1.0 / a));  // vis-viva
  const double energy0 = -kMarsGm / (2.0 * a);
  const double h0 = rp * vp;
  const double period = 2.0 * kPi * std::sqrt(a * a * a / kMarsGm);
  PointMassState s{Vec3(0, rp, 0), Vec3(-vp, 0, 0), 100.0};
  const StepInputs in;
  const int n = static_cast<int>(std::ceil(period));
  const double dt = period / n;
  for (int i = 0; i < n; ++i) s = d.Step(s, i * dt, dt, in, nullptr);
  const double energy = 0.5 * s.v_N.squaredNorm() - kMarsGm / s.p_N.norm();
  const Vec3 h = s.p_N.cross(s.v_N);
  EXPECT_NEAR(energy, energy0, 1e-10 * std::fabs(energy0));
  EXPECT_NEAR((h - Vec3(0, 0, h0)).norm(), 0.0, 1e-10 * h0);
  EXPECT_LT((s.p_N - Vec3(0, rp, 0)).norm(), 1.0);  // back at periapsis
}

// ------------------------------------------------------------------- drag

// No gravity, constant density and CD, non-rotating: dv/dt = -k v^2 with
// k = rho CD A / (2 m), so v(t) = v0 / (1 + k v0 t), x(t) = ln(1 + k v0 t) / k.
TEST(PointMassNominal, ConstantDensityDragMatchesClosedForm) {
  PointMassConfig c;
  c.planet.gm = 0.0;
  c.planet.rotation_rate = 0.0;
  c.reference_area = 5.526;
  c.cd_table = MachTable({5.0}, {1.6});
  const PointMassDynamics d(c);
  StepInputs in;
  in.atmosphere.density = 0.01;
  in.atmosphere.ddensity_dalt = 0.0;
  in.atmosphere.speed_of_sound = 220.0;
  const double m = 585.3, v0 = 1000.0;
  const double k = 0.01 * 1.6 * 5.526 / (2.0 * m);
  const Vec3 p0(kMarsR + 50e3, 0, 0);
  const Vec3 dir = Vec3(-1.0, 2.0, 0.5).normalized();
  PointMassState s{p0, v0 * dir, m};
  const double dt = 1.0;
  for (int i = 0; i < 100; ++i) s = d.Step(s, i * dt, dt, in, nullptr);
  const double t = 100.0;
  const double v_expected = v0 / (1.0 + k * v0 * t);
  const double x_expected = std::log1p(k * v0 * t) / k;
  EXPECT_NEAR(s.v_N.norm(), v_expected, 1e-9 * v_expected);
  EXPECT_NEAR((s.v_N - v_expected * dir).norm(), 0.0, 1e-9 * v_expected);
  EXPECT_NEAR((s.p_N - (p0 + x_expected * dir)).norm(), 0.0, 1e-9 * x_expected);
}

TEST(PointMassNominal, LoadsUseLocalDensityMachAndTable) {
  PointMassConfig c;
  c.planet.rotation_rate = 0.0;
  c.cd_table = MachTable({2.0, 4.0}, {1.0, 2.0});
  const PointMassDynamics d(c);
  const double H = 11.1e3, rho0 = 0.020;  // NSSDC exponential atmosphere
  StepInputs in;
  in.atmosphere.alt0 = 40e3;
  in.atmosphere.density = rho0 * std::exp(-40e3 / H);
  in.atmosphere.ddensity_dalt = -in.atmosphere.density / H;
  in.atmosphere.speed_of_sound = 200.0;
  in.atmosphere.dspeed_of_sound_dalt = 0.001;
  const double alt = 41e3;
  const Vec3 v(0.0, -600.0, 0.0);
  const PointMassState s{Vec3(0, 0, kMarsR + alt), v, 600.0};
  const auto l = d.EvaluateLoads(s, 0.0, in);
  const double rho = rho0 * std::exp(-alt / H);
  const double mach = 600.0 / 201.0;
  const double cd = 1.0 + 0.5 * (mach - 2.0);
  EXPECT_NEAR(l.mach, mach, 1e-12);
  EXPECT_NEAR(l.cd, cd, 1e-12);
  EXPECT_NEAR(l.drag_area, cd * 5.526, 1e-11);
  EXPECT_NEAR(l.qbar, 0.5 * rho * 600.0 * 600.0, 1e-10 * l.qbar);
  const Vec3 f = Vec3(0.0, 0.5 * rho * 600.0 * 600.0 * cd * 5.526, 0.0);
  EXPECT_NEAR((l.f_aero_N - f).norm(), 0.0, 1e-10 * f.norm());
  EXPECT_NEAR((l.a_sensed_N - f / 600.0).norm(), 0.0, 1e-10 * f.norm() / 600.0);
}

TEST(PointMassNominal, BodyAtRestInRotatingAtmosphereFeelsNoDrag) {
  PointMassConfig c;
  c.cd_table = MachTable({0.0}, {1.6});
  const PointMassDynamics d(c);
  StepInputs in;
  in.atmosphere.density = 0.015;
  in.atmosphere.speed_of_sound = 230.0;
  const Vec3 p = FromSpherical(22.6 * kDegToRad, -21.8 * kDegToRad, kMarsR + 10.0);
  const Vec3 v_corot(-kMarsW * p.y(), kMarsW * p.x(), 0.0);  // w x p with w = (0, 0, W)
  const auto rest = d.EvaluateLoads({p, v_corot, 585.3}, 0.0, in);
  EXPECT_NEAR(rest.f_aero_N.norm(), 0.0, 1e-12);
  EXPECT_NEAR(rest.qbar, 0.0, 1e-12);
  // At rest in N the body meets the co-rotating air at |w x p|.
  const auto inertial = d.EvaluateLoads({p, Vec3::Zero(), 585.3}, 0.0, in);
  const double u = kMarsW * std::hypot(p.x(), p.y());
  const Vec3 f_expected = 0.5 * 0.015 * u * 1.6 * 5.526 * v_corot;
  EXPECT_NEAR((inertial.f_aero_N - f_expected).norm(), 0.0, 1e-10 * f_expected.norm());
  // A wind equal to the inertial velocity cancels the drag too.
  in.atmosphere.wind_N = Vec3(3.0, -4.0, 1.0);
  const auto windy = d.EvaluateLoads({p, v_corot + in.atmosphere.wind_N, 585.3}, 0.0, in);
  EXPECT_NEAR(windy.f_aero_N.norm(), 0.0, 1e-12);
}

TEST(PointMassNominal, ParachuteDragAreaRampsLinearly) {
  PointMassConfig c;
  c.cd_table = MachTable({0.0}, {1.5});
  c.planet.rotation_rate = 0.0;  // so v_air = v_N
  c.parachutes = {{"drogue", 0.4, 12.5, 0.0}, {"main", 0.62, 40.0, 2.0}};
  const PointMassDynamics d(c);
  StepInputs in;
  in.atmosphere.density = 0.01;
  in.atmosphere.speed_of_sound = 230.0;
  const PointMassState s{Vec3(kMarsR + 8e3, 0, 0), Vec3(0, 300, -50), 585.3};
  const double base = 1.5 * 5.526, drogue = 0.4 * 12.5, main = 0.62 * 40.0;
  in.parachute_deploy_time = {kNaN, kNaN};
  EXPECT_NEAR(d.EvaluateLoads(s, 100.0, in).drag_area, base, 1e-12);
  in.parachute_deploy_time = {kNaN, 100.0};
  EXPECT_NEAR(d.EvaluateLoads(s, 99.0, in).drag_area, base, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 100.0, in).drag_area, base, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 100.5, in).drag_area, base + 0.25 * main, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 101.0, in).drag_area, base + 0.50 * main, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 102.0, in).drag_area, base + main, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 500.0, in).drag_area, base + main, 1e-12);
  in.parachute_deploy_time = {50.0, 100.0};  // zero inflation time: fully open at once
  EXPECT_NEAR(d.EvaluateLoads(s, 49.0, in).drag_area, base, 1e-12);
  EXPECT_NEAR(d.EvaluateLoads(s, 50.0, in).drag_area, base + drogue, 1e-12);
  const auto l = d.EvaluateLoads(s, 101.5, in);
  EXPECT_NEAR(l.drag_area, base + drogue + 0.75 * main, 1e-12);
  const double v2 = 300.0 * 300.0 + 50.0 * 50.0;
  const double f_expected = 0.5 * 0.01 * v2 * (base + drogue + 0.75 * main);
  EXPECT_NEAR(l.f_aero_N.norm(), f_expected, 1e-12 * f_expected);
}

TEST(PointMassNominal, StepIsDeterministicAndCountsEffort) {
  PointMassConfig c;
  c.cd_table = MachTable({1.8, 20.0}, {1.548, 1.706});
  c.parachutes = {{"main", 0.62, 40.0, 2.0}};
  c.substeps = 7;
  const PointMassDynamics d(c);
  StepInputs in;
  in.atmosphere.alt0 = 60e3;
  in.atmosphere.density = 1e-4;
  in.atmosphere.ddensity_dalt = -1e-4 / 8e3;
  in.atmosphere.speed_of_sound = 200.0;
  in.atmosphere.wind_N = Vec3(10, -5, 0);
  in.parachute_deploy_time = {0.3};
  const PointMassState s{Vec3(kMarsR + 60e3, 1e3, -2e3), Vec3(-500, 5000, 100), 585.3};
  PointMassDynamics::Effort e1{}, e2{};
  const auto a = d.Step(s, 0.0, 1.0, in, &e1);
  const auto b = d.Step(s, 0.0, 1.0, in, &e2);
  EXPECT_EQ(std::memcmp(a.p_N.data(), b.p_N.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(a.v_N.data(), b.v_N.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(e1.substeps, 7u);
  EXPECT_EQ(e1.rhs_evals, 28u);
  EXPECT_NE(a.v_N, s.v_N);
}

}  // namespace
}  // namespace edl::dyn
