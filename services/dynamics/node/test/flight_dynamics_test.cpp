// Unit tests of FlightDynamics (the dynamics node's per-step physics) on the
// Pathfinder vehicle of scenarios/pathfinder.yaml, against physics:
//  - a separation command conserves the linear and angular momentum of the
//    vehicle (internal impulse pair; Newton's third law), to round-off;
//  - a deploy command adds the parachute's drag area CD S (12.7 m disk-gap-band,
//    CD 0.40: Spencer et al. 1999, the scenario's values) once inflated, and
//    none at the deploy instant (inflation law of edl/aero/models.hpp);
//  - off-nominal commands and call orders throw, naming what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "dynamics_node.hpp"
#include "edl/config.hpp"

namespace edl::dyn {
namespace {

DynamicsConfig Pathfinder() {
  const config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
  return ParseDynamicsConfig(config::RootOf(doc));
}

// A still, uniform atmosphere at every body (Mars near 10 km: of the order of
// the glenn model's values).
std::vector<AtmosphereInput> Air(const FlightDynamics& fd) {
  std::vector<AtmosphereInput> out;
  for (const auto& b : fd.config().bodies) {
    AtmosphereInput a;
    a.body_id = b.id;
    a.alt = 10e3;
    a.density = 0.008;
    a.speed_of_sound = 235.0;
    a.pressure = 300.0;
    a.temperature = 220.0;
    a.gamma = 1.29;
    a.gas_constant = 191.8;
    out.push_back(a);
  }
  return out;
}

struct Momentum {
  Vec3 linear{Vec3::Zero()}, angular{Vec3::Zero()};  // N, about the planet centre
};

// Sum over every body of m v_com and m r_com x v_com + R I R^T w.
Momentum MomentumOf(const Vehicle& v) {
  Momentum h;
  for (const std::uint32_t id : v.BodyIds()) {
    const RigidState s = v.State(id);
    const MassProperties mp = v.BodyMassProperties(id);
    const Mat3 R = s.q_NB.toRotationMatrix();
    const Vec3 w_N = R * s.w_NB_B;
    const Vec3 r = s.p_NB_N + R * mp.com_B;
    const Vec3 vc = s.v_NB_N + w_N.cross(R * mp.com_B);
    h.linear += mp.mass * vc;
    h.angular += mp.mass * r.cross(vc) + R * mp.inertia_B * R.transpose() * w_N;
  }
  return h;
}

Vec3 ComVelocity(const Vehicle& v, std::uint32_t id) {
  const RigidState s = v.State(id);
  const Mat3 R = s.q_NB.toRotationMatrix();
  return s.v_NB_N + (R * s.w_NB_B).cross(R * v.BodyMassProperties(id).com_B);
}

TEST(FlightDynamics, SeparationCommandConservesMomentum) {
  FlightDynamics fd(Pathfinder());
  // Fly 2 s so the vehicle has left the entry state (spin, drag).
  for (std::uint64_t k = 0; k < 200; ++k) {
    fd.Step(k, static_cast<SimTimeNs>(k) * 10'000'000, 10'000'000, Air(fd));
  }
  const Momentum before = MomentumOf(fd.vehicle());
  const std::uint32_t hs = 2;
  ASSERT_EQ(fd.config().bodies[hs - 1].name, "heatshield");
  const Vec3 v_hs_before = ComVelocity(fd.vehicle(), hs);
  const CommandEvent e = fd.Execute({DynamicsCommand::Kind::kSeparate, "heatshield", 0.0, ""}, 2.0);
  EXPECT_EQ(e.kind, "separation");
  EXPECT_EQ(e.detail, "heatshield from entry_vehicle");
  EXPECT_EQ(fd.vehicle().FreeBodyIds().size(), 2u);
  const Momentum after = MomentumOf(fd.vehicle());
  EXPECT_LT((after.linear - before.linear).norm(), 1e-12 * before.linear.norm());
  EXPECT_LT((after.angular - before.angular).norm(), 1e-12 * before.angular.norm());
  // The 200 N s spring impulse along the heat shield's x axis changes its
  // CoM velocity by J / m (64 kg: 3.125 m/s).
  const Vec3 dv = ComVelocity(fd.vehicle(), hs) - v_hs_before;
  const Vec3 expected = fd.vehicle().State(hs).q_NB * Vec3(200.0 / 64.0, 0.0, 0.0);
  EXPECT_LT((dv - expected).norm(), 1e-9);
}

TEST(FlightDynamics, DeployCommandAddsParachuteDragArea) {
  FlightDynamics fd(Pathfinder());
  const double t0 = 0.0;
  const auto air = Air(fd);
  const double before = fd.Loads(air, t0)[0].drag_area;
  fd.Execute({DynamicsCommand::Kind::kDeploy, "main", 0.0, ""}, t0);
  EXPECT_EQ(fd.DeployTime("main"), t0);
  // At the deploy instant the canopy has no projected area yet.
  EXPECT_NEAR(fd.Loads(air, t0)[0].drag_area, before, 1e-9 * before);
  // Inflated (inflation time 1 s): CD S = 0.40 pi 12.7^2 / 4 on top. The
  // canopy trails the attach point's air velocity, on the spin axis: the
  // same direction as the vehicle's up to the planet's rotation (1e-4 rad/s x 1 m).
  const double cds = 0.40 * kPi * 12.7 * 12.7 / 4.0;
  const double after = fd.Loads(air, t0 + 5.0)[0].drag_area;
  EXPECT_NEAR(after - before, cds, 1e-6 * cds);
  // Every body of the composite reports the composite's loads.
  const auto loads = fd.Loads(air, t0 + 5.0);
  EXPECT_EQ(loads[1].drag_area, after);
  EXPECT_EQ(loads[2].drag_area, after);
}

TEST(FlightDynamics, AeroSwitchSelectsTheNamedModel) {
  FlightDynamics fd(Pathfinder());
  EXPECT_EQ(fd.ActiveAero(1), "default");
  const CommandEvent e = fd.Execute({DynamicsCommand::Kind::kSwitchModel, "entry_vehicle.aero", 0.0, "backshell"}, 0.0);
  EXPECT_EQ(e.kind, "aero_model");
  EXPECT_EQ(fd.ActiveAero(1), "backshell");
  // The backshell model: constant CD 1.0 on 5.526 m^2, along the wind (the
  // entry attitude is nose into the wind).
  const auto air = Air(fd);
  const double cda = fd.Loads(air, 0.0)[0].drag_area;
  EXPECT_NEAR(cda, 5.526, 1e-6 * 5.526);
}

TEST(FlightDynamicsOffNominal, SecondDeployThrows) {
  FlightDynamics fd(Pathfinder());
  fd.Execute({DynamicsCommand::Kind::kDeploy, "main", 0.0, ""}, 1.0);
  try {
    fd.Execute({DynamicsCommand::Kind::kDeploy, "main", 0.0, ""}, 2.0);
    FAIL() << "second deploy accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'main' is already deployed"), std::string::npos) << e.what();
  }
}

TEST(FlightDynamicsOffNominal, UnknownTargetsThrow) {
  FlightDynamics fd(Pathfinder());
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kDeploy, "drogue", 0.0, ""}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kSeparate, "rover", 0.0, ""}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kSeparate, "entry_vehicle", 0.0, ""}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kSwitchModel, "integrator", 0.0, "euler"}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kSwitchModel, "lander.aero", 0.0, "x"}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.Execute({DynamicsCommand::Kind::kSwitchModel, "lander.dof", 0.0, "4"}, 0.0), std::runtime_error);
  EXPECT_THROW(fd.DeployTime("drogue"), std::invalid_argument);
}

TEST(FlightDynamicsOffNominal, MissingSampleAndAdvanceWithoutLoadsThrow) {
  FlightDynamics fd(Pathfinder());
  EXPECT_THROW(fd.Advance(0, 0, 10'000'000), std::runtime_error);
  try {
    fd.Loads({}, 0.0);
    FAIL() << "loads without an atmosphere sample";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no atmosphere sample for body entry_vehicle"), std::string::npos);
  }
}

}  // namespace
}  // namespace edl::dyn
