// edl_aero tests: aerodynamic-frame sign conventions, flow scalars, the
// affine map, and each model against analytic or published values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/aero/aero.hpp"
#include "edl/aero/models.hpp"
#include "edl/aero/tables.hpp"

namespace edl::aero {
namespace {

FlowInput Flow(const Vec3& v_air_B, double rho = 0.01, double a = 200.0) {
  FlowInput in;
  in.v_air_B = v_air_B;
  in.density = rho;
  in.speed_of_sound = a;
  in.temperature = 200.0;
  in.gas_constant = 191.18;
  in.gamma = 1.29;
  in.pressure = rho * 191.18 * 200.0;
  return in;
}

// --- aerodynamic frame ------------------------------------------------------

struct Quadrant {
  Vec3 cross;     // unit cross-flow direction in R
  Vec3 y_expect;  // expected Y_A in R
};

TEST(AeroFrame, FourQuadrantsOfTheIncidencePlane) {
  const double alpha = 20.0 * kDegToRad;
  const Quadrant qs[] = {{Vec3::UnitZ(), Vec3::UnitY()},
                         {Vec3::UnitY(), -Vec3::UnitZ()},
                         {-Vec3::UnitZ(), -Vec3::UnitY()},
                         {-Vec3::UnitY(), Vec3::UnitZ()}};
  for (const auto& q : qs) {
    const Vec3 v = 100.0 * (std::cos(alpha) * Vec3::UnitX() + std::sin(alpha) * q.cross);
    const AeroFrame f = ComputeAeroFrame(v);
    EXPECT_NEAR(f.alpha_total, alpha, 1e-14);
    EXPECT_NEAR(f.speed, 100.0, 1e-12);
    EXPECT_NEAR((f.R_RA.col(0) - Vec3::UnitX()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.R_RA.col(1) - q.y_expect).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.R_RA.col(2) - q.cross).norm(), 0.0, 1e-15);
    EXPECT_NEAR(f.R_RA.determinant(), 1.0, 1e-14);
    const Vec3 v_A = f.R_RA.transpose() * v;
    EXPECT_NEAR(v_A.y(), 0.0, 1e-12);
    EXPECT_GT(v_A.z(), 0.0);  // positive total angle of attack
  }
}

TEST(AeroFrame, ObliqueQuadrantAndBeyondNinetyDegrees) {
  const Vec3 v(-1.0, -2.0, 2.0);  // alpha_total = atan2(sqrt 8, -1) > 90 deg
  const AeroFrame f = ComputeAeroFrame(v);
  EXPECT_NEAR(f.alpha_total, std::atan2(std::sqrt(8.0), -1.0), 1e-14);
  const Vec3 v_A = f.R_RA.transpose() * v;
  EXPECT_NEAR(v_A.x(), -1.0, 1e-14);
  EXPECT_NEAR(v_A.y(), 0.0, 1e-14);
  EXPECT_NEAR(v_A.z(), std::sqrt(8.0), 1e-14);
}

TEST(AeroFrame, ZeroAngleOfAttackIsTheReferenceFrame) {
  const AeroFrame f = ComputeAeroFrame(Vec3(50.0, 0.0, 0.0));
  EXPECT_EQ(f.alpha_total, 0.0);
  EXPECT_TRUE(f.R_RA.isIdentity(0.0));
  const AeroFrame back = ComputeAeroFrame(Vec3(-50.0, 0.0, 0.0));
  EXPECT_NEAR(back.alpha_total, kPi, 1e-15);
  const AeroFrame still = ComputeAeroFrame(Vec3::Zero());
  EXPECT_EQ(still.alpha_total, 0.0);
}

// Linear model: CN_alpha > 0 pushes against the cross-flow, Cm_alpha < 0
// turns the axis toward the velocity (restoring), in every quadrant.
TEST(LinearAxisymmetric, ForceAndMomentSignsInAllQuadrants) {
  LinearAxisymmetricConfig c;
  c.ref.ref_area = 2.0;
  c.ref.ref_length = 1.5;
  c.ca0 = 1.0;
  c.cn_alpha = 0.5;
  c.cm_alpha = -0.1;
  const LinearAxisymmetric m(c);
  const double alpha = 10.0 * kDegToRad;
  for (const Vec3& cross : {Vec3(Vec3::UnitZ()), Vec3(Vec3::UnitY()), Vec3(-Vec3::UnitZ()), Vec3(-Vec3::UnitY())}) {
    const Vec3 v = 300.0 * (std::cos(alpha) * Vec3::UnitX() + std::sin(alpha) * cross);
    const AeroOutput o = m.Evaluate(Flow(v));
    const double qs = 0.5 * 0.01 * 300.0 * 300.0 * 2.0;
    EXPECT_NEAR(o.alpha_total, alpha, 1e-14);
    EXPECT_NEAR(o.f_B.x(), -qs * 1.0, 1e-9);
    EXPECT_NEAR(o.f_B.dot(cross), -qs * 0.5 * alpha, 1e-9);  // normal force away from the cross-flow side
    const Vec3 restore_axis = Vec3::UnitX().cross(v.normalized());
    EXPECT_GT(o.m_B.dot(restore_axis), 0.0);
    EXPECT_NEAR(o.m_B.norm(), qs * 1.5 * 0.1 * alpha, 1e-9);
    EXPECT_NEAR(o.cn, 0.5 * alpha, 1e-14);
    EXPECT_NEAR(o.cm, -0.1 * alpha, 1e-14);
  }
}

TEST(LinearAxisymmetric, ZeroIncidenceHasPureAxialForce) {
  LinearAxisymmetricConfig c;
  c.cn_alpha = 0.3;
  c.cm_alpha = -0.2;
  const AeroOutput o = LinearAxisymmetric(c).Evaluate(Flow(Vec3(400.0, 0.0, 0.0)));
  EXPECT_EQ(o.f_B.y(), 0.0);
  EXPECT_EQ(o.f_B.z(), 0.0);
  EXPECT_EQ(o.m_B.norm(), 0.0);
  EXPECT_NEAR(o.cd, 1.5, 1e-14);
}

TEST(LinearAxisymmetric, PitchDampingOpposesTheRate) {
  LinearAxisymmetricConfig c;
  c.ref.ref_length = 2.0;
  c.cmq = -0.4;
  FlowInput in = Flow(Vec3(100.0, 0.0, 0.0));
  in.w_B = Vec3(0.0, 0.5, -0.25);
  const AeroOutput o = LinearAxisymmetric(c).Evaluate(in);
  const double qsl = 0.5 * 0.01 * 1e4 * 1.0 * 2.0;
  EXPECT_NEAR(o.m_B.y(), qsl * -0.4 * 0.5 * 2.0 / 200.0, 1e-12);
  EXPECT_NEAR(o.m_B.z(), qsl * -0.4 * -0.25 * 2.0 / 200.0, 1e-12);
  EXPECT_EQ(o.m_B.x(), 0.0);
}

TEST(AeroFlow, MachAndDynamicPressure) {
  ConstantDragConfig c;
  c.cd = 2.0;
  c.ref.ref_area = 3.0;
  const AeroOutput o = ConstantDrag(c).Evaluate(Flow(Vec3(3.0, 4.0, 0.0) * 100.0, 0.02, 250.0));
  EXPECT_DOUBLE_EQ(o.mach, 2.0);
  EXPECT_DOUBLE_EQ(o.qbar, 0.5 * 0.02 * 500.0 * 500.0);
  EXPECT_NEAR((o.f_B - (-2.0 * 3.0 * o.qbar * Vec3(0.6, 0.8, 0.0))).norm(), 0.0, 1e-9);
  EXPECT_NEAR(o.cd, 2.0, 1e-14);
}

TEST(AeroFlow, AffineMapRotatesAndAddsTheMomentArm) {
  LinearAxisymmetricConfig c;
  c.ca0 = 1.0;
  c.ref.ref_area = 1.0;
  // Reference X axis along body -Z; MRP 2 m along body +X.
  c.ref.q_BR = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitY()));
  c.ref.mrp_B = Vec3(2.0, 0.0, 0.0);
  const Vec3 x_R_in_B = c.ref.q_BR * Vec3::UnitX();
  EXPECT_NEAR((x_R_in_B - Vec3(0, 0, -1)).norm(), 0.0, 1e-15);
  const AeroOutput o = LinearAxisymmetric(c).Evaluate(Flow(100.0 * x_R_in_B));
  const double qs = 0.5 * 0.01 * 1e4;
  EXPECT_NEAR((o.f_B - qs * Vec3(0, 0, 1)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((o.m_B - Vec3(2, 0, 0).cross(qs * Vec3(0, 0, 1))).norm(), 0.0, 1e-9);
}

TEST(AeroFlowOffNominal, BadInputThrows) {
  const ConstantDrag m(ConstantDragConfig{});
  EXPECT_THROW(m.Evaluate(Flow(Vec3(NAN, 0, 0))), std::invalid_argument);
  EXPECT_THROW(m.Evaluate(Flow(Vec3(1, 0, 0), -1.0)), std::invalid_argument);
  EXPECT_THROW(m.Evaluate(Flow(Vec3(1, 0, 0), 0.01, 0.0)), std::invalid_argument);
  ConstantDragConfig bad;
  bad.ref.ref_area = 0.0;
  EXPECT_THROW(ConstantDrag{bad}, std::invalid_argument);
  bad = {};
  bad.ref.q_BR = Quat(2, 0, 0, 0);
  EXPECT_THROW(ConstantDrag{bad}, std::invalid_argument);
}

// --- tables -------------------------------------------------------------------

TEST(AeroTables, PathfinderCdCsvIsExactOnItsRows) {
  const Table1D t = ReadMachCdCsv(std::string(EDL_SCENARIO_DATA_DIR) + "/pathfinder_cd.csv");
  ASSERT_EQ(t.x().size(), 11u);
  EXPECT_DOUBLE_EQ(t.Evaluate(2.0), 1.551);
  EXPECT_DOUBLE_EQ(t.Evaluate(20.0), 1.706);
  EXPECT_DOUBLE_EQ(t.Evaluate(30.0), 1.706);  // held
  EXPECT_NEAR(t.Evaluate(2.5), 0.5 * (1.551 + 1.584), 1e-15);
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(AeroTables, CoefficientTableExactOnGridAndBilinearBetween) {
  const std::string path = WriteTemp("coef.csv",
                                     "# test\nmach,alpha_deg,ca,cn,cm\n"
                                     "2,0,1.0,0.0,0.0\n2,10,1.1,-0.1,-0.01\n"
                                     "10,10,1.6,-0.2,-0.03\n10,0,1.5,0.0,0.0\n");
  const CoefficientTable t = ReadCoefficientCsv(path);
  const Coefficients3 g = t.Evaluate(10.0, 10.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(g.ca, 1.6);
  EXPECT_DOUBLE_EQ(g.cn, -0.2);
  EXPECT_DOUBLE_EQ(g.cm, -0.03);
  const Coefficients3 mid = t.Evaluate(6.0, 5.0 * kDegToRad);
  EXPECT_NEAR(mid.ca, 0.25 * (1.0 + 1.1 + 1.5 + 1.6), 1e-14);
  EXPECT_NEAR(mid.cn, 0.25 * (-0.1 - 0.2), 1e-14);
}

TEST(AeroTablesOffNominal, BadCsvNamesFileAndLine) {
  const std::string bad_header = WriteTemp("h.csv", "mach,cd,extra\n1,2,3\n");
  try {
    ReadMachCdCsv(bad_header);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("h.csv:1"), std::string::npos) << e.what();
  }
  const std::string holes = WriteTemp("g.csv", "mach,alpha_deg,ca,cn,cm\n1,0,1,0,0\n2,5,1,0,0\n");
  EXPECT_THROW(ReadCoefficientCsv(holes), std::invalid_argument);
  const std::string nan = WriteTemp("n.csv", "mach,cd\n1,abc\n");
  EXPECT_THROW(ReadMachCdCsv(nan), std::invalid_argument);
  EXPECT_THROW(ReadMachCdCsv(testing::TempDir() + "missing.csv"), std::invalid_argument);
}

// --- sphere-cone ---------------------------------------------------------------

TEST(SphereCone, StagnationPressureCoefficientPublishedLimits) {
  // Anderson, Hypersonic and High-Temperature Gas Dynamics: Cp_max -> 1.839
  // for gamma = 1.4 as M -> infinity; 2 for gamma -> 1.
  EXPECT_NEAR(StagnationPressureCoefficient(1e4, 1.4), 1.839, 5e-4);
  EXPECT_NEAR(StagnationPressureCoefficient(1e4, 1.0001), 2.0, 1e-3);
  // Normal-shock tables (NACA 1135), M = 2, gamma = 1.4: p02/p1 = 5.640.
  EXPECT_NEAR(StagnationPressureCoefficient(2.0, 1.4), 2.0 / (1.4 * 4.0) * (5.640 - 1.0), 2e-3);
  // Continuous at Mach 1 and incompressible limit 1 at low Mach.
  EXPECT_NEAR(StagnationPressureCoefficient(1.0 - 1e-9, 1.29), StagnationPressureCoefficient(1.0, 1.29), 1e-8);
  EXPECT_NEAR(StagnationPressureCoefficient(1e-3, 1.29), 1.0, 1e-6);
}

// Newtonian axial force of a sphere-cone at zero incidence (closed form):
// CA / Cp_max = (1 - sin^4 th) (rn/rb)^2 / 2 + sin^2 th (1 - (rn/rb)^2 cos^2 th).
TEST(SphereCone, NewtonianZeroIncidenceMatchesClosedForm) {
  for (double th_deg : {45.0, 60.0, 70.0}) {
    SphereConeConfig c;
    c.half_angle = th_deg * kDegToRad;
    c.n_meridian = c.n_azimuth = 48;
    const SphereCone m(c);
    const double th = c.half_angle, k = c.nose_radius / c.base_radius;
    const double exact = 0.5 * (1.0 - std::pow(std::sin(th), 4)) * k * k +
                         std::pow(std::sin(th), 2) * (1.0 - k * k * std::pow(std::cos(th), 2));
    const SphereConeCoefficients n = m.Newtonian(0.0, 1.0);
    EXPECT_NEAR(n.ca, exact, 2e-4 * exact) << th_deg;
    EXPECT_NEAR(n.cn, 0.0, 1e-12);
    EXPECT_NEAR(n.cm, 0.0, 1e-12);
  }
  // The default 24 x 24 mesh on the Pathfinder geometry: within 1e-4.
  const SphereCone d(SphereConeConfig{});
  const double th = 70.0 * kDegToRad, k = 0.6638 / 1.325;
  const double exact = 0.5 * (1.0 - std::pow(std::sin(th), 4)) * k * k +
                       std::pow(std::sin(th), 2) * (1.0 - k * k * std::pow(std::cos(th), 2));
  EXPECT_NEAR(d.Newtonian(0.0, 1.0).ca, exact, 1e-4 * exact);
}

// Free-molecular sharp cone at zero incidence: every element sees the same
// angle, CA = Cp(th) + Ctau(th) cot(th) with Schaaf & Chambre's element
// coefficients (a nose 1e-6 of the base keeps the geometry valid).
TEST(SphereCone, FreeMolecularSharpConeMatchesElementFormula) {
  SphereConeConfig c;
  c.half_angle = 60.0 * kDegToRad;
  c.nose_radius = 1e-6;
  c.base_radius = 1.0;
  const SphereCone m(c);
  const double s = 5.0, tw = 0.5, th = c.half_angle;
  const double x = s * std::sin(th), sp = std::sqrt(kPi);
  const double e = std::exp(-x * x), er = 1.0 + std::erf(x);
  const double cp = ((x / sp + 0.5 * std::sqrt(tw)) * e + (x * x + 0.5 + 0.5 * sp * std::sqrt(tw) * x) * er) / (s * s);
  const double ct = std::cos(th) / (s * sp) * (e + sp * x * er);
  const double exact = cp + ct / std::tan(th);
  EXPECT_NEAR(m.FreeMolecular(0.0, s, tw).ca, exact, 1e-4 * exact);
}

// The Pathfinder geometry (rn 0.6638 m, rb 1.325 m, 70 deg) against the
// published hypersonic CD (shared/reference: 1.6-1.7 hypersonic, table
// 1.646 at Mach 10 and 1.706 at Mach 20). Modified Newtonian is a model, so
// the tolerance is a 5 % engineering band; the figures are printed for the
// docs (measured, 24 x 24 panels: 1.6535 at M10, +0.5 %; 1.6590 at M20, -2.8 %).
TEST(SphereCone, PathfinderHypersonicDragAgainstPublishedTable) {
  const SphereCone m(SphereConeConfig{});
  const double cd20 = m.Newtonian(0.0, StagnationPressureCoefficient(20.0, 1.29)).ca;
  const double cd10 = m.Newtonian(0.0, StagnationPressureCoefficient(10.0, 1.29)).ca;
  std::printf("sphere-cone CD: Newtonian M20 %.4f (table 1.706), M10 %.4f (table 1.646)\n", cd20, cd10);
  EXPECT_NEAR(cd20, 1.706, 0.05 * 1.706);
  EXPECT_NEAR(cd10, 1.646, 0.05 * 1.646);
}

// Free molecular: the hyperthermal limit (s -> infinity) of diffuse
// reflection absorbs all incident momentum: CA = 2 on any convex forebody at zero
// incidence; the published "about 2.0". At finite s the re-emission term
// (~ sqrt(pi Tw/T) / s) raises it: printed at Pathfinder-like entry
// conditions (s = 30, Tw/T = 2).
TEST(SphereCone, FreeMolecularDragTendsToTwo) {
  const SphereCone m(SphereConeConfig{});
  const double cd_inf = m.FreeMolecular(0.0, 1e4, 1.0).ca;
  const double cd_30 = m.FreeMolecular(0.0, 30.0, 2.0).ca;
  std::printf("sphere-cone free-molecular CD: s=1e4 %.4f, s=30 Tw/T=2 %.4f (published ~2.0)\n", cd_inf, cd_30);
  EXPECT_NEAR(cd_inf, 2.0, 2e-3);
  EXPECT_GT(cd_30, 2.0);
  EXPECT_LT(cd_30, 2.15);
}

TEST(SphereCone, BridgesContinuumToFreeMolecularWithDensity) {
  const SphereCone m(SphereConeConfig{});
  double prev = 0.0;
  for (double rho : {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12}) {
    FlowInput in = Flow(Vec3(7000.0, 0.0, 0.0), rho, 180.0);
    in.temperature = 150.0;
    const AeroOutput o = m.Evaluate(in);
    EXPECT_GE(o.cd, prev - 1e-12) << rho;  // CD rises monotonically toward free molecular
    prev = o.cd;
    EXPECT_TRUE(std::isfinite(o.knudsen));
  }
  EXPECT_GT(prev, 1.9);
}

TEST(SphereCone, IncidenceGivesNegativeLiftAndARestoringMoment) {
  // A blunt body flying at positive alpha has negative lift
  // (CL = CN cos a - CA sin a < 0: the axial force dominates), and about a
  // centre of mass behind the nose the moment is restoring.
  SphereConeConfig c;
  c.ref.mrp_B = Vec3(0.8, 0.0, 0.0);  // nose 0.8 m ahead of the body origin (the CG)
  const SphereCone m(c);
  const double alpha = 10.0 * kDegToRad;
  const Vec3 v = 5000.0 * Vec3(std::cos(alpha), 0.0, std::sin(alpha));
  const AeroOutput o = m.Evaluate(Flow(v, 1e-3, 200.0));
  EXPECT_LT(o.cn * std::cos(alpha) - o.ca * std::sin(alpha), 0.0);
  EXPECT_GT(o.m_B.dot(Vec3::UnitX().cross(v.normalized())), 0.0);
}

TEST(SphereConeOffNominal, BadGeometryThrows) {
  SphereConeConfig c;
  c.half_angle = 95.0 * kDegToRad;
  EXPECT_THROW(SphereCone{c}, std::invalid_argument);
  c = {};
  c.base_radius = 0.1;  // smaller than the nose tangency radius
  EXPECT_THROW(SphereCone{c}, std::invalid_argument);
  c = {};
  c.n_azimuth = 2;
  EXPECT_THROW(SphereCone{c}, std::invalid_argument);
}

// --- bridging -------------------------------------------------------------------

TEST(Bridging, SineSquaredEndpointsAndMidpoint) {
  const BridgingConfig b;
  EXPECT_EQ(BridgingFraction(b, 1e-4), 0.0);
  EXPECT_NEAR(BridgingFraction(b, 1e-3), 0.0, 1e-15);
  EXPECT_NEAR(BridgingFraction(b, 0.1), 0.5, 1e-15);
  EXPECT_NEAR(BridgingFraction(b, 10.0), 1.0, 1e-15);
  EXPECT_EQ(BridgingFraction(b, 100.0), 1.0);
  // Wilmoth's form sin^2(pi (3/8 + log10 Kn / 8)).
  EXPECT_NEAR(BridgingFraction(b, 0.02), std::pow(std::sin(kPi * (0.375 + std::log10(0.02) / 8.0)), 2), 1e-14);
  BridgingConfig e;
  e.kind = BridgingKind::kErfLog;
  EXPECT_NEAR(BridgingFraction(e, 0.1), 0.5, 1e-15);
  EXPECT_LT(BridgingFraction(e, 1e-3), 0.003);
  EXPECT_GT(BridgingFraction(e, 10.0), 0.997);
}

// --- parachute ------------------------------------------------------------------

TEST(Parachute, InflationLawAndFullDrag) {
  ParachuteConfig c;
  c.nominal_diameter = 12.7;
  c.cd = Table1D({0.0}, {0.4});
  c.inflation_time = 2.0;
  c.inflation_exponent = 2.0;
  const Parachute p(c);
  EXPECT_EQ(p.AreaFraction(9.99, 10.0), 0.0);
  EXPECT_DOUBLE_EQ(p.AreaFraction(11.0, 10.0), 0.25);
  EXPECT_DOUBLE_EQ(p.AreaFraction(12.0, 10.0), 1.0);
  EXPECT_DOUBLE_EQ(p.AreaFraction(50.0, 10.0), 1.0);
  FlowInput in = Flow(Vec3(0.0, 0.0, 80.0));
  in.t = 15.0;
  const AeroOutput o = p.Evaluate(in, 10.0);
  const double s = kPi * 12.7 * 12.7 / 4.0;
  EXPECT_NEAR(o.f_B.z(), -0.4 * s * 0.5 * 0.01 * 6400.0, 1e-9);
  EXPECT_NEAR(o.cd, 0.4, 1e-14);
  in.t = 5.0;
  EXPECT_EQ(p.Evaluate(in, 10.0).f_B.norm(), 0.0);
  EXPECT_EQ(p.Evaluate(in, std::numeric_limits<double>::infinity()).f_B.norm(), 0.0);
}

TEST(ParachuteOffNominal, BadInflationThrows) {
  ParachuteConfig c;
  c.cd = Table1D({0.0}, {0.4});
  c.inflation_time = 0.0;
  EXPECT_THROW(Parachute{c}, std::invalid_argument);
  c.inflation_time = 1.0;
  c.cd = Table1D();
  EXPECT_THROW(Parachute{c}, std::invalid_argument);
}

// --- damping derivatives (NESC tumbling brick) ----------------------------------

TEST(DampingDerivatives, MomentsFollowTheCheckCaseDefinition) {
  DampingDerivativesConfig c;
  c.ref.ref_area = 0.5;
  c.span = 0.4;
  c.chord = 0.8;
  c.clp = -1.0;
  c.cmq = -2.0;
  c.cnr = -3.0;
  FlowInput in = Flow(Vec3(20.0, 0.0, 0.0), 1.2, 340.0);
  in.w_B = Vec3(1.0, 2.0, 3.0);
  const AeroOutput o = DampingDerivatives(c).Evaluate(in);
  const double qs = 0.5 * 1.2 * 400.0 * 0.5;
  EXPECT_NEAR(o.m_B.x(), qs * 0.4 * -1.0 * 1.0 * 0.4 / 40.0, 1e-12);
  EXPECT_NEAR(o.m_B.y(), qs * 0.8 * -2.0 * 2.0 * 0.8 / 40.0, 1e-12);
  EXPECT_NEAR(o.m_B.z(), qs * 0.4 * -3.0 * 3.0 * 0.4 / 40.0, 1e-12);
  EXPECT_EQ(o.f_B.norm(), 0.0);
  in.v_air_B = Vec3::Zero();
  EXPECT_EQ(DampingDerivatives(c).Evaluate(in).m_B.norm(), 0.0);
}

// --- Knudsen-bridged table ------------------------------------------------------

TEST(AxisymmetricTable, FreeMolecularTableTakesOverInRarefiedFlow) {
  AxisymmetricTableConfig c;
  c.continuum = CoefficientTable({2.0, 20.0}, {0.0}, {{1.5, 0, 0}, {1.7, 0, 0}});
  c.has_free_molecular = true;
  c.free_molecular = CoefficientTable({2.0}, {0.0}, {{2.1, 0, 0}});
  c.ref.ref_length = 2.65;
  const AxisymmetricTable t(c);
  FlowInput dense = Flow(Vec3(2000.0, 0, 0), 1e-2, 200.0);
  EXPECT_NEAR(t.Evaluate(dense).ca, 1.5 + 0.2 * 8.0 / 18.0, 1e-12);  // Mach 10, continuum
  FlowInput thin = Flow(Vec3(2000.0, 0, 0), 1e-12, 200.0);
  EXPECT_NEAR(t.Evaluate(thin).ca, 2.1, 1e-12);
  EXPECT_GT(t.Evaluate(thin).knudsen, 10.0);
}

TEST(SumAero, AddsForcesAndMoments) {
  std::vector<std::unique_ptr<AeroModel>> parts;
  ConstantDragConfig a;
  a.cd = 1.0;
  ConstantDragConfig b;
  b.cd = 0.5;
  b.ref.mrp_B = Vec3(0, 1, 0);
  parts.push_back(std::make_unique<ConstantDrag>(a));
  parts.push_back(std::make_unique<ConstantDrag>(b));
  const SumAero s(std::move(parts));
  const AeroOutput o = s.Evaluate(Flow(Vec3(100, 0, 0)));
  EXPECT_NEAR(o.f_B.x(), -1.5 * 50.0, 1e-9);
  EXPECT_NEAR(o.m_B.z(), 0.5 * 50.0, 1e-9);  // (0,1,0) x (-25,0,0) = (0,0,25)
}

// --- ScaledAero (the `scale` dispersion) ---------------------------------------

// Models with force and moment off the axis (MRP offset, incidence, rates).
std::vector<std::unique_ptr<AeroModel>> ScaledAeroSubjects() {
  std::vector<std::unique_ptr<AeroModel>> m;
  LinearAxisymmetricConfig lin;
  lin.ref = {Vec3(-0.19, 0.02, 0.0), Quat::Identity(), 5.526, 2.65};
  lin.ca0 = 1.6;
  lin.cn_alpha = -0.09;
  lin.cm_alpha = -0.11;
  lin.cmq = -0.10;
  lin.cm0 = 0.01;
  m.push_back(std::make_unique<LinearAxisymmetric>(lin));
  SphereConeConfig cone;
  cone.ref.mrp_B = Vec3(0.8, 0.0, 0.0);
  cone.n_meridian = 8;
  cone.n_azimuth = 8;
  m.push_back(std::make_unique<SphereCone>(cone));
  DampingDerivativesConfig damp;
  damp.clp = -0.3;
  damp.cmq = -0.5;
  damp.cnr = -0.4;
  damp.cd = 1.1;
  m.push_back(std::make_unique<DampingDerivatives>(damp));
  std::vector<std::unique_ptr<AeroModel>> parts;
  parts.push_back(std::make_unique<LinearAxisymmetric>(lin));
  ConstantDragConfig cd;
  cd.cd = 0.7;
  cd.ref.mrp_B = Vec3(-1.0, 0.3, 0.0);
  parts.push_back(std::make_unique<ConstantDrag>(cd));
  m.push_back(std::make_unique<SumAero>(std::move(parts)));
  return m;
}

TEST(ScaledAero, ForceMomentAndCoefficientsAreScaleTimesTheModels) {
  for (double scale : {0.9, 1.1, 2.5}) {
    std::vector<std::unique_ptr<AeroModel>> wrapped = ScaledAeroSubjects();
    const std::vector<std::unique_ptr<AeroModel>> plain = ScaledAeroSubjects();
    for (std::size_t k = 0; k < plain.size(); ++k) {
      const std::string name(plain[k]->Name());
      const ScaledAero s(std::move(wrapped[k]), scale);
      EXPECT_EQ(s.Name(), name);
      EXPECT_EQ(s.scale(), scale);
      EXPECT_TRUE(s.NeedsAtmosphere());
      for (double mach : {0.6, 2.0, 10.0, 25.0}) {
        for (double alpha_deg : {0.0, 4.0, 11.0, 30.0}) {
          SCOPED_TRACE(name + " scale " + std::to_string(scale) + " M " + std::to_string(mach) + " alpha " +
                       std::to_string(alpha_deg));
          // Incidence partly in pitch, partly in yaw, with body rates.
          const double al = alpha_deg * kDegToRad;
          const Vec3 dir = Vec3(std::cos(al), 0.3 * std::sin(al), std::sin(al)).normalized();
          FlowInput in = Flow(mach * 200.0 * dir);
          in.w_B = Vec3(0.05, -0.02, 0.03);
          const AeroOutput u = plain[k]->Evaluate(in);
          const AeroOutput o = s.Evaluate(in);
          ASSERT_GT(u.f_B.norm(), 0.0);
          for (int i = 0; i < 3; ++i) {
            EXPECT_EQ(o.f_B[i], scale * u.f_B[i]);
            EXPECT_EQ(o.m_B[i], scale * u.m_B[i]);
          }
          EXPECT_EQ(o.ca, scale * u.ca);
          EXPECT_EQ(o.cn, scale * u.cn);
          EXPECT_EQ(o.cm, scale * u.cm);
          EXPECT_EQ(o.cd, scale * u.cd);
          // Flow scalars are the model's.
          EXPECT_EQ(o.mach, u.mach);
          EXPECT_EQ(o.qbar, u.qbar);
          EXPECT_EQ(o.alpha_total, u.alpha_total);
          EXPECT_TRUE(o.knudsen == u.knudsen || (std::isnan(o.knudsen) && std::isnan(u.knudsen)));
        }
      }
    }
  }
}

TEST(ScaledAeroOffNominal, RejectsNullAndBadScales) {
  for (double scale : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    try {
      ScaledAero s(std::make_unique<ConstantDrag>(ConstantDragConfig{}), scale);
      ADD_FAILURE() << "accepted scale " << scale;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("scale"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ScaledAero(nullptr, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace edl::aero
