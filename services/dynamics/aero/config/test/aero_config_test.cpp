#include "edl/aero/aero_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

namespace edl::aero {
namespace {

config::Document Doc(const std::string& yaml) {
  // Relative CSV paths resolve against the origin's directory: the data dir.
  return config::LoadText(yaml, std::string(EDL_SCENARIO_DATA_DIR) + "/inline.yaml");
}

FlowInput Flow(double speed) {
  FlowInput in;
  in.v_air_B = Vec3(speed, 0, 0);
  in.density = 0.01;
  in.speed_of_sound = 200.0;
  in.temperature = 200.0;
  in.gas_constant = 191.18;
  in.gamma = 1.29;
  return in;
}

TEST(AeroConfig, EveryModelParses) {
  const char* cases[] = {
      "aero: {model: constant_cd, cd: 1.2, reference: {area_m2: 2.0}}",
      "aero: {model: mach_table, cd_table: pathfinder_cd.csv, reference: {area_m2: 5.526, length_m: 2.65}}",
      "aero: {model: linear, ca0: 1.5, cn_alpha_per_rad: -0.1, cm_alpha_per_rad: -0.2, cmq: -0.5}",
      "aero: {model: sphere_cone, nose_radius_m: 0.6638, half_angle_deg: 70, base_radius_m: 1.325,"
      " bridging: {kind: erf_log}, viscosity: {gas: co2}}",
      "aero: {model: parachute, diameter_m: 12.7, cd: 0.4, inflation_time_s: 1.0}",
      "aero: {model: damping, span_m: 0.1, chord_m: 0.2, clp: -1, cmq: -1, cnr: -1,"
      " reference: {area_m2: 0.02, mrp_m: [0, 0, 0], q_BR: [1, 0, 0, 0]}}",
      "aero: {model: sum, parts: [{model: constant_cd, cd: 1.0}, {model: parachute, cd: 0.4, diameter_m: 10,"
      " deploy_time_s: 0}]}",
  };
  for (const char* text : cases) {
    const config::Document doc = Doc(text);
    const config::Node root = config::RootOf(doc);
    const auto m = ParseAeroModel(root.Child("aero"));
    ASSERT_TRUE(m) << text;
    EXPECT_TRUE(NeedsAtmosphere(*m));
    const AeroOutput o = m->Evaluate(Flow(400.0));
    EXPECT_TRUE(o.f_B.allFinite()) << text;
  }
}

TEST(AeroConfig, BridgedCoefficientTables) {
  const std::string dir = testing::TempDir();
  std::ofstream(dir + "cont.csv") << "mach,alpha_deg,ca,cn,cm\n2,0,1.5,0,0\n2,20,1.4,0.05,-0.02\n"
                                     "20,0,1.7,0,0\n20,20,1.6,0.06,-0.03\n";
  std::ofstream(dir + "fm.csv") << "mach,alpha_deg,ca,cn,cm\n2,0,2.0,0,0\n2,20,1.9,0.1,-0.04\n";
  const config::Document doc = Doc("aero: {model: table, table: " + dir + "cont.csv, free_molecular_table: " + dir +
                                   "fm.csv, cmq: -0.1, bridging: {kind: sine_squared}, reference: {length_m: 2.65}}");
  const auto m = ParseAeroModel(config::RootOf(doc).Child("aero"));
  FlowInput dense = Flow(400.0);  // Mach 2, rho 0.01: continuum
  EXPECT_NEAR(m->Evaluate(dense).ca, 1.5, 1e-12);
  FlowInput thin = Flow(400.0);
  thin.density = 1e-12;
  EXPECT_NEAR(m->Evaluate(thin).ca, 2.0, 1e-12);
}

// The shipped sphere-cone tables (tools/gen_sphere_cone_table.cpp) reproduce
// the panel model on their nodes (a consistency check of the data and the
// table model, not a validation).
TEST(AeroConfig, ShippedSphereConeTablesMatchTheModelOnNodes) {
  const config::Document doc = Doc(
      "aero: {model: table, table: sphere_cone_70deg_continuum.csv,"
      " free_molecular_table: sphere_cone_70deg_free_molecular.csv,"
      " reference: {area_m2: 5.515467, length_m: 2.65}}");
  const auto table = ParseAeroModel(config::RootOf(doc).Child("aero"));
  const SphereCone cone(SphereConeConfig{});
  FlowInput in = Flow(0.0);
  in.speed_of_sound = 200.0;
  in.gamma = 1.29;
  const double alpha = 10.0 * kDegToRad;
  in.v_air_B = 20.0 * 200.0 * Vec3(std::cos(alpha), 0.0, std::sin(alpha));  // Mach 20 at a node
  const AeroOutput t = table->Evaluate(in), c = cone.Evaluate(in);
  EXPECT_NEAR(t.ca, c.ca, 2e-6);
  EXPECT_NEAR(t.cn, c.cn, 2e-6);
  EXPECT_NEAR(t.cm, c.cm, 2e-6);
  EXPECT_NEAR(t.knudsen, c.knudsen, 1e-12 * c.knudsen);
}

TEST(AeroConfig, MachTableFromCsvUsesThePublishedTable) {
  const config::Document doc = Doc("aero: {model: mach_table, cd_table: pathfinder_cd.csv, reference: {area_m2: 5.526}}");
  const auto m = ParseAeroModel(config::RootOf(doc).Child("aero"));
  EXPECT_NEAR(m->Evaluate(Flow(400.0)).cd, 1.551, 1e-12);  // Mach 2
}

std::unique_ptr<AeroModel> ParseText(const std::string& yaml) {
  const config::Document doc = Doc(yaml);
  const config::Node root = config::RootOf(doc);
  auto m = ParseAeroModel(root.Child("aero"));
  root.Finish();
  return m;
}

// Flow at Mach `mach` (a = 200 m/s), total incidence alpha partly in yaw,
// with body rates (the damping terms).
FlowInput FlowAt(double mach, double alpha_deg) {
  const double al = alpha_deg * kDegToRad;
  FlowInput in = Flow(0.0);
  in.v_air_B = mach * 200.0 * Vec3(std::cos(al), 0.3 * std::sin(al), std::sin(al)).normalized();
  in.w_B = Vec3(0.05, -0.02, 0.03);
  in.t = 5.0;
  return in;
}

void ExpectScaled(const AeroModel& scaled, const AeroModel& plain, double scale) {
  for (double mach : {0.6, 2.0, 10.0, 25.0}) {
    for (double alpha_deg : {0.0, 4.0, 11.0, 30.0}) {
      const FlowInput in = FlowAt(mach, alpha_deg);
      const AeroOutput u = plain.Evaluate(in), o = scaled.Evaluate(in);
      const std::string at = std::string(plain.Name()) + " M " + std::to_string(mach) + " alpha " + std::to_string(alpha_deg);
      EXPECT_NEAR((o.f_B - scale * u.f_B).norm(), 0.0, 1e-14 * u.f_B.norm()) << at;
      EXPECT_NEAR((o.m_B - scale * u.m_B).norm(), 0.0, 1e-14 * u.m_B.norm()) << at;
      EXPECT_NEAR(o.cd, scale * u.cd, 1e-14 * std::abs(u.cd)) << at;
      EXPECT_EQ(o.mach, u.mach) << at;
      EXPECT_EQ(o.qbar, u.qbar) << at;
    }
  }
}

// `scale` multiplies every force and moment coefficient of the model it is on.
TEST(AeroConfig, ScaleMultipliesForceAndMomentOfEveryModel) {
  const std::string bodies[] = {
      "model: constant_cd, cd: 1.2, reference: {area_m2: 2.0, mrp_m: [0.5, 0.1, 0]}",
      "model: mach_table, cd_table: pathfinder_cd.csv, reference: {area_m2: 5.526, length_m: 2.65}",
      "model: linear, ca0: 1.5, cn_alpha_per_rad: -0.1, cm_alpha_per_rad: -0.2, cmq: -0.5, cm0: 0.01,"
      " reference: {mrp_m: [-0.19, 0, 0]}",
      "model: table, table: sphere_cone_70deg_continuum.csv, free_molecular_table: sphere_cone_70deg_free_molecular.csv,"
      " cmq: -0.1, reference: {area_m2: 5.515467, length_m: 2.65}",
      "model: sphere_cone, n_meridian: 8, n_azimuth: 8, reference: {mrp_m: [0.8, 0, 0]}",
      "model: parachute, diameter_m: 12.7, cd: 0.4, inflation_time_s: 1.0, deploy_time_s: 0",
      "model: damping, span_m: 0.1, chord_m: 0.2, clp: -1, cmq: -1, cnr: -1, cd: 0.3",
      "model: sum, parts: [{model: constant_cd, cd: 1.0}, {model: linear, ca0: 0, cn_alpha_per_rad: -0.09,"
      " cm_alpha_per_rad: -0.11, cmq: -0.1, reference: {mrp_m: [-0.19, 0, 0]}}]",
  };
  for (const std::string& b : bodies) {
    SCOPED_TRACE(b);
    const auto plain = ParseText("aero: {" + b + "}");
    const auto scaled = ParseText("aero: {scale: 1.3, " + b + "}");
    EXPECT_EQ(scaled->Name(), plain->Name());
    ExpectScaled(*scaled, *plain, 1.3);
    // scale: 1 is the model itself (not wrapped).
    const auto one = ParseText("aero: {scale: 1, " + b + "}");
    EXPECT_EQ(dynamic_cast<const ScaledAero*>(one.get()), nullptr);
    EXPECT_EQ(dynamic_cast<const ScaledAero*>(plain.get()), nullptr);
    ASSERT_NE(dynamic_cast<const ScaledAero*>(scaled.get()), nullptr);
  }
}

// On parts of a sum each part is scaled alone; on the sum too, the product.
TEST(AeroConfig, ScaleOnTheSumAndOnItsParts) {
  const std::string a = "{model: constant_cd, cd: 1.0, reference: {mrp_m: [0.5, 0.2, 0]}}";
  const std::string b = "{model: linear, ca0: 0.2, cn_alpha_per_rad: -0.09, cm_alpha_per_rad: -0.11, cmq: -0.1}";
  const std::string as = "{model: constant_cd, cd: 1.0, scale: 0.5, reference: {mrp_m: [0.5, 0.2, 0]}}";
  const auto pa = ParseText("aero: " + a), pb = ParseText("aero: " + b);
  const auto parts = ParseText("aero: {model: sum, parts: [" + as + ", " + b + "]}");
  const auto both = ParseText("aero: {model: sum, scale: 2, parts: [" + as + ", " + b + "]}");
  for (double mach : {0.6, 2.0, 10.0}) {
    for (double alpha_deg : {0.0, 11.0, 30.0}) {
      const FlowInput in = FlowAt(mach, alpha_deg);
      const AeroOutput oa = pa->Evaluate(in), ob = pb->Evaluate(in);
      const AeroOutput op = parts->Evaluate(in), o2 = both->Evaluate(in);
      EXPECT_NEAR((op.f_B - (0.5 * oa.f_B + ob.f_B)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((op.m_B - (0.5 * oa.m_B + ob.m_B)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((o2.f_B - 2.0 * (0.5 * oa.f_B + ob.f_B)).norm(), 0.0, 1e-12);
      EXPECT_NEAR((o2.m_B - 2.0 * (0.5 * oa.m_B + ob.m_B)).norm(), 0.0, 1e-12);
      EXPECT_NEAR(o2.cd, 2.0 * 0.5 * oa.cd, 1e-15);  // a sum reports its first part's coefficients
    }
  }
}

void ExpectError(const std::string& yaml, const std::string& fragment) {
  const config::Document doc = Doc(yaml);
  try {
    ParseAeroModel(config::RootOf(doc).Child("aero"));
    FAIL() << "no error for " << yaml;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(AeroConfigOffNominal, BadInputNamesTheKey) {
  ExpectError("aero: {model: warp}", "aero.model");
  ExpectError("aero: {model: constant_cd, cd: 1, colour: red}", "colour");
  ExpectError("aero: {model: constant_cd, cd: -1}", "aero.cd");
  ExpectError("aero: {model: mach_table, cd_table: nowhere.csv}", "cd_table");
  ExpectError("aero: {model: sphere_cone, half_angle_deg: 95}", "half_angle_deg");
  ExpectError("aero: {model: sphere_cone, base_radius_m: 0.1}", "base_radius");
  ExpectError("aero: {model: parachute, diameter_m: 10}", "exactly one");
  ExpectError("aero: {model: linear, ca0: 1, reference: {q_BR: [2, 0, 0, 0]}}", "q_BR");
  ExpectError("aero: {model: sum, parts: [{model: constant_cd}]}", "parts[0]");
  for (const char* v : {"0", "-1", ".nan", ".inf", "big", "[1, 2]"}) {
    SCOPED_TRACE(v);
    ExpectError(std::string("aero: {model: constant_cd, cd: 1, scale: ") + v + "}", "inline.yaml:1:");
    ExpectError(std::string("aero: {model: constant_cd, cd: 1, scale: ") + v + "}", "aero.scale");
    ExpectError(std::string("aero: {model: sum, scale: ") + v + ", parts: [{model: constant_cd, cd: 1}]}", "aero.scale");
    ExpectError(std::string("aero: {model: sum, parts: [{model: constant_cd, cd: 1}, {model: constant_cd, cd: 1, scale: ") +
                    v + "}]}",
                "aero.parts[1].scale");
  }
}

TEST(AeroConfigOffNominal, AeroWithoutAtmosphereIsALoadError) {
  const config::Document doc = Doc("bodies: [{name: capsule, aero: {model: constant_cd, cd: 1}}]");
  const config::Node body = config::RootOf(doc).Sequence("bodies")[0];
  const auto m = ParseAeroModel(body.Child("aero"));
  EXPECT_NO_THROW(RequireAtmosphere(*m, true, body));
  try {
    RequireAtmosphere(*m, false, body);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no atmosphere"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bodies[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace edl::aero
