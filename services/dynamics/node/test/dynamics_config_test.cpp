// Unit tests of the dynamics node's scenario parsing (ParseDynamicsConfig)
// and initial states (InitialBodyStates): nominal values against the scenario
// text, the published Pathfinder total mass (Spencer et al. 1999, 585.3 kg),
// the WGS-84 geodetic-to-Cartesian formula (NIMA TR8350.2 eq. 4-14), rigid
// attachment kinematics (p_C = p_P + R r, v_C = v_P + w x r) and the off-nominal
// inputs, each of which must name file:line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "dynamics_node.hpp"
#include "edl/config.hpp"

namespace edl::dyn {
namespace {

constexpr const char* kOrigin = "t.yaml";

// A small valid scenario: a root with thruster, aero and parachute, and one
// attached child. Off-nominal tests change one line of it.
const std::string kBase = R"(planet:
  preset: mars
atmosphere:
  model: exponential
vehicle:
  integrator: {method: rk4, substeps: 2}
  bodies:
    - name: root
      dof: 6
      mass_kg: 100
      com_m: [0.1, 0, 0]
      inertia_kgm2: {xx: 10, yy: 12, zz: 14}
      thrusters:
        - {name: t1, position_m: [-1, 0, 0], direction: [-1, 0, 0], max_thrust_n: 100, isp_s: 200}
      aero:
        model: constant_cd
        cd: 1.0
        reference: {area_m2: 1.0}
      parachutes:
        - {name: chute, cd: 0.5, diameter_m: 5}
      initial_state:
        lat_deg: 10
        lon_deg: 20
        alt_m: 50000
        v_ned_mps: [100, 50, 10]
        euler_deg: [30, 20, 10]
        w_body_degps: [3, -2, 1]
    - name: child
      parent: root
      pose: {position_m: [1, 0.5, -0.2], euler_deg: [90, 0, 0]}
      mass_kg: 10
      inertia_kgm2: {xx: 1, yy: 1, zz: 1}
      separation: {impulse_ns: [10, 0, 0]}
)";

DynamicsConfig Parse(const std::string& text) {
  const config::Document doc = config::LoadText(text, kOrigin);
  return ParseDynamicsConfig(config::RootOf(doc));
}

// `text` with the one occurrence of `from` replaced by `to`.
std::string Replace(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    throw std::logic_error("test bug: '" + from + "' must occur exactly once");
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// 1-based line of the first occurrence of `marker`.
int LineOf(const std::string& text, const std::string& marker) {
  const auto at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("test bug: no '" + marker + "'");
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

// Parsing `text` throws a ConfigError whose message starts with
// "t.yaml:<line>:<col>: <key>" and contains `what`.
void ExpectError(const std::string& text, int line, const std::string& key, const std::string& what) {
  try {
    Parse(text);
  } catch (const config::ConfigError& e) {
    const std::string msg = e.what();
    const std::string head = std::string(kOrigin) + ":" + std::to_string(line) + ":";
    EXPECT_EQ(msg.rfind(head, 0), 0u) << "expected '" << head << "...', got: " << msg;
    const auto col_end = msg.find(": ", head.size());
    ASSERT_NE(col_end, std::string::npos) << msg;
    EXPECT_EQ(msg.compare(col_end + 2, key.size(), key), 0) << "expected key '" << key << "' in: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "expected '" << what << "' in: " << msg;
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected config::ConfigError, got another exception: " << e.what();
    return;
  }
  ADD_FAILURE() << "expected config::ConfigError for:\n" << text;
}

Vec3 V(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
Quat Q(const std::array<double, 4>& a) { return Quat(a[0], a[1], a[2], a[3]); }

// --- nominal -----------------------------------------------------------------

TEST(DynamicsConfigPathfinder, ParsesThreeBodiesWithPublishedTotalMass) {
  const config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
  const DynamicsConfig cfg = ParseDynamicsConfig(config::RootOf(doc));
  ASSERT_EQ(cfg.bodies.size(), 3u);
  EXPECT_EQ(cfg.bodies[0].name, "entry_vehicle");
  EXPECT_EQ(cfg.bodies[1].name, "heatshield");
  EXPECT_EQ(cfg.bodies[2].name, "lander");
  const Vehicle v = BuildVehicle(cfg);
  // Spencer et al. 1999: entry mass 585.3 kg.
  EXPECT_NEAR(v.CompositeMassProperties(1).mass, 585.3, 1e-9);
  const auto states = InitialBodyStates(cfg, "run");
  ASSERT_EQ(states.size(), 3u);
  double mass_sum = 0.0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(states[i].body_id(), i + 1);
    EXPECT_EQ(states[i].body_name(), cfg.bodies[i].name);
    EXPECT_EQ(states[i].root_id(), 1u) << cfg.bodies[i].name;
    EXPECT_EQ(states[i].step(), 0u);
    EXPECT_EQ(states[i].dof(), 6);
    mass_sum += states[i].mass();
  }
  EXPECT_NEAR(mass_sum, 585.3, 1e-9);
  EXPECT_EQ(cfg.thruster_groups.at("retro").size(), 3u);
  EXPECT_FALSE(cfg.bodies[0].initial->form == InitialState::Form::kGeodetic);
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// `scale` on the Pathfinder aero map (a sum) and on its alternative: force
// and moment scale times the unscaled at several Mach and incidences; the
// heat shield's model and the parachute's cd untouched.
TEST(DynamicsConfigPathfinder, AeroScaleOnTheModelAndItsAlternative) {
  const std::string path = std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml";
  const std::string text = ReadFile(path);
  std::string scaled = Replace(text, "        model: sum\n", "        model: sum\n        scale: 1.15\n");
  scaled = Replace(scaled, "            model: constant_cd\n            cd: 1.0\n",
                   "            model: constant_cd\n            cd: 1.0\n            scale: 0.9\n");
  const config::Document d0 = config::LoadFile(path);
  // Same directory, so data/ resolves as for the file (LoadText has no !include; the
  // dynamics does not read the state machine).
  scaled = Replace(scaled, "statemachine: !include pathfinder_sequence.yaml", "");
  const config::Document d1 = config::LoadText(scaled, std::string(EDL_SOURCE_DIR) + "/scenarios/scaled.yaml");
  const DynamicsConfig c0 = ParseDynamicsConfig(config::RootOf(d0));
  const DynamicsConfig c1 = ParseDynamicsConfig(config::RootOf(d1));
  ASSERT_EQ(c1.bodies[0].aero.size(), 2u);
  EXPECT_EQ(c1.bodies[0].aero[1].name, "backshell");
  const double scales[] = {1.15, 0.9};
  for (std::size_t k = 0; k < 2; ++k) {
    const aero::AeroModel& m0 = *c0.bodies[0].aero[k].model;
    const aero::AeroModel& m1 = *c1.bodies[0].aero[k].model;
    EXPECT_EQ(m1.Name(), m0.Name());
    for (double mach : {0.8, 3.0, 12.0, 30.0}) {
      for (double alpha_deg : {0.0, 3.0, 9.0, 20.0}) {
        const double al = alpha_deg * kDegToRad;
        aero::FlowInput in;
        in.v_air_B = mach * 220.0 * Vec3(std::cos(al), 0.0, std::sin(al));
        in.w_B = Vec3(0.2, 0.03, -0.01);
        in.density = 3e-4;
        in.speed_of_sound = 220.0;
        in.temperature = 190.0;
        in.gas_constant = 191.18;
        in.gamma = 1.29;
        const aero::AeroOutput o0 = m0.Evaluate(in), o1 = m1.Evaluate(in);
        ASSERT_GT(o0.f_B.norm(), 0.0);
        EXPECT_NEAR((o1.f_B - scales[k] * o0.f_B).norm(), 0.0, 1e-14 * o0.f_B.norm()) << k << " M " << mach;
        EXPECT_NEAR((o1.m_B - scales[k] * o0.m_B).norm(), 0.0, 1e-14 * (o0.m_B.norm() + 1e-30)) << k << " M " << mach;
        EXPECT_EQ(o1.mach, o0.mach);
        EXPECT_EQ(o1.qbar, o0.qbar);
      }
    }
  }
  // The heat shield (no scale) and the parachute are as before.
  aero::FlowInput in;
  in.v_air_B = Vec3(500.0, 0.0, 0.0);
  in.density = 1e-3;
  in.speed_of_sound = 220.0;
  EXPECT_EQ(c1.bodies[1].aero[0].model->Evaluate(in).f_B, c0.bodies[1].aero[0].model->Evaluate(in).f_B);
  ASSERT_EQ(c1.bodies[0].parachutes.size(), 1u);
  EXPECT_EQ(c1.bodies[0].parachutes[0].config.cd.Evaluate(1.0), c0.bodies[0].parachutes[0].config.cd.Evaluate(1.0));
}

TEST(DynamicsConfigPathfinder, EntryStateAndWindAttitude) {
  const config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
  const DynamicsConfig cfg = ParseDynamicsConfig(config::RootOf(doc));
  const auto s = InitialBodyStates(cfg, "run");
  const Vec3 p = V(s[0].p_NB_N()), v = V(s[0].v_NB_N());
  // Entry interface of the scenario: radius 3522.2 km, inertial speed 7264.2 m/s,
  // inertial flight-path angle -14.0610 deg.
  EXPECT_NEAR(p.norm(), 3522.2e3, 1e-6);
  EXPECT_NEAR(v.norm(), 7264.2, 1e-9);
  EXPECT_NEAR(std::asin(p.normalized().dot(v.normalized())) * kRadToDeg, -14.0610, 1e-9);
  EXPECT_NEAR(std::atan2(p.z(), std::hypot(p.x(), p.y())) * kRadToDeg, 22.6303, 1e-9);
  // attitude: wind: body x along the planet-relative (air) velocity, zero bank
  // (body z in the plane of x and local down).
  const Quat q = Q(s[0].q_NB());
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  const Vec3 x_N = q * Vec3::UnitX(), z_N = q * Vec3::UnitZ();
  const Vec3 v_air = V(s[0].v_PB_P());  // P = N at t = 0, no wind
  const Vec3 w_P(0, 0, cfg.planet.rotation_rate);
  EXPECT_LT((v_air - (v - w_P.cross(p))).norm(), 1e-9);
  EXPECT_GT(x_N.dot(v_air.normalized()), 1.0 - 1e-12);
  const Vec3 down = -p.normalized();
  EXPECT_NEAR(z_N.dot(x_N.cross(down).normalized()), 0.0, 1e-12);
  EXPECT_GT(z_N.dot(down), 0.0);
  // spin_rpm: 2 about the symmetry axis.
  EXPECT_NEAR(s[0].w_NB_B()[0], 2.0 * 2.0 * kPi / 60.0, 1e-15);
  EXPECT_EQ(s[0].w_NB_B()[1], 0.0);
  EXPECT_EQ(s[0].w_NB_B()[2], 0.0);
}

TEST(DynamicsConfigPathfinder, AttachedBodiesStartAtTheRootThroughThePose) {
  const config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
  const DynamicsConfig cfg = ParseDynamicsConfig(config::RootOf(doc));
  const auto s = InitialBodyStates(cfg, "run");
  const Vec3 p0 = V(s[0].p_NB_N()), v0 = V(s[0].v_NB_N()), w0 = V(s[0].w_NB_B());
  const Quat q0 = Q(s[0].q_NB());
  // Poses of the scenario: heatshield at +0.15 m, lander at -0.1 m along x.
  const Vec3 r[3] = {Vec3::Zero(), Vec3(0.15, 0, 0), Vec3(-0.1, 0, 0)};
  for (int i = 1; i < 3; ++i) {
    EXPECT_LT((V(s[i].p_NB_N()) - (p0 + q0 * r[i])).norm(), 1e-8) << s[i].body_name();
    EXPECT_LT((V(s[i].v_NB_N()) - (v0 + q0 * w0.cross(r[i]))).norm(), 1e-10) << s[i].body_name();
    EXPECT_LT((V(s[i].w_NB_B()) - w0).norm(), 1e-15) << s[i].body_name();
    EXPECT_LT(Q(s[i].q_NB()).angularDistance(q0), 1e-12) << s[i].body_name();
  }
  // The spin makes the omega x r term non-zero for an off-axis point only;
  // here r is on the spin axis, so the velocities are equal.
  EXPECT_LT((V(s[1].v_NB_N()) - v0).norm(), 1e-12);
}

TEST(DynamicsConfigNominal, RotatedPoseGivesChildAttitudeAndRates) {
  const DynamicsConfig cfg = Parse(kBase);
  ASSERT_EQ(cfg.bodies.size(), 2u);
  EXPECT_EQ(cfg.bodies[1].definition.parent, std::optional<std::uint32_t>(1));
  const auto s = InitialBodyStates(cfg, "run");
  EXPECT_EQ(s[1].root_id(), 1u);
  const Vec3 p0 = V(s[0].p_NB_N()), v0 = V(s[0].v_NB_N()), w0 = V(s[0].w_NB_B());
  const Quat q0 = Q(s[0].q_NB());
  const Vec3 r(1, 0.5, -0.2);
  // Pose yaw 90 deg: child x = root y, child y = -root x.
  const Quat q_pose(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  EXPECT_LT((V(s[1].p_NB_N()) - (p0 + q0 * r)).norm(), 1e-8);
  EXPECT_LT((V(s[1].v_NB_N()) - (v0 + q0 * w0.cross(r))).norm(), 1e-10);
  EXPECT_GT((q0 * w0.cross(r)).norm(), 0.01);  // the omega x r term is exercised
  EXPECT_LT(Q(s[1].q_NB()).angularDistance(q0 * q_pose), 1e-12);
  // Same angular velocity, in the child's axes.
  EXPECT_LT((V(s[1].w_NB_B()) - q_pose.conjugate() * w0).norm(), 1e-15);
  EXPECT_NEAR(V(s[1].w_NB_B()).norm(), w0.norm(), 1e-15);
}

TEST(DynamicsConfigNominal, BodyRatesComeBackInBodyAxes) {
  const auto s = InitialBodyStates(Parse(kBase), "run");
  EXPECT_NEAR(s[0].w_NB_B()[0], 3.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(s[0].w_NB_B()[1], -2.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(s[0].w_NB_B()[2], 1.0 * kDegToRad, 1e-15);
  // spin_rpm adds about body x.
  const auto s2 = InitialBodyStates(
      Parse(Replace(kBase, "        w_body_degps: [3, -2, 1]\n", "        w_body_degps: [3, -2, 1]\n        spin_rpm: 6\n")),
      "run");
  EXPECT_NEAR(s2[0].w_NB_B()[0], 3.0 * kDegToRad + 6.0 * 2.0 * kPi / 60.0, 1e-15);
}

TEST(DynamicsConfigNominal, EulerAnglesRoundTrip) {
  const double triples[][3] = {{30, 20, 10}, {-120, 45, -60}, {170, -80, 135}, {0, 0, 179}, {-45, 89, 0}};
  for (const auto& e : triples) {
    for (const char* shape : {"sphere", "ellipsoid"}) {
      char line[128];
      std::snprintf(line, sizeof line, "        euler_deg: [%g, %g, %g]\n", e[0], e[1], e[2]);
      std::string text = Replace(kBase, "        euler_deg: [30, 20, 10]\n", line);
      text = Replace(text, "  preset: mars\n", std::string("  preset: mars\n  shape: ") + shape + "\n");
      const auto s = InitialBodyStates(Parse(text), "run");
      const double tol = std::abs(e[1]) > 85 ? 1e-6 : 1e-9;  // gimbal lock near pitch 90
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(s[0].euler_deg()[i], e[i], tol) << shape << " [" << e[0] << ", " << e[1] << ", " << e[2] << "]";
      }
    }
  }
}

TEST(DynamicsConfigNominal, EulerZeroPutsBodyAxesOnNorthEastDown) {
  // 3-2-1 from NED: all zero = x north, y east, z down. At lat 0, lon 0 of a
  // sphere: north = +z of P, east = +y, down = -x.
  std::string text = Replace(kBase, "        euler_deg: [30, 20, 10]\n", "        euler_deg: [0, 0, 0]\n");
  text = Replace(text, "        lat_deg: 10\n        lon_deg: 20\n", "        lat_deg: 0\n        lon_deg: 0\n");
  const auto s = InitialBodyStates(Parse(text), "run");
  const Quat q = Q(s[0].q_NB());
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_LT((q * Vec3::UnitY() - Vec3::UnitY()).norm(), 1e-12);
  EXPECT_LT((q * Vec3::UnitZ() + Vec3::UnitX()).norm(), 1e-12);
  // Yaw 90: x east.
  const auto s2 = InitialBodyStates(Parse(Replace(text, "euler_deg: [0, 0, 0]", "euler_deg: [90, 0, 0]")), "run");
  EXPECT_LT((Q(s2[0].q_NB()) * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
}

TEST(DynamicsConfigNominal, GeodeticStateRoundTripsOnSphereAndEllipsoid) {
  const double cases[][6] = {
      {10, 20, 50000, 100, 50, 10}, {-63.5, 201, 1234.5, -3, 7, 250}, {0, -90, 0, 0, 0, 0}, {89, 45, 8e5, 10, -20, 30}};
  for (const auto& c : cases) {
    for (const char* planet : {"preset: mars\n  shape: sphere", "preset: mars\n  shape: ellipsoid",
                               "preset: earth\n  shape: ellipsoid"}) {
      char st[256];
      std::snprintf(st, sizeof st, "        lat_deg: %.17g\n        lon_deg: %.17g\n        alt_m: %.17g\n"
                    "        v_ned_mps: [%.17g, %.17g, %.17g]\n", c[0], c[1], c[2], c[3], c[4], c[5]);
      std::string text = Replace(kBase, "        lat_deg: 10\n        lon_deg: 20\n        alt_m: 50000\n"
                                 "        v_ned_mps: [100, 50, 10]\n", st);
      text = Replace(text, "preset: mars", planet);
      const auto s = InitialBodyStates(Parse(text), "run");
      const double lon = std::remainder(c[1], 360.0);
      EXPECT_NEAR(s[0].lat_deg(), c[0], 1e-9) << planet << " lat " << c[0];
      EXPECT_NEAR(std::remainder(s[0].lon_deg() - lon, 360.0), 0.0, 1e-9) << planet << " lon " << c[1];
      EXPECT_NEAR(s[0].alt(), c[2], 1e-6) << planet << " alt " << c[2];
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[0].v_PB_L()[i], c[3 + i], 1e-9) << planet << " v_ned " << i;
    }
  }
}

TEST(DynamicsConfigNominal, WgsGeodeticPositionMatchesClosedForm) {
  // NIMA TR8350.2 eq. 4-14 at lat 45 deg, lon 0, h 0 on WGS-84:
  // N = a / sqrt(1 - e^2 sin^2 lat), x = N cos lat, z = N (1 - e^2) sin lat.
  std::string text = Replace(kBase, "preset: mars", "preset: earth");
  text = Replace(text, "        lat_deg: 10\n        lon_deg: 20\n        alt_m: 50000\n",
                 "        lat_deg: 45\n        lon_deg: 0\n        alt_m: 0\n");
  text = Replace(text, "v_ned_mps: [100, 50, 10]", "v_ned_mps: [0, 0, 0]");
  const auto s = InitialBodyStates(Parse(text), "run");
  EXPECT_NEAR(s[0].p_NB_N()[0], 4517590.8788, 1e-3);
  EXPECT_NEAR(s[0].p_NB_N()[1], 0.0, 1e-6);
  EXPECT_NEAR(s[0].p_NB_N()[2], 4487348.4088, 1e-3);
  // At rest relative to the Earth: inertial velocity w x r (7.292115e-5 rad/s).
  EXPECT_NEAR(s[0].v_NB_N()[1], 7.292115e-5 * 4517590.8788, 1e-6);
}

TEST(DynamicsConfigNominal, WindAttitudeOnGeodeticState) {
  const std::string text = Replace(kBase, "        euler_deg: [30, 20, 10]\n", "        attitude: wind\n");
  const auto s = InitialBodyStates(Parse(text), "run");
  const Vec3 x_N = Q(s[0].q_NB()) * Vec3::UnitX();
  EXPECT_GT(x_N.dot(V(s[0].v_PB_P()).normalized()), 1.0 - 1e-12);
  // Planet-relative velocity in NED (100, 50, 10): yaw atan2(50, 100), pitch
  // -asin(10 / |v|), roll 0.
  EXPECT_NEAR(s[0].euler_deg()[0], std::atan2(50.0, 100.0) * kRadToDeg, 1e-9);
  EXPECT_NEAR(s[0].euler_deg()[1], -std::asin(10.0 / std::sqrt(100.0 * 100 + 50 * 50 + 10 * 10)) * kRadToDeg, 1e-9);
  EXPECT_NEAR(s[0].euler_deg()[2], 0.0, 1e-9);
}

TEST(DynamicsConfigNominal, IntegratorMethodsByName) {
  for (const char* m : {"rk4", "rk8", "cvode_adams", "cvode_bdf", "arkode_erk"}) {
    const auto cfg = Parse(Replace(kBase, "method: rk4", std::string("method: ") + m));
    EXPECT_EQ(cfg.integrator.method, *MethodByName(m)) << m;
    EXPECT_EQ(cfg.integrator.substeps, 2);
  }
  EXPECT_FALSE(MethodByName("euler").has_value());
}

// --- off-nominal ---------------------------------------------------------------

TEST(DynamicsConfigOffNominal, SixDofBodyWithoutInertia) {
  const std::string t = Replace(kBase, "      inertia_kgm2: {xx: 10, yy: 12, zz: 14}\n", "");
  ExpectError(t, LineOf(t, "name: root"), "vehicle.bodies[0].inertia_kgm2", "inertia tensor");
}

TEST(DynamicsConfigOffNominal, ThreeDofBodyNeedsNoInertia) {
  std::string t = Replace(kBase, "      inertia_kgm2: {xx: 10, yy: 12, zz: 14}\n", "");
  t = Replace(t, "      dof: 6\n", "      dof: 3\n");
  EXPECT_NO_THROW(Parse(t));
}

TEST(DynamicsConfigOffNominal, InertiaViolatingTriangleInequality) {
  const std::string t = Replace(kBase, "{xx: 10, yy: 12, zz: 14}", "{xx: 1, yy: 2, zz: 14}");
  ExpectError(t, LineOf(t, "{xx: 1, yy: 2"), "vehicle.bodies[0].inertia_kgm2", "triangle inequality");
}

TEST(DynamicsConfigOffNominal, InertiaNotPositiveDefinite) {
  const std::string t = Replace(kBase, "{xx: 10, yy: 12, zz: 14}", "{xx: 10, yy: 12, zz: 14, xy: 20}");
  ExpectError(t, LineOf(t, "{xx: 10, yy: 12, zz: 14, xy"), "vehicle.bodies[0].inertia_kgm2", "positive definite");
}

TEST(DynamicsConfigOffNominal, UnknownParent) {
  const std::string t = Replace(kBase, "parent: root", "parent: nobody");
  ExpectError(t, LineOf(t, "parent: nobody"), "vehicle.bodies[1].parent", "no body named 'nobody'");
}

TEST(DynamicsConfigOffNominal, ParentListedAfterItsChild) {
  const std::string t = kBase +
                        "    - name: late_child\n      parent: late_parent\n      pose: {position_m: [0, 0, 0]}\n"
                        "      mass_kg: 1\n      inertia_kgm2: {xx: 1, yy: 1, zz: 1}\n"
                        "    - name: late_parent\n      parent: root\n      pose: {position_m: [0, 0, 0]}\n"
                        "      mass_kg: 1\n      inertia_kgm2: {xx: 1, yy: 1, zz: 1}\n";
  ExpectError(t, LineOf(t, "parent: late_parent"), "vehicle.bodies[2].parent", "listed before");
}

TEST(DynamicsConfigOffNominal, BodyIsItsOwnParent) {
  const std::string t = Replace(kBase, "parent: root", "parent: child");
  ExpectError(t, LineOf(t, "parent: child"), "vehicle.bodies[1].parent", "listed before");
}

TEST(DynamicsConfigOffNominal, AttachedBodyWithInitialState) {
  const std::string t =
      Replace(kBase, "      separation: {impulse_ns: [10, 0, 0]}\n",
              "      separation: {impulse_ns: [10, 0, 0]}\n      initial_state: {lat_deg: 0, lon_deg: 0, alt_m: 0}\n");
  ExpectError(t, LineOf(t, "initial_state: {lat_deg: 0"), "vehicle.bodies[1].initial_state",
              "takes its state from its parent");
}

TEST(DynamicsConfigOffNominal, AttachedBodyWithoutPose) {
  const std::string t = Replace(kBase, "      pose: {position_m: [1, 0.5, -0.2], euler_deg: [90, 0, 0]}\n", "");
  ExpectError(t, LineOf(t, "name: child"), "vehicle.bodies[1].pose", "missing required key");
}

TEST(DynamicsConfigOffNominal, FreeBodyWithoutInitialState) {
  const auto from = kBase.find("      initial_state:\n");
  const auto to = kBase.find("    - name: child");
  const std::string t = kBase.substr(0, from) + kBase.substr(to);
  ExpectError(t, LineOf(t, "name: root"), "vehicle.bodies[0].initial_state", "missing required key");
}

TEST(DynamicsConfigOffNominal, SeparationOnAFreeBody) {
  const std::string t = Replace(kBase, "      dof: 6\n", "      dof: 6\n      separation: {impulse_ns: [1, 0, 0]}\n");
  ExpectError(t, LineOf(t, "separation: {impulse_ns: [1,"), "vehicle.bodies[0].separation",
              "only an attached body can separate");
}

TEST(DynamicsConfigOffNominal, DuplicateThrusterNameOnAnotherBody) {
  const std::string t = Replace(kBase, "      mass_kg: 10\n",
                                "      mass_kg: 10\n      thrusters:\n"
                                "        - {name: t1, direction: [1, 0, 0], max_thrust_n: 1, isp_s: 100}\n");
  ExpectError(t, LineOf(t, "name: t1, direction: [1"), "vehicle.bodies[1].thrusters[0].name",
              "duplicate thruster name 't1'");
}

TEST(DynamicsConfigOffNominal, DuplicateThrusterNameOnTheSameBody) {
  const std::string line =
      "        - {name: t1, position_m: [-1, 0, 0], direction: [-1, 0, 0], max_thrust_n: 100, isp_s: 200}\n";
  const std::string t = Replace(kBase, line, line + "        - {name: t1, max_thrust_n: 5, isp_s: 300}\n");
  ExpectError(t, LineOf(t, "name: t1, max_thrust_n: 5"), "vehicle.bodies[0].thrusters[1].name",
              "duplicate thruster name 't1'");
}

TEST(DynamicsConfigOffNominal, DuplicateParachuteName) {
  const std::string t = Replace(kBase, "      mass_kg: 10\n",
                                "      mass_kg: 10\n      parachutes:\n        - {name: chute, cd: 0.5, area_m2: 3}\n");
  ExpectError(t, LineOf(t, "name: chute, cd: 0.5, area"), "vehicle.bodies[1].parachutes[0].name",
              "duplicate parachute name 'chute'");
}

TEST(DynamicsConfigOffNominal, ThrusterWithZeroDirection) {
  const std::string t = Replace(kBase, "direction: [-1, 0, 0]", "direction: [0, 0, 0]");
  ExpectError(t, LineOf(t, "direction: [0, 0, 0]"), "vehicle.bodies[0].thrusters[0].direction",
              "must not be the zero vector");
}

TEST(DynamicsConfigOffNominal, ThrusterGroupNamedLikeABody) {
  const std::string t = Replace(kBase, "isp_s: 200}", "isp_s: 200, group: child}");
  ExpectError(t, LineOf(t, "group: child"), "vehicle.bodies[0].thrusters[0].group", "already a body");
}

TEST(DynamicsConfigOffNominal, ThrusterNamedLikeAnEarlierGroup) {
  const std::string line =
      "        - {name: t1, position_m: [-1, 0, 0], direction: [-1, 0, 0], max_thrust_n: 100, isp_s: 200}\n";
  const std::string t = Replace(kBase, line,
                                "        - {name: t1, position_m: [-1, 0, 0], direction: [-1, 0, 0], max_thrust_n: 100, "
                                "isp_s: 200, group: main}\n        - {name: main, max_thrust_n: 5, isp_s: 300}\n");
  ExpectError(t, LineOf(t, "name: main, max_thrust_n"), "vehicle.bodies[0].thrusters[1].name",
              "already a thruster group");
}

TEST(DynamicsConfigOffNominal, AeroModelWithoutAtmosphere) {
  for (const std::string& atm : {std::string("atmosphere:\n  model: none\n"), std::string()}) {
    std::string t = Replace(kBase, "atmosphere:\n  model: exponential\n", atm);
    // The parachute would also need an atmosphere; the aero model comes first.
    ExpectError(t, LineOf(t, "model: constant_cd"), "vehicle.bodies[0].aero", "no atmosphere");
  }
}

TEST(DynamicsConfigOffNominal, ParachuteWithoutAtmosphere) {
  std::string t = Replace(kBase, "atmosphere:\n  model: exponential\n", "atmosphere:\n  model: none\n");
  t = Replace(t, "      aero:\n        model: constant_cd\n        cd: 1.0\n        reference: {area_m2: 1.0}\n", "");
  ExpectError(t, LineOf(t, "{name: chute"), "vehicle.bodies[0].parachutes[0]", "needs an atmosphere");
}

TEST(DynamicsConfigOffNominal, BadAeroScaleNamesTheKey) {
  for (const std::string v : {"0", "-2", ".nan", ".inf", "heavy"}) {
    SCOPED_TRACE(v);
    const std::string t = Replace(kBase, "        cd: 1.0\n", "        cd: 1.0\n        scale: " + v + "\n");
    ExpectError(t, LineOf(t, "scale: " + v), "vehicle.bodies[0].aero.scale", v == "heavy" ? "expected a number" : v);
    const std::string alt = Replace(kBase, "      parachutes:\n",
                                    "      aero_alternatives:\n        - name: other\n          aero: {model: constant_cd, cd: 2,"
                                    " scale: " + v + "}\n      parachutes:\n");
    ExpectError(alt, LineOf(alt, "scale: " + v), "vehicle.bodies[0].aero_alternatives[0].aero.scale",
                v == "heavy" ? "expected a number" : v);
  }
  // A valid alternative with a scale parses; parachutes[] have no scale (their cd is theirs).
  const std::string ok = Replace(kBase, "      parachutes:\n",
                                 "      aero_alternatives:\n        - name: other\n          aero: {model: constant_cd, cd: 2,"
                                 " scale: 1.5}\n      parachutes:\n");
  EXPECT_EQ(Parse(ok).bodies[0].aero.size(), 2u);
  const std::string chute = Replace(kBase, "{name: chute, cd: 0.5, diameter_m: 5}", "{name: chute, cd: 0.5, diameter_m: 5, scale: 2}");
  ExpectError(chute, LineOf(chute, "scale: 2"), "vehicle.bodies[0].parachutes[0].scale", "unknown key");
}

TEST(DynamicsConfigOffNominal, UnknownIntegratorMethod) {
  const std::string t = Replace(kBase, "method: rk4", "method: euler");
  ExpectError(t, LineOf(t, "method: euler"), "vehicle.integrator.method", "euler");
}

TEST(DynamicsConfigOffNominal, NegativeMass) {
  const std::string t = Replace(kBase, "mass_kg: 100", "mass_kg: -100");
  ExpectError(t, LineOf(t, "mass_kg: -100"), "vehicle.bodies[0].mass_kg", "-100");
}

TEST(DynamicsConfigOffNominal, ZeroMassOfAnAttachedBody) {
  const std::string t = Replace(kBase, "mass_kg: 10\n", "mass_kg: 0\n");
  ExpectError(t, LineOf(t, "mass_kg: 0"), "vehicle.bodies[1].mass_kg", "0");
}

TEST(DynamicsConfigOffNominal, NegativePropellant) {
  const std::string t = Replace(kBase, "      dof: 6\n", "      dof: 6\n      propellant_kg: -1\n");
  ExpectError(t, LineOf(t, "propellant_kg: -1"), "vehicle.bodies[0].propellant_kg", "-1");
}

TEST(DynamicsConfigOffNominal, VectorWithTwoNumbers) {
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"com_m: [0.1, 0, 0]", "com_m: [0.1, 0]", "vehicle.bodies[0].com_m"},
      {"v_ned_mps: [100, 50, 10]", "v_ned_mps: [100, 50]", "vehicle.bodies[0].initial_state.v_ned_mps"},
      {"euler_deg: [30, 20, 10]", "euler_deg: [30, 20]", "vehicle.bodies[0].initial_state.euler_deg"},
      {"w_body_degps: [3, -2, 1]", "w_body_degps: [3, -2]", "vehicle.bodies[0].initial_state.w_body_degps"},
      {"position_m: [1, 0.5, -0.2]", "position_m: [1, 0.5]", "vehicle.bodies[1].pose.position_m"},
      {"impulse_ns: [10, 0, 0]", "impulse_ns: [10, 0]", "vehicle.bodies[1].separation.impulse_ns"},
      {"direction: [-1, 0, 0]", "direction: [-1, 0]", "vehicle.bodies[0].thrusters[0].direction"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string t = Replace(kBase, c.from, c.to);
    ExpectError(t, LineOf(t, c.to), c.key, "expected 3 numbers");
  }
}

TEST(DynamicsConfigOffNominal, UnknownKeyAnywhere) {
  struct Case {
    std::string after, key;  // the unknown key `zzz` is added after the line `after`
  };
  const Case cases[] = {
      {"  integrator: {method: rk4, substeps: 2}\n", "vehicle.zzz"},
      {"      dof: 6\n", "vehicle.bodies[0].zzz"},
      {"        v_ned_mps: [100, 50, 10]\n", "vehicle.bodies[0].initial_state.zzz"},
      {"        cd: 1.0\n", "vehicle.bodies[0].aero.zzz"},
      {"      mass_kg: 10\n", "vehicle.bodies[1].zzz"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.key);
    const std::string indent = c.after.substr(0, c.after.find_first_not_of(' '));
    const std::string t = Replace(kBase, c.after, c.after + indent + "zzz: 1\n");
    ExpectError(t, LineOf(t, "zzz: 1"), c.key, "unknown key");
  }
  // Keys in flow maps.
  const Case flow[] = {
      {"{method: rk4, substeps: 2}", "vehicle.integrator.zzz"},
      {"{xx: 10, yy: 12, zz: 14}", "vehicle.bodies[0].inertia_kgm2.zzz"},
      {"{position_m: [1, 0.5, -0.2], euler_deg: [90, 0, 0]}", "vehicle.bodies[1].pose.zzz"},
      {"{impulse_ns: [10, 0, 0]}", "vehicle.bodies[1].separation.zzz"},
      {"{name: chute, cd: 0.5, diameter_m: 5}", "vehicle.bodies[0].parachutes[0].zzz"},
      {"{name: t1, position_m: [-1, 0, 0], direction: [-1, 0, 0], max_thrust_n: 100, isp_s: 200}",
       "vehicle.bodies[0].thrusters[0].zzz"},
  };
  for (const auto& c : flow) {
    SCOPED_TRACE(c.key);
    const std::string t = Replace(kBase, c.after, c.after.substr(0, c.after.size() - 1) + ", zzz: 1}");
    ExpectError(t, LineOf(t, "zzz: 1"), c.key, "unknown key");
  }
}

TEST(DynamicsConfigOffNominal, EulerAnglesWithWindAttitudeAreRejected) {
  const std::string t = Replace(kBase, "        euler_deg: [30, 20, 10]\n",
                                "        attitude: wind\n        euler_deg: [30, 20, 10]\n");
  ExpectError(t, LineOf(t, "euler_deg: [30"), "vehicle.bodies[0].initial_state.euler_deg", "unknown key");
}

TEST(DynamicsConfigOffNominal, LatitudeOutOfRange) {
  const std::string t = Replace(kBase, "lat_deg: 10", "lat_deg: 91");
  ExpectError(t, LineOf(t, "lat_deg: 91"), "vehicle.bodies[0].initial_state.lat_deg", "91");
}

TEST(DynamicsConfigOffNominal, EntryRadiusInsideThePlanet) {
  const std::string t = Replace(kBase, "        alt_m: 50000\n        v_ned_mps: [100, 50, 10]\n",
                                "        radius_km: 1000\n        speed_mps: 1\n        fpa_deg: 0\n"
                                "        azimuth_deg: 0\n");
  ExpectError(t, LineOf(t, "radius_km: 1000"), "vehicle.bodies[0].initial_state.radius_km", "inside the planet");
}

// Issue 19: a radius above half the planet's but below its surface validated
// and failed at step 0 ("v_air_B is not finite").
TEST(DynamicsConfigOffNominal, EntryRadiusJustBelowTheSurface) {
  for (const char* radius : {"3389.4", "3389.5"}) {  // the default Mars sphere: 3389.5 km
    SCOPED_TRACE(radius);
    const std::string line = std::string("        radius_km: ") + radius + "\n";
    const std::string t = Replace(kBase, "        alt_m: 50000\n        v_ned_mps: [100, 50, 10]\n",
                                  line + "        speed_mps: 5000\n        fpa_deg: -10\n        azimuth_deg: 0\n");
    ExpectError(t, LineOf(t, std::string("radius_km: ") + radius), "vehicle.bodies[0].initial_state.radius_km",
                "the reference surface at latitude 10 deg is at 3389.5 km");
  }
  const std::string above = Replace(kBase, "        alt_m: 50000\n        v_ned_mps: [100, 50, 10]\n",
                                    "        radius_km: 3389.6\n        speed_mps: 5000\n        fpa_deg: -10\n"
                                    "        azimuth_deg: 0\n");
  EXPECT_NO_THROW(Parse(above));
}

TEST(DynamicsConfigOffNominal, FiniteInputsGivingAnOverflowingStart) {
  // Each value passes its own check; the state or composite it gives does not.
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"v_ned_mps: [100, 50, 10]", "v_ned_mps: [1e308, 1e308, 0]"},
                                 {"w_body_degps: [3, -2, 1]", "w_body_degps: [1e308, 0, 0]"}}) {
    SCOPED_TRACE(to);
    const std::string t = Replace(kBase, from, to);
    // The block map's mark is its first key's line.
    ExpectError(t, LineOf(t, "initial_state:") + 1, "vehicle.bodies[0].initial_state", "overflows");
  }
  const std::string t = Replace(kBase, "com_m: [0.1, 0, 0]", "com_m: [1e200, 0, 0]");
  ExpectError(t, LineOf(t, "name: root"), "vehicle.bodies[0]", "composite of 'root'");
}

TEST(DynamicsConfigOffNominal, NonFiniteNumbersAreRejected) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"mass_kg: 100", "mass_kg: .nan"},
                                 {"mass_kg: 100", "mass_kg: 1e400"},
                                 {"alt_m: 50000", "alt_m: .inf"},
                                 {"max_thrust_n: 100", "max_thrust_n: -.inf"}}) {
    SCOPED_TRACE(to);
    const std::string t = Replace(kBase, from, to);
    const std::string key = to.substr(0, to.find(':'));
    ExpectError(t, LineOf(t, to), "vehicle.bodies[0]", key);
  }
}

TEST(DynamicsConfigOffNominal, NoBodies) {
  const std::string t = "planet: {preset: mars}\nvehicle:\n  bodies: []\n";
  EXPECT_THROW(Parse(t), config::ConfigError);
}

}  // namespace
}  // namespace edl::dyn

namespace edl::dyn {
namespace {

// Issue 18: the planet-relative entry form, `relative: {speed_mps, fpa_deg,
// azimuth_deg}`, with the inertial velocity = relative + w x r.
std::string EntryState(const std::string& velocity, double lat = 0, double lon = 0, double radius_km = 3522.2) {
  char pos[160];
  std::snprintf(pos, sizeof pos, "        radius_km: %.17g\n        lat_deg: %.17g\n        lon_deg: %.17g\n", radius_km,
                lat, lon);
  return Replace(kBase, "        lat_deg: 10\n        lon_deg: 20\n        alt_m: 50000\n        v_ned_mps: [100, 50, 10]\n",
                 std::string(pos) + velocity);
}

TEST(DynamicsConfigNominal, RelativeEntryEastAtTheEquatorAddsTheSurfaceSpeed) {
  // Mars rotation 7.088218e-5 rad/s; at the equator w x r points east with |w| r.
  const double w = 7.088218e-5, r = 3522.2e3, v = 5000.0;
  const auto s = InitialBodyStates(Parse(EntryState("        relative: {speed_mps: 5000, fpa_deg: 0, azimuth_deg: 90}\n")), "run");
  // lat 0, lon 0: north = +z, east = +y, down = -x of N.
  EXPECT_NEAR(s[0].v_NB_N()[0], 0.0, 1e-9);
  EXPECT_NEAR(s[0].v_NB_N()[1], v + w * r, 1e-9);
  EXPECT_NEAR(s[0].v_NB_N()[2], 0.0, 1e-9);
  EXPECT_NEAR(s[0].v_PB_L()[1], v, 1e-9);  // relative NED: east
  // The inertial form with the same numbers is w r slower relative to the planet.
  const auto i = InitialBodyStates(Parse(EntryState("        speed_mps: 5000\n        fpa_deg: 0\n        azimuth_deg: 90\n")), "run");
  EXPECT_NEAR(i[0].v_NB_N()[1], v, 1e-9);
  EXPECT_NEAR(i[0].v_PB_L()[1], v - w * r, 1e-9);
}

TEST(DynamicsConfigNominal, RelativeAndInertialEntryFormsRoundTrip) {
  // Relative (speed, fpa, azimuth) -> state; its inertial velocity in local
  // NED is the relative one plus (0, w r cos lat, 0) (sphere, areocentric
  // latitude); those inertial speed, fpa and azimuth in the inertial form
  // give the same state.
  const double w = 7.088218e-5, r = 3522.2e3, lat = 22.6303, lon = 338.1691;
  const double cases[][3] = {{7479.0, -13.65, 255.0}, {5000, 10, 0}, {300, -89, 45}, {7000, 0, 180}};
  for (const auto& c : cases) {
    char rel[160];
    std::snprintf(rel, sizeof rel, "        relative: {speed_mps: %.17g, fpa_deg: %.17g, azimuth_deg: %.17g}\n", c[0], c[1],
                  c[2]);
    const auto s = InitialBodyStates(Parse(EntryState(rel, lat, lon)), "run");
    const double d = kDegToRad;
    const double vn = c[0] * std::cos(c[1] * d) * std::cos(c[2] * d);
    const double ve = c[0] * std::cos(c[1] * d) * std::sin(c[2] * d) + w * r * std::cos(lat * d);
    const double vd = -c[0] * std::sin(c[1] * d);
    const double speed = std::sqrt(vn * vn + ve * ve + vd * vd);
    char in[200];
    std::snprintf(in, sizeof in, "        speed_mps: %.17g\n        fpa_deg: %.17g\n        azimuth_deg: %.17g\n", speed,
                  std::asin(-vd / speed) / d, std::atan2(ve, vn) / d);
    const auto t = InitialBodyStates(Parse(EntryState(in, lat, lon)), "run");
    EXPECT_LT((V(s[0].v_NB_N()) - V(t[0].v_NB_N())).norm(), 1e-8) << c[0] << " " << c[1] << " " << c[2];
    EXPECT_LT((V(s[0].p_NB_N()) - V(t[0].p_NB_N())).norm(), 1e-6);
    // And the relative velocity the state reports is the one given.
    EXPECT_NEAR(s[0].v_PB_L()[0], vn, 1e-8);
    EXPECT_NEAR(s[0].v_PB_L()[2], vd, 1e-8);
  }
}

TEST(DynamicsConfigNominal, RelativeGeodeticFormIsVNed) {
  const std::string g = Replace(kBase, "        v_ned_mps: [100, 50, 10]\n",
                                "        relative: {speed_mps: 200, fpa_deg: -30, azimuth_deg: 60}\n");
  const auto s = InitialBodyStates(Parse(g), "run");
  const double d = kDegToRad;
  EXPECT_NEAR(s[0].v_PB_L()[0], 200 * std::cos(30 * d) * std::cos(60 * d), 1e-9);
  EXPECT_NEAR(s[0].v_PB_L()[1], 200 * std::cos(30 * d) * std::sin(60 * d), 1e-9);
  EXPECT_NEAR(s[0].v_PB_L()[2], 200 * std::sin(30 * d), 1e-9);
}

TEST(DynamicsConfigOffNominal, MixedInitialStateFormsNameBothForms) {
  const std::string mixed = Replace(kBase, "        alt_m: 50000\n", "        alt_m: 50000\n        speed_mps: 5000\n");
  ExpectError(mixed, LineOf(mixed, "speed_mps: 5000"), "vehicle.bodies[0].initial_state.speed_mps",
              "belongs to the entry form, which needs radius_km; an initial state is either the entry form");
  const std::string both = EntryState("        speed_mps: 1\n        fpa_deg: 0\n        azimuth_deg: 0\n        alt_m: 3\n");
  ExpectError(both, LineOf(both, "alt_m: 3"), "vehicle.bodies[0].initial_state.alt_m", "belongs to the geodetic form");
  const std::string twice = Replace(kBase, "        v_ned_mps: [100, 50, 10]\n",
                                    "        v_ned_mps: [100, 50, 10]\n        relative: {speed_mps: 1, fpa_deg: 0, azimuth_deg: 0}\n");
  ExpectError(twice, LineOf(twice, "relative:"), "vehicle.bodies[0].initial_state.relative", "gives the velocity a second time");
  const std::string bad = EntryState("        relative: {speed_mps: 1, fpa_deg: 0, azimth_deg: 0}\n");
  ExpectError(bad, LineOf(bad, "relative:"), "vehicle.bodies[0].initial_state.relative", "azimuth_deg");
}

}  // namespace
}  // namespace edl::dyn
