// Mass properties against hand-computed values (parallel-axis theorem worked
// by hand in the comments) and the physical-validity rules of Validate.
#include "edl/dyn/mass_properties.hpp"
#include "edl/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace edl::dyn {
namespace {

using test::InvalidArgumentMessage;

MassProperties Mp(double m, const Vec3& c, const Vec3& diag) {
  MassProperties mp;
  mp.mass = m;
  mp.com_B = c;
  mp.inertia_B = diag.asDiagonal();
  return mp;
}

// Part A: 2 kg, CoM at its origin, I = diag(1, 1, 1).
// Part B: 1 kg, CoM at (1, 0, 0) in its frame, I = diag(0.1, 0.2, 0.25),
// frame at (3, 0, 0) in the composite, turned +90 deg about z.
// B's CoM in the composite: (3, 0, 0) + Rz(90)(1, 0, 0) = (3, 1, 0); its
// inertia in composite axes diag(0.2, 0.1, 0.25).
// Total 3 kg, CoM (2*0 + 1*3, 2*0 + 1*1, 0) / 3 = (1, 1/3, 0).
// A: d = (-1, -1/3, 0), m(|d|^2 E - d d^T) = 2 [[1/9, -1/3, 0], [-1/3, 1, 0], [0, 0, 10/9]]
// B: d = (2, 2/3, 0),   m(|d|^2 E - d d^T) = 1 [[4/9, -4/3, 0], [-4/3, 4, 0], [0, 0, 40/9]]
// Ixx = 1 + 2/9 + 4/9 + 0.2, Iyy = 1 + 2 + 4 + 0.1, Izz = 1 + 20/9 + 40/9 + 0.25,
// Ixy = -2/3 - 4/3 = -2 (product-of-inertia term of the tensor).
TEST(MassPropertiesNominal, CombineMatchesHandComputedComposite) {
  const MassProperties a = Mp(2.0, Vec3::Zero(), Vec3(1, 1, 1));
  const MassProperties b = Mp(1.0, Vec3(1, 0, 0), Vec3(0.1, 0.2, 0.25));
  Pose pb;
  pb.p_PC_P = Vec3(3, 0, 0);
  pb.q_PC = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  const MassProperties c = Combine({{a, Pose{}}, {b, pb}});
  EXPECT_DOUBLE_EQ(c.mass, 3.0);
  EXPECT_NEAR((c.com_B - Vec3(1.0, 1.0 / 3.0, 0.0)).norm(), 0.0, 1e-15);
  Mat3 expected;
  expected << 1.0 + 2.0 / 9 + 4.0 / 9 + 0.2, -2.0, 0.0,  //
      -2.0, 7.1, 0.0,                                    //
      0.0, 0.0, 1.0 + 20.0 / 9 + 40.0 / 9 + 0.25;
  EXPECT_LT((c.inertia_B - expected).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NO_THROW(Validate(c, "composite"));
}

TEST(MassPropertiesNominal, ShiftAndRotateHelpers) {
  // Thin rod of mass m, length L along x: I_C = m L^2 / 12 about y and z;
  // about an end (d = L/2): m L^2 / 3.
  const double m = 3.0, L = 2.0;
  const Mat3 Ic = Vec3(0.0, m * L * L / 12.0, m * L * L / 12.0).asDiagonal();
  const Mat3 Iend = ShiftInertiaFromCom(Ic, m, Vec3(L / 2.0, 0, 0));
  EXPECT_NEAR(Iend(1, 1), m * L * L / 3.0, 1e-15);
  EXPECT_NEAR(Iend(2, 2), m * L * L / 3.0, 1e-15);
  EXPECT_NEAR(Iend(0, 0), 0.0, 1e-15);
  EXPECT_LT((ShiftInertiaToCom(Iend, m, Vec3(L / 2.0, 0, 0)) - Ic).norm(), 1e-15);
  // The rod turned to lie along y.
  const Mat3 R = Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Ir = RotateInertia(Ic, R);
  EXPECT_NEAR(Ir(0, 0), m * L * L / 12.0, 1e-15);
  EXPECT_NEAR(Ir(1, 1), 0.0, 1e-15);
}

TEST(MassPropertiesNominal, PointMassAddedAtOffset) {
  // 10 kg sphere-like body I = diag(1,1,1) at the origin plus 2 kg at (0, 0, 6):
  // CoM z = 12/12 = 1; Ixx = 1 + 10 * 1^2 + 2 * 5^2 = 61, Izz = 1.
  const MassProperties p = AddPointMass(Mp(10.0, Vec3::Zero(), Vec3(1, 1, 1)), 2.0, Vec3(0, 0, 6));
  EXPECT_DOUBLE_EQ(p.mass, 12.0);
  EXPECT_NEAR(p.com_B.z(), 1.0, 1e-15);
  EXPECT_NEAR(p.inertia_B(0, 0), 61.0, 1e-12);
  EXPECT_NEAR(p.inertia_B(1, 1), 61.0, 1e-12);
  EXPECT_NEAR(p.inertia_B(2, 2), 1.0, 1e-12);
  const MassProperties same = AddPointMass(p, 0.0, Vec3(5, 5, 5));
  EXPECT_EQ(same.inertia_B, p.inertia_B);
}

TEST(MassPropertiesNominal, ComposeAndExpressInParent) {
  Pose ab;
  ab.p_PC_P = Vec3(1, 0, 0);
  ab.q_PC = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  Pose bc;
  bc.p_PC_P = Vec3(1, 0, 0);
  const Pose ac = Compose(ab, bc);
  EXPECT_LT((ac.p_PC_P - Vec3(1, 1, 0)).norm(), 1e-15);
  const MassProperties in_a = ExpressInParent(Mp(1.0, Vec3(0, 1, 0), Vec3(1, 2, 3)), ab);
  EXPECT_LT((in_a.com_B - Vec3(0, 0, 0)).norm(), 1e-15);  // (1,0,0) + Rz90 (0,1,0) = (0,0,0)
  EXPECT_NEAR(in_a.inertia_B(0, 0), 2.0, 1e-15);
  EXPECT_NEAR(in_a.inertia_B(1, 1), 1.0, 1e-15);
}

TEST(MassPropertiesOffNominal, InvalidPropertiesThrowNamingWhat) {
  MassProperties mp = Mp(1.0, Vec3::Zero(), Vec3(1, 1, 1));
  mp.mass = 0.0;
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(mp, "heatshield"); }).find("heatshield.mass"), std::string::npos);
  mp = Mp(1.0, Vec3::Zero(), Vec3(1, 1, 1));
  mp.inertia_B(0, 1) = 0.1;
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(mp, "b"); }).find("symmetric"), std::string::npos);
  mp = Mp(1.0, Vec3::Zero(), Vec3(1, -1, 1));
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(mp, "b"); }).find("positive definite"), std::string::npos);
  mp = Mp(1.0, Vec3::Zero(), Vec3(1, 1, 3));  // 1 + 1 < 3
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(mp, "b"); }).find("triangle"), std::string::npos);
  mp = Mp(1.0, Vec3(std::nan(""), 0, 0), Vec3(1, 1, 1));
  EXPECT_NE(InvalidArgumentMessage([&] { Validate(mp, "b"); }).find("b.com"), std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { Combine({}); }).find("no parts"), std::string::npos);
  // A flat plate (I1 + I2 = I3) is physical.
  EXPECT_NO_THROW(Validate(Mp(1.0, Vec3::Zero(), Vec3(1, 2, 3)), "plate"));
}

}  // namespace
}  // namespace edl::dyn
