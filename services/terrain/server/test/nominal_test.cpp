#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "edl/terrain/nominal.hpp"
#include "edl/test_util.hpp"
#include "edl/terrain/oracle.hpp"

namespace edl::terrain {
namespace {

constexpr double kR = 3389.5e3;
const double kLat = 19.1 * kDegToRad, kLon = -33.2 * kDegToRad;

// A descent on a parachute near the ground, in the local frame at (kLat,
// kLon): 1000 m up, 30 m/s north decelerating at 10 m/s^2 (0 at t = 3 s),
// 60 m/s down, the body pitching about east at 10 deg/s. Exact kinematics.
struct Descent {
  Mat3 R_PL = RotationPL(kLat, kLon);
  Vec3 p0 = FromSpherical(kLat, kLon, kR + 1000.0);
  Quat q0 = Quat(R_PL * Eigen::AngleAxisd(-0.5 * kPi, Vec3::UnitY()).toRotationMatrix());  // body x down
  double w = 10.0 * kDegToRad;
  NominalSample At(double t) const {
    NominalSample s;
    s.t = t;
    s.p_PB_P = p0 + R_PL * Vec3(30.0 * t - 5.0 * t * t, 0.0, 60.0 * t);
    s.v_PB_P = R_PL * Vec3(30.0 - 10.0 * t, 0.0, 60.0);
    s.q_PB = Quat(Eigen::AngleAxisd(w * t, R_PL.col(1))) * q0;
    return s;
  }
};

TEST(NominalTrajectory, HermiteAndSlerpAreExactForConstantAccelerationAndRate) {
  const Descent d;
  std::vector<NominalSample> s;
  for (int i = 0; i <= 6; ++i) s.push_back(d.At(0.5 * i));
  const NominalTrajectory n(s);
  for (const double t : {0.0, 0.13, 0.77, 1.5, 2.49, 3.0}) {
    const NominalSample a = n.At(t), b = d.At(t);
    EXPECT_LT((a.p_PB_P - b.p_PB_P).norm(), 1e-6) << t;
    EXPECT_LT((a.v_PB_P - b.v_PB_P).norm(), 1e-9) << t;
    EXPECT_LT(a.q_PB.angularDistance(b.q_PB), 1e-12) << t;
  }
  // Past the end: a straight line from the last sample, attitude held.
  const NominalSample e = n.At(4.0), last = d.At(3.0);
  EXPECT_LT((e.p_PB_P - (last.p_PB_P + last.v_PB_P)).norm(), 1e-6);
  EXPECT_LT(e.q_PB.angularDistance(last.q_PB), 1e-12);
}

// The Oracle with the nominal trajectory predicts the footprint a body 50 m
// east of the nominal will have 2 s later exactly (the nominal's motion is
// the body's); holding velocity and attitude misses it by the deceleration's
// 0.5 a tau^2 = 20 m and the 20 deg of pitch the body turns through.
TEST(NominalTrajectory, OracleFollowsTheNominalMotion) {
  const Descent d;
  std::vector<NominalSample> s;
  for (int i = 0; i <= 10; ++i) s.push_back(d.At(0.5 * i));
  OracleConfig c;
  c.reference_radius = kR;
  c.relief = 0.0;
  const Oracle straight(c);
  c.nominal[1] = std::make_shared<const NominalTrajectory>(s);
  const Oracle nominal(c);
  InstrumentPointing p;
  p.name = "radar";
  p.body_id = 1;
  p.body_frame = true;
  p.boresight_B = Vec3(1.0, 0.0, 0.0);
  p.max_range = 5000.0;
  const double t = 1.0, tau = 2.0;
  auto state = [&](double tt) {
    const NominalSample n = d.At(tt);
    return BodyKinematics{1, n.p_PB_P + d.R_PL.col(1) * 50.0, n.v_PB_P, n.q_PB};
  };
  const Footprint truth = straight.FootprintAt(t + tau, 0.0, state(t + tau), p);
  const Footprint f_nom = nominal.FootprintAt(t, tau, state(t), p);
  const Footprint f_str = straight.FootprintAt(t, tau, state(t), p);
  auto ground = [](const Footprint& a, const Footprint& b) {
    return kR * std::hypot(a.lat - b.lat, (a.lon - b.lon) * std::cos(a.lat));
  };
  ASSERT_TRUE(truth.on_ground);
  EXPECT_LT(ground(f_nom, truth), 1e-3);
  EXPECT_NEAR(f_nom.range, truth.range, 1e-3);
  EXPECT_GT(ground(f_str, truth), 100.0);  // 20 deg of pitch at ~900 m: ~300 m
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/edl-nominal-" + std::to_string(::getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ReadError(const std::string& path) {
  return test::ThrownMessage<std::runtime_error>([&] { ReadNominalTrajectory(path, 7.088218e-5); });
}

const char kHeader[] = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,lat_deg,lon_deg,yaw_deg,pitch_deg,roll_deg\n";

TEST(NominalTrajectory, ReadsTelemetryColumnsInThePlanetFixedFrame) {
  // Inertial samples on the equator at lon 0 at t = 0 and, 100 s later, where
  // the planet has turned by w 100 s: the same planet-fixed point (fixed on
  // the surface, co-rotating), body x pointing down (pitch -90 deg).
  const double w = 7.088218e-5, r = kR + 500.0;
  char line[512];
  std::string text = std::string("# a comment\nextra,") + kHeader;
  for (const double t : {0.0, 100.0}) {
    const double th = w * t;
    std::snprintf(line, sizeof line, "9,%.17g,%.17g,%.17g,0,%.17g,%.17g,0,0,0,0,-90,0\n", t, r * std::cos(th), r * std::sin(th),
                  -w * r * std::sin(th), w * r * std::cos(th));
    text += line;
  }
  const NominalTrajectory n = ReadNominalTrajectory(WriteFile("ok.csv", text), w);
  ASSERT_EQ(n.size(), 2U);
  const NominalSample s = n.At(100.0);
  EXPECT_LT((s.p_PB_P - Vec3(r, 0.0, 0.0)).norm(), 1e-6);
  EXPECT_LT(s.v_PB_P.norm(), 1e-9);
  EXPECT_LT((s.q_PB * Vec3::UnitX() - Vec3(-1.0, 0.0, 0.0)).norm(), 1e-12);  // down at (0, 0) is -x of P
}

TEST(NominalTrajectoryOffNominal, BadFilesAreErrorsNamingFileAndLine) {
  EXPECT_NE(ReadError("/nonexistent/nominal.csv").find("cannot open"), std::string::npos);
  const std::string no_col = WriteFile("nocol.csv", "t_s,x_m\n0,1\n");
  EXPECT_NE(ReadError(no_col).find(no_col + ":1: no column 'y_m'"), std::string::npos);
  const std::string bad = WriteFile("bad.csv", std::string(kHeader) + "0,1,2,3,4,5,6,7,8,9,10,11\n1,1,2,x,4,5,6,7,8,9,10,11\n");
  EXPECT_NE(ReadError(bad).find(bad + ":3: column 'z_m': not a finite number"), std::string::npos);
  const std::string back = WriteFile("back.csv", std::string(kHeader) + "1,1,2,3,4,5,6,7,8,9,10,11\n1,1,2,3,4,5,6,7,8,9,10,11\n");
  EXPECT_NE(ReadError(back).find(back + ":3: t_s = 1.000000 does not come after"), std::string::npos);
  const std::string one = WriteFile("one.csv", std::string(kHeader) + "1,1,2,3,4,5,6,7,8,9,10,11\n");
  EXPECT_NE(ReadError(one).find("at least 2 samples"), std::string::npos);
  EXPECT_NE(ReadError(WriteFile("empty.csv", "")).find("empty nominal trajectory file"), std::string::npos);
}

}  // namespace
}  // namespace edl::terrain
