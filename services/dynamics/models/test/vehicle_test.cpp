// Vehicle (composite bodies, separation, thrusters, gravity) against analytic
// truth: Kepler closure, J2 nodal regression (-3/2 n J2 (R/p)^2 cos i;
// Vallado, Fundamentals of Astrodynamics, 4th ed., eq. 9-41), momentum
// conservation across separation, hand-computed composite mass properties,
// the rocket equation dv = Isp g0 ln(m0/m1) (Tsiolkovsky; Sutton & Biblarz
// ch. 4), thruster torque r x F, attached-body kinematics v = v_R + w x r.
// Mars constants: NSSDC Mars Fact Sheet.
#include "edl/dyn/vehicle.hpp"
#include "edl/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace edl::dyn {
namespace {

using Method = IntegratorConfig::Method;
using test::InvalidArgumentMessage;

constexpr double kMu = 4.282837e13;   // Mars GM, NSSDC
constexpr double kRe = 3396.2e3;      // Mars equatorial radius, NSSDC
constexpr double kJ2 = 1960.45e-6;    // Mars J2, NSSDC
const std::map<std::uint32_t, LoadFunction> kNoLoads;

BodyDefinition Body(std::uint32_t id, double mass, const Vec3& diag, const Vec3& com = Vec3::Zero()) {
  BodyDefinition d;
  d.id = id;
  d.name = "body" + std::to_string(id);
  d.dry.mass = mass;
  d.dry.com_B = com;
  d.dry.inertia_B = diag.asDiagonal();
  return d;
}

VehicleConfig Config(Method m, double gm, GravityModel model = GravityModel::kPointMass) {
  VehicleConfig c;
  c.gravity.gm = gm;
  c.gravity.reference_radius = kRe;
  c.gravity.j2 = kJ2;
  c.gravity.j3 = 0.0;
  c.gravity.model = model;
  c.integrator.method = m;
  return c;
}

// ------------------------------------------------------------------ orbits

struct KeplerCase {
  Method method;
  int steps_per_period;  // major steps
  int substeps;
  double rtol;
};

class KeplerClosure : public ::testing::TestWithParam<KeplerCase> {};

// Low Mars orbit, periapsis altitude 200 km, e = 0.02, i = 30 deg, started at
// periapsis; after ten periods T = 2 pi sqrt(a^3 / mu) it is back at the start.
TEST_P(KeplerClosure, LowMarsOrbitClosesAfterTenPeriods) {
  const KeplerCase c = GetParam();
  const double rp = kRe + 200.0e3, e = 0.02, a = rp / (1.0 - e), inc = 30.0 * kDegToRad;
  const double vp = std::sqrt(kMu * (1.0 + e) / rp);
  const double period = 2.0 * kPi * std::sqrt(a * a * a / kMu);
  VehicleConfig cfg = Config(c.method, kMu);
  cfg.integrator.substeps = c.substeps;
  cfg.integrator.rtol = c.rtol;
  cfg.integrator.atol = c.rtol * 1e-2;
  Vehicle v(cfg);
  v.AddBody(Body(1, 500.0, Vec3(100, 120, 150)));
  RigidState s0;
  s0.p_NB_N = Vec3(rp, 0, 0);
  s0.v_NB_N = vp * Vec3(0, std::cos(inc), std::sin(inc));
  s0.w_NB_B = Vec3(0.01, 0.0, 0.02);
  v.SetInitialState(1, s0);
  const int n = 10 * c.steps_per_period;
  const double dt = period / c.steps_per_period;
  std::uint64_t rhs = 0;
  for (int k = 0; k < n; ++k) {
    v.Step(k * dt, dt, kNoLoads);
    rhs += v.LastEffort().rhs_evals;
  }
  const double err = (v.State(1).p_NB_N - s0.p_NB_N).norm();
  RecordProperty("position_error_m", std::to_string(err));
  RecordProperty("rhs_evals", std::to_string(rhs));
  std::printf("[ kepler ] %s dt = %.3f s x %d substeps: position error after 10 periods %.3e m, %llu rhs evals\n",
              MethodName(c.method), dt, c.substeps, err, static_cast<unsigned long long>(rhs));
  EXPECT_LT(err, 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    Integrators, KeplerClosure,
    ::testing::Values(KeplerCase{Method::kRk4, 675, 10, 1e-10},      // h ~ 1 s
                      KeplerCase{Method::kRk8, 675, 1, 1e-10},       // h ~ 10 s
                      KeplerCase{Method::kCvodeAdams, 675, 1, 1e-12},
                      KeplerCase{Method::kCvodeBdf, 675, 1, 1e-12},
                      KeplerCase{Method::kArkodeErk, 675, 1, 1e-12}),
    [](const auto& p) { return std::string(MethodName(p.param.method)); });

// Circular orbit 400 km up, i = 60 deg, J2 only: the ascending node
// regresses at dOmega/dt = -3/2 n J2 (R/p)^2 cos i (first-order secular
// theory in mean elements). Measured from node crossing to node crossing over
// ten orbits, which removes the short-period terms. The closed form is first
// order in J2 and is evaluated with the osculating initial a (not the mean
// one), so it is exact only as J2 -> 0: the relative difference must shrink
// in proportion to J2.
double NodalRateRatio(double j2) {
  const double a = kRe + 400.0e3, inc = 60.0 * kDegToRad;
  const double n = std::sqrt(kMu / (a * a * a));
  VehicleConfig cfg = Config(Method::kRk8, kMu, GravityModel::kJ2);
  cfg.gravity.j2 = j2;
  Vehicle v(cfg);
  v.AddBody(Body(1, 500.0, Vec3(100, 120, 150)));
  RigidState s0;
  s0.p_NB_N = Vec3(a, 0, 0);
  s0.v_NB_N = std::sqrt(kMu / a) * Vec3(0, std::cos(inc), std::sin(inc));
  v.SetInitialState(1, s0);
  const double dt = 10.0;
  std::vector<double> node_t, node_omega;
  RigidState prev = v.State(1);
  for (int k = 0; k < 8000 && node_t.size() < 11; ++k) {
    v.Step(k * dt, dt, kNoLoads);
    const RigidState s = v.State(1);
    if (prev.p_NB_N.z() < 0.0 && s.p_NB_N.z() >= 0.0) {
      const double f = -prev.p_NB_N.z() / (s.p_NB_N.z() - prev.p_NB_N.z());
      const Vec3 h0 = prev.p_NB_N.cross(prev.v_NB_N), h1 = s.p_NB_N.cross(s.v_NB_N);
      const double om0 = std::atan2(h0.x(), -h0.y()), om1 = std::atan2(h1.x(), -h1.y());
      node_t.push_back(k * dt + f * dt);
      node_omega.push_back(om0 + f * (om1 - om0));
    }
    prev = s;
  }
  EXPECT_EQ(node_t.size(), 11u);
  const double measured = (node_omega.back() - node_omega.front()) / (node_t.back() - node_t.front());
  const double p = a;  // circular
  const double theory = -1.5 * n * j2 * (kRe / p) * (kRe / p) * std::cos(inc);
  std::printf("[ j2 ] J2 = %.4e: nodal rate measured %.6e rad/s, closed form %.6e rad/s (ratio %.6f)\n", j2,
              measured, theory, measured / theory);
  return measured / theory;
}

TEST(VehicleNominal, J2NodalRegressionMatchesClosedForm) {
  const double mars = NodalRateRatio(kJ2);
  const double small = NodalRateRatio(kJ2 / 100.0);
  // Mars J2: 0.74 % above the closed form (O(J2)); J2 / 100: 0.0074 %. The
  // difference scales with J2, as the error of a first-order theory must.
  EXPECT_NEAR(mars, 1.0, 1e-2);
  EXPECT_NEAR(small, 1.0, 1.5e-4);
  EXPECT_NEAR((small - 1.0) / (mars - 1.0), 0.01, 0.003);
  // Point-mass control: no regression.
  Vehicle v2(Config(Method::kRk8, kMu));
  v2.AddBody(Body(1, 500.0, Vec3(100, 120, 150)));
  RigidState s0;
  const double a = kRe + 400.0e3, inc = 60.0 * kDegToRad;
  s0.p_NB_N = Vec3(a, 0, 0);
  s0.v_NB_N = std::sqrt(kMu / a) * Vec3(0, std::cos(inc), std::sin(inc));
  v2.SetInitialState(1, s0);
  for (int k = 0; k < 700; ++k) v2.Step(k * 10.0, 10.0, kNoLoads);
  const Vec3 h = v2.State(1).p_NB_N.cross(v2.State(1).v_NB_N);
  EXPECT_NEAR(std::atan2(h.x(), -h.y()), 0.0, 1e-10);
}

// ------------------------------------------------------- composites

// The hand-computed case of mass_properties_test through the Vehicle.
TEST(VehicleNominal, CompositeMassPropertiesFromParts) {
  Vehicle v(Config(Method::kRk4, 0.0));
  v.AddBody(Body(1, 2.0, Vec3(1, 1, 1)));
  BodyDefinition b = Body(2, 1.0, Vec3(0.1, 0.2, 0.25), Vec3(1, 0, 0));
  b.parent = 1;
  b.pose_in_parent.p_PC_P = Vec3(3, 0, 0);
  b.pose_in_parent.q_PC = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  v.AddBody(b);
  const MassProperties c = v.CompositeMassProperties(1);
  EXPECT_DOUBLE_EQ(c.mass, 3.0);
  EXPECT_LT((c.com_B - Vec3(1.0, 1.0 / 3.0, 0.0)).norm(), 1e-15);
  Mat3 expected;
  expected << 1.0 + 2.0 / 9 + 4.0 / 9 + 0.2, -2.0, 0.0, -2.0, 7.1, 0.0, 0.0, 0.0, 1.0 + 20.0 / 9 + 40.0 / 9 + 0.25;
  EXPECT_LT((c.inertia_B - expected).cwiseAbs().maxCoeff(), 1e-14);
  // Seen from body 2's frame: CoM (1, 1/3, 0) - (3, 0, 0) = (-2, 1/3, 0) in
  // root axes = (1/3, 2, 0) in body-2 axes (turned -90 deg about z).
  const MassProperties c2 = v.CompositeMassProperties(2);
  EXPECT_LT((c2.com_B - Vec3(1.0 / 3.0, 2.0, 0.0)).norm(), 1e-14);
  EXPECT_NEAR(c2.inertia_B(0, 0), 7.1, 1e-14);
  EXPECT_FALSE(v.IsFree(2));
  EXPECT_EQ(v.Root(2), 1u);
  // Propellant is a point mass in the composite: 0.5 kg at (0, 0, 2) of body 1.
  BodyDefinition tank = Body(3, 1.0, Vec3(1, 1, 1));
  tank.parent = 1;
  tank.propellant_mass = 0.5;
  tank.propellant_com_B = Vec3(0, 0, 2);
  v.AddBody(tank);
  EXPECT_DOUBLE_EQ(v.CompositeMassProperties(1).mass, 4.5);
  EXPECT_DOUBLE_EQ(v.BodyMassProperties(3).mass, 1.5);
  EXPECT_NEAR(v.BodyMassProperties(3).com_B.z(), 2.0 / 3.0, 1e-15);
}

TEST(VehicleNominal, AttachedBodiesMoveWithTheirRoot) {
  Vehicle v(Config(Method::kRk4, 0.0));
  v.AddBody(Body(1, 10.0, Vec3(1, 1, 1)));
  BodyDefinition c = Body(2, 1.0, Vec3(1, 1, 1));
  c.parent = 1;
  c.pose_in_parent.p_PC_P = Vec3(2, 0, 0);
  c.pose_in_parent.q_PC = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitX()));
  v.AddBody(c);
  RigidState s;
  s.v_NB_N = Vec3(1, 0, 0);
  s.w_NB_B = Vec3(0, 0, 0.5);
  v.SetInitialState(1, s);
  const RigidState sc = v.State(2);
  EXPECT_LT((sc.p_NB_N - Vec3(2, 0, 0)).norm(), 1e-15);
  EXPECT_LT((sc.v_NB_N - Vec3(1, 1, 0)).norm(), 1e-15);  // v + w x r = (1,0,0) + (0,0,0.5) x (2,0,0)
  // Same angular velocity, in the child's axes: Rx(90)^T (0, 0, 0.5) = (0, 0.5, 0).
  EXPECT_LT((sc.w_NB_B - Vec3(0, 0.5, 0)).norm(), 1e-15);
  EXPECT_LT(sc.q_NB.angularDistance(c.pose_in_parent.q_PC), 1e-15);
}

// Total linear momentum and angular momentum about the origin of N of all
// free composites.
void TotalMomentum(const Vehicle& v, Vec3& p, Vec3& h) {
  p.setZero();
  h.setZero();
  for (std::uint32_t id : v.FreeBodyIds()) {
    const MassProperties mp = v.CompositeMassProperties(id);
    const RigidState s = v.State(id);
    p += LinearMomentum(mp, s);
    h += AngularMomentum(mp, s, Vec3::Zero());
  }
}

// Entry-vehicle-like stack: backshell (root) + heat shield + lander (+ its
// airbag on the lander), spinning and flying; the heat shield separates with
// and without an impulse, the lander with its airbag.
Vehicle Stack(Method m) {
  Vehicle v(Config(m, kMu));
  v.AddBody(Body(1, 120.0, Vec3(60, 60, 80), Vec3(0, 0, -0.4)));
  BodyDefinition hs = Body(2, 100.0, Vec3(40, 40, 70), Vec3(0, 0, 0.2));
  hs.parent = 1;
  hs.pose_in_parent.p_PC_P = Vec3(0.05, -0.02, 0.8);
  hs.pose_in_parent.q_PC = Quat(Eigen::AngleAxisd(0.1, Vec3(1, 1, 0).normalized()));
  v.AddBody(hs);
  BodyDefinition lander = Body(3, 360.0, Vec3(90, 100, 110), Vec3(0.01, 0.0, 0.0));
  lander.parent = 1;
  lander.pose_in_parent.p_PC_P = Vec3(0, 0, 0.3);
  lander.propellant_mass = 5.0;
  lander.propellant_com_B = Vec3(0.1, 0.1, 0);
  v.AddBody(lander);
  BodyDefinition bag = Body(4, 20.0, Vec3(5, 5, 6));
  bag.parent = 3;
  bag.pose_in_parent.p_PC_P = Vec3(0, 0, 0.5);
  v.AddBody(bag);
  RigidState s;
  s.p_NB_N = Vec3(3522.2e3, 10.0e3, -5.0e3);
  s.v_NB_N = Vec3(-1500.0, 6900.0, 1200.0);
  s.q_NB = Quat(Eigen::AngleAxisd(0.4, Vec3(0.3, 0.2, 0.9).normalized()));
  s.w_NB_B = Vec3(0.05, -0.03, 2.0 * 2.0 * kPi / 60.0);  // ~2 rpm spin
  v.SetInitialState(1, s);
  return v;
}

TEST(VehicleNominal, SeparationConservesMomentumToRoundOff) {
  for (Method m : {Method::kRk4, Method::kCvodeBdf}) {
    Vehicle v = Stack(m);
    for (int k = 0; k < 10; ++k) v.Step(0.1 * k, 0.1, kNoLoads);
    Vec3 p0, h0;
    TotalMomentum(v, p0, h0);
    v.Separate(2);  // heat shield, no impulse
    Vec3 p1, h1;
    TotalMomentum(v, p1, h1);
    EXPECT_LT((p1 - p0).norm(), 1e-14 * p0.norm()) << MethodName(m);
    EXPECT_LT((h1 - h0).norm(), 1e-14 * h0.norm()) << MethodName(m);
    EXPECT_TRUE(v.IsFree(2));
    EXPECT_EQ(v.FreeBodyIds().size(), 2u);
    // Each part keeps the state it had in the composite: mass drops, w same.
    EXPECT_DOUBLE_EQ(v.CompositeMassProperties(1).mass, 120.0 + 360.0 + 5.0 + 20.0);

    // The lander with its airbag, with a 300 N s push along its z axis applied
    // off its CoM: momentum about the common CoM (and the origin) conserved.
    for (int k = 10; k < 20; ++k) v.Step(0.1 * k, 0.1, kNoLoads);
    TotalMomentum(v, p0, h0);
    const RigidState before = v.State(3);
    SeparationImpulse imp;
    imp.impulse_B = Vec3(0, 0, 300.0);
    imp.point_B = Vec3(0.2, -0.1, 0.0);
    v.Separate(3, imp);
    TotalMomentum(v, p1, h1);
    EXPECT_LT((p1 - p0).norm(), 1e-14 * p0.norm()) << MethodName(m);
    EXPECT_LT((h1 - h0).norm(), 1e-14 * h0.norm()) << MethodName(m);
    EXPECT_EQ(v.Root(4), 3u);
    EXPECT_EQ(v.FreeBodyIds().size(), 3u);
    // The impulse changed the lander's momentum by exactly J (in N).
    const MassProperties ml = v.CompositeMassProperties(3);
    RigidState rigid = before;  // its state inside the composite
    const Vec3 dP = LinearMomentum(ml, v.State(3)) - LinearMomentum(ml, rigid);
    EXPECT_LT((dP - before.q_NB * imp.impulse_B).norm(), 1e-9);
    // All three fly on (the state vector shrank and grew: SUNDIALS re-initialised).
    for (int k = 20; k < 30; ++k) v.Step(0.1 * k, 0.1, kNoLoads);
    EXPECT_GT((v.State(3).p_NB_N - v.State(1).p_NB_N).norm(), 0.0);
  }
}

// ------------------------------------------------------- thrusters

Vehicle RocketInFreeSpace() {
  VehicleConfig cfg = Config(Method::kRk4, 0.0);
  Vehicle v(cfg);
  BodyDefinition d = Body(1, 100.0, Vec3(10, 10, 10));
  d.propellant_mass = 50.0;
  d.propellant_com_B = Vec3::Zero();
  ThrusterConfig t;
  t.name = "main";
  t.position_B = Vec3(-1.0, 0, 0);  // line of action through the CoM
  t.direction_B = Vec3::UnitX();
  t.max_thrust = 1000.0;
  t.isp = 300.0;
  d.thrusters.push_back(t);
  v.AddBody(d);
  v.SetInitialState(1, RigidState{});
  return v;
}

TEST(VehicleNominal, ThrusterBurnFollowsTheRocketEquation) {
  Vehicle v = RocketInFreeSpace();
  v.SetThrottle("main", 1.0);
  const double mdot = 1000.0 / (300.0 * 9.80665);
  for (int k = 0; k < 1000; ++k) v.Step(0.1 * k, 0.1, kNoLoads);  // 100 s
  const double m1 = 150.0 - mdot * 100.0;
  const RigidState s = v.State(1);
  EXPECT_NEAR(s.propellant_mass, 50.0 - mdot * 100.0, 1e-10);
  EXPECT_NEAR(s.v_NB_N.x(), 300.0 * 9.80665 * std::log(150.0 / m1), 1e-8);
  EXPECT_LT(s.w_NB_B.norm(), 1e-15);
  EXPECT_NEAR(v.Thrust(1).mass_flow, mdot, 1e-15);
}

TEST(VehicleNominal, ThrustStopsWhenPropellantIsExhausted) {
  Vehicle v = RocketInFreeSpace();
  v.SetThrottle("main", 0.5);  // 500 N: empty after 50 / (500 / (300 g0)) = 294.2 s
  for (int k = 0; k < 400; ++k) v.Step(1.0 * k, 1.0, kNoLoads);
  const RigidState s = v.State(1);
  EXPECT_EQ(s.propellant_mass, 0.0);
  EXPECT_NEAR(s.v_NB_N.x(), 300.0 * 9.80665 * std::log(150.0 / 100.0), 1e-8);
  EXPECT_EQ(v.Thrust(1).mass_flow, 0.0);
}

TEST(VehicleNominal, OffAxisThrusterGivesTorqueRCrossF) {
  Vehicle v = RocketInFreeSpace();
  BodyDefinition d = Body(2, 10.0, Vec3(2.0, 3.0, 4.0));
  d.propellant_mass = 1.0;
  ThrusterConfig t;
  t.name = "rcs";
  t.position_B = Vec3(0, 1.0, 0);
  t.direction_B = Vec3::UnitX();
  t.max_thrust = 10.0;
  t.isp = 200.0;
  d.thrusters.push_back(t);
  v.AddBody(d);
  v.SetInitialState(2, RigidState{});
  v.SetThrottle("rcs", 1.0);
  v.Step(0.0, 1e-3, kNoLoads);
  // M = (0, 1, 0) x (10, 0, 0) = (0, 0, -10) N m about the CoM (propellant at
  // the origin, the CoM stays there); dw_z/dt = -10 / 4.
  EXPECT_NEAR(v.State(2).w_NB_B.z() / 1e-3, -10.0 / 4.0, 1e-6);
  EXPECT_NEAR(v.State(2).w_NB_B.x(), 0.0, 1e-15);
}

// A thruster on an attached body pushes the composite: its force and
// moment are carried into the root frame through the attachment pose, and it
// drains the attached body's own tank.
TEST(VehicleNominal, ThrusterOnAnAttachedBodyActsThroughThePose) {
  Vehicle v(Config(Method::kRk4, 0.0));
  v.AddBody(Body(1, 100.0, Vec3(20, 30, 40)));
  BodyDefinition stage = Body(2, 20.0, Vec3(2, 2, 3));
  stage.parent = 1;
  stage.pose_in_parent.p_PC_P = Vec3(0, 0, 1.0);
  stage.pose_in_parent.q_PC = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  stage.propellant_mass = 10.0;
  ThrusterConfig t;
  t.name = "stage_engine";
  t.direction_B = Vec3::UnitX();  // +y of the root
  t.max_thrust = 100.0;
  t.isp = 250.0;
  stage.thrusters.push_back(t);
  v.AddBody(stage);
  v.SetInitialState(1, RigidState{});
  const MassProperties mp = v.CompositeMassProperties(1);
  v.SetThrottle("stage_engine", 1.0);
  const double dt = 1e-4;
  v.Step(0.0, dt, kNoLoads);
  // In the root frame: F = (0, 100, 0) N at (0, 0, 1) m; about the composite
  // CoM c the moment is (p - c) x F; the CoM accelerates at F / m.
  const Vec3 f(0.0, 100.0, 0.0);
  const Vec3 dw = mp.inertia_B.inverse() * ((Vec3(0, 0, 1.0) - mp.com_B).cross(f));
  const RigidState s = v.State(1);
  EXPECT_LT((s.w_NB_B / dt - dw).norm(), 1e-3 * dw.norm());
  const Vec3 a_ref = f / mp.mass - dw.cross(mp.com_B);  // reference point, w = 0 at start
  EXPECT_LT((s.v_NB_N / dt - a_ref).norm(), 1e-3 * a_ref.norm());
  EXPECT_NEAR(v.State(2).propellant_mass, 10.0 - 100.0 / (250.0 * 9.80665) * dt, 1e-15);
  EXPECT_EQ(v.State(1).propellant_mass, 0.0);
  EXPECT_NEAR(v.Thrust(2).f_B.x(), 100.0, 1e-12);  // in the stage's own axes
}

TEST(VehicleNominal, GravityAtTheBodysCom) {
  Vehicle v(Config(Method::kRk4, kMu));
  v.AddBody(Body(1, 10.0, Vec3(1, 1, 1), Vec3(0, 0, 2.0)));
  RigidState s;
  s.p_NB_N = Vec3(0, 0, kRe);  // the CoM is 2 m further out along z
  v.SetInitialState(1, s);
  EXPECT_NEAR(v.GravityAt(1).z(), -kMu / ((kRe + 2.0) * (kRe + 2.0)), 1e-13);
}

// ------------------------------------------------------- 3-DOF / 6-DOF

TEST(VehicleNominal, ThreeDofHoldsAttitudeAndSixDofRotates) {
  Vehicle v(Config(Method::kRk4, 0.0));
  BodyDefinition d = Body(1, 10.0, Vec3(2, 3, 4), Vec3(1, 0, 0));
  d.dof = Dof::k3;
  v.AddBody(d);
  RigidState s0;
  s0.q_NB = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  s0.w_NB_B = Vec3(1, 2, 3);  // ignored in 3-DOF
  v.SetInitialState(1, s0);
  // 20 N along body y at the reference point (1 m from the CoM): a torque in 6-DOF.
  std::map<std::uint32_t, LoadFunction> loads;
  loads[1] = [](const RigidState&, double) {
    Wrench w;
    w.f_B = Vec3(0, 20.0, 0);
    return w;
  };
  for (int k = 0; k < 10; ++k) v.Step(0.1 * k, 0.1, loads);
  RigidState s = v.State(1);
  EXPECT_EQ(s.w_NB_B, Vec3::Zero());
  EXPECT_LT(s.q_NB.angularDistance(s0.q_NB), 1e-15);
  // a = R f / m = 2 m/s^2 along the held body y axis; after 1 s v = 2 m/s.
  EXPECT_LT((s.v_NB_N - s0.q_NB * Vec3(0, 2.0, 0)).norm(), 1e-13);
  v.SetDof(1, Dof::k6);
  v.Step(1.0, 0.01, loads);
  s = v.State(1);
  EXPECT_NEAR(s.w_NB_B.z() / 0.01, -20.0 / 4.0, 1e-3);  // -c x f / Izz, starting from w = 0
  for (int k = 0; k < 10; ++k) v.Step(1.01 + 0.1 * k, 0.1, loads);
  EXPECT_GT(v.State(1).q_NB.angularDistance(s0.q_NB), 0.1);
  v.SetDof(1, Dof::k3);
  const Quat held = v.State(1).q_NB;
  EXPECT_EQ(v.State(1).w_NB_B, Vec3::Zero());
  for (int k = 0; k < 10; ++k) v.Step(3.0 + 0.1 * k, 0.1, loads);
  EXPECT_LT(v.State(1).q_NB.angularDistance(held), 1e-15);
  EXPECT_EQ(v.GetDof(1), Dof::k3);
}

TEST(VehicleNominal, IntegratorCanChangeAtAStepBoundary) {
  Vehicle v = Stack(Method::kRk4);
  for (int k = 0; k < 5; ++k) v.Step(0.1 * k, 0.1, kNoLoads);
  IntegratorConfig c;
  c.method = Method::kArkodeErk;
  c.rtol = 1e-10;
  v.SetIntegrator(c);
  v.Step(0.5, 0.1, kNoLoads);
  EXPECT_GT(v.LastEffort().rhs_evals, 0u);
  EXPECT_EQ(v.GetIntegrator().method, Method::kArkodeErk);
  c.method = Method::kRk8;
  c.substeps = 2;
  v.SetIntegrator(c);
  v.Step(0.6, 0.1, kNoLoads);
  EXPECT_EQ(v.LastEffort().rhs_evals, 26u);
  EXPECT_EQ(v.LastEffort().internal_steps, 2u);
}

// The SUNDIALS re-initialisation policy: continuing with the solver history
// across major steps and re-initialising at every step integrate the same
// ODE, so they agree to the tolerance (here on the spinning stack in a drag
// field for 20 s).
TEST(VehicleNominal, SundialsContinuationAgreesWithReinitialisation) {
  for (Method m : {Method::kCvodeAdams, Method::kCvodeBdf, Method::kArkodeErk}) {
    Vec3 p[2];
    std::uint64_t rhs[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      Vehicle v = Stack(m);
      IntegratorConfig c;
      c.method = m;
      c.rtol = 1e-11;
      c.atol = 1e-9;
      c.reinit_each_step = k == 1;
      v.SetIntegrator(c);
      std::map<std::uint32_t, LoadFunction> loads;
      loads[1] = [](const RigidState& s, double) {
        Wrench w;
        w.f_N = -0.02 * s.v_NB_N.norm() * s.v_NB_N;
        w.m_B = Vec3(0.0, 5.0, 0.0);
        return w;
      };
      for (int j = 0; j < 200; ++j) {
        v.Step(0.1 * j, 0.1, loads);
        rhs[k] += v.LastEffort().rhs_evals;
      }
      p[k] = v.State(1).p_NB_N;
    }
    std::printf("[ reinit ] %s: continuing vs re-initialising differ by %.3e m; rhs %llu vs %llu\n", MethodName(m),
                (p[0] - p[1]).norm(), static_cast<unsigned long long>(rhs[0]), static_cast<unsigned long long>(rhs[1]));
    EXPECT_LT((p[0] - p[1]).norm(), 1e-4) << MethodName(m);  // 1e-11 of ~3.5e6 m, accumulated
    EXPECT_LT(rhs[0], rhs[1]) << MethodName(m) << ": continuing should cost less";
  }
}

TEST(VehicleNominal, DeterministicAndEmptyVehicleIsANoOp) {
  for (Method m : {Method::kRk4, Method::kCvodeAdams, Method::kArkodeErk}) {
    Vehicle a = Stack(m), b = Stack(m);
    for (int k = 0; k < 20; ++k) {
      a.Step(0.1 * k, 0.1, kNoLoads);
      b.Step(0.1 * k, 0.1, kNoLoads);
    }
    EXPECT_EQ(a.State(1).p_NB_N, b.State(1).p_NB_N) << MethodName(m);
    EXPECT_EQ(a.State(1).w_NB_B, b.State(1).w_NB_B) << MethodName(m);
    EXPECT_EQ(a.LastEffort().rhs_evals, b.LastEffort().rhs_evals) << MethodName(m);
  }
  Vehicle empty(Config(Method::kCvodeBdf, kMu));
  EXPECT_NO_THROW(empty.Step(0.0, 0.1, kNoLoads));
  EXPECT_EQ(empty.LastEffort().rhs_evals, 0u);
  EXPECT_TRUE(empty.FreeBodyIds().empty());
}

// ------------------------------------------------------- off-nominal

TEST(VehicleOffNominal, BadDefinitionsThrowNamingTheBody) {
  Vehicle v(Config(Method::kRk4, kMu));
  v.AddBody(Body(1, 10.0, Vec3(1, 1, 1)));
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(Body(1, 10.0, Vec3(1, 1, 1))); }).find("duplicate body id"),
            std::string::npos);
  BodyDefinition orphan = Body(5, 1.0, Vec3(1, 1, 1));
  orphan.parent = 9;
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(orphan); }).find("body 5 'body5'.parent"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(Body(6, -1.0, Vec3(1, 1, 1))); }).find("body 6 'body6'.dry.mass"),
            std::string::npos);
  BodyDefinition t = Body(7, 1.0, Vec3(1, 1, 1));
  ThrusterConfig th;
  th.name = "x";
  th.max_thrust = 1.0;
  th.isp = 100.0;
  th.direction_B = Vec3(1, 1, 0);
  t.thrusters.push_back(th);
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(t); }).find("thrusters[0].direction"), std::string::npos);
  t.thrusters[0].direction_B = Vec3::UnitX();
  t.thrusters.push_back(t.thrusters[0]);
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(t); }).find("duplicate thruster name"), std::string::npos);
  t.thrusters.pop_back();
  t.propellant_mass = -1.0;
  EXPECT_NE(InvalidArgumentMessage([&] { v.AddBody(t); }).find("propellant_mass"), std::string::npos);
}

TEST(VehicleOffNominal, BadCommandsThrow) {
  Vehicle v = RocketInFreeSpace();
  EXPECT_NE(InvalidArgumentMessage([&] { v.SetThrottle("nope", 1.0); }).find("no thruster named 'nope'"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.SetThrottle("main", 1.5); }).find("[0, 1]"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.Separate(1); }).find("already free"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.State(42); }).find("no body with id 42"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.Step(0.0, 0.0, kNoLoads); }).find("dt > 0"), std::string::npos);
  IntegratorConfig bad;
  bad.substeps = 0;
  EXPECT_NE(InvalidArgumentMessage([&] { v.SetIntegrator(bad); }).find("substeps"), std::string::npos);
  RigidState nan;
  nan.p_NB_N.x() = std::nan("");
  EXPECT_NE(InvalidArgumentMessage([&] { v.SetInitialState(1, nan); }).find("finite"), std::string::npos);
}

TEST(VehicleOffNominal, MissingStateAndLoadsOnAttachedBodiesThrow) {
  Vehicle v(Config(Method::kRk4, kMu));
  v.AddBody(Body(1, 10.0, Vec3(1, 1, 1)));
  BodyDefinition c = Body(2, 1.0, Vec3(1, 1, 1));
  c.parent = 1;
  v.AddBody(c);
  EXPECT_NE(InvalidArgumentMessage([&] { v.Step(0.0, 0.1, kNoLoads); }).find("no initial state"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([&] { v.SetInitialState(2, RigidState{}); }).find("attached"), std::string::npos);
  RigidState s;
  s.p_NB_N = Vec3(kRe + 100e3, 0, 0);
  v.SetInitialState(1, s);
  std::map<std::uint32_t, LoadFunction> loads;
  loads[2] = [](const RigidState&, double) { return Wrench{}; };
  EXPECT_NE(InvalidArgumentMessage([&] { v.Step(0.0, 0.1, loads); }).find("attached"), std::string::npos);
}

TEST(VehicleOffNominal, NonFiniteLoadsFailTheStep) {
  Vehicle v = RocketInFreeSpace();
  std::map<std::uint32_t, LoadFunction> loads;
  loads[1] = [](const RigidState&, double) {
    Wrench w;
    w.f_N = Vec3(std::nan(""), 0, 0);
    return w;
  };
  EXPECT_THROW(v.Step(0.0, 0.1, loads), std::runtime_error);
}

}  // namespace
}  // namespace edl::dyn
