// Scenario parsing of the environment (every atmosphere and wind model, the
// load-time errors) and the per-body sample (no DDS involved).
#include <gtest/gtest.h>

#include <string>

#include "edl/config.hpp"
#include "edl/math.hpp"
#include "environment_node.hpp"

namespace edl::env {
namespace {

const std::string kDir = EDL_SCENARIO_DIR;

config::Document Doc(const std::string& yaml) {
  const std::string full = yaml.find("vehicle:") == std::string::npos ? yaml + "\nvehicle: {bodies: [{name: probe}]}" : yaml;
  return config::LoadText(full, kDir + "/inline.yaml");
}

EnvironmentConfig Parse(const std::string& yaml, std::uint64_t seed = 1) {
  const config::Document d = Doc(yaml);
  const config::Node root = config::RootOf(d);
  EnvironmentConfig c = ParseEnvironmentConfig(root, seed);
  root.Claim("vehicle");
  root.Finish();
  return c;
}

std::string ExpectError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << yaml;
  return {};
}

msg::BodyState Body(std::uint32_t id, double lat_deg, double lon_deg, double alt, const Vec3& v_N) {
  msg::BodyState s;
  s.body_id(id);
  std::string name = "b";
  name += std::to_string(id);
  s.body_name(name);
  const Vec3 p = FromSpherical(lat_deg * kDegToRad, lon_deg * kDegToRad, 3389.5e3 + alt);
  for (int i = 0; i < 3; ++i) {
    s.p_NB_N()[i] = p[i];
    s.p_PB_P()[i] = p[i];  // t = 0: P = N
    s.v_NB_N()[i] = v_N[i];
  }
  s.alt(alt);
  s.lat_deg(lat_deg);
  s.lon_deg(lon_deg);
  return s;
}

TEST(EnvironmentConfig, PathfinderScenarioStillParses) {
  const config::Document d = config::LoadFile(kDir + "/pathfinder.yaml");
  const EnvironmentConfig c = ParseEnvironmentConfig(config::RootOf(d), 1);
  EXPECT_EQ(c.model_name, "glenn+exponential");
  EXPECT_EQ(c.wind->Name(), "none");
}

TEST(EnvironmentConfig, EveryAtmosphereModel) {
  for (const char* m : {"exponential", "glenn", "glenn+exponential", "us1976"}) {
    const EnvironmentConfig c = Parse(std::string("atmosphere: {model: ") + m + "}");
    EXPECT_EQ(c.atmosphere->Name(), m);
  }
  const EnvironmentConfig t = Parse(
      "atmosphere: {model: table, solar_time: {ls0_deg: 142, mst0_h: 3},"
      " table: {file: data/mars_climatology.csv, density_factor: 1.1,"
      " perturbation: {sigma_wave: 0.05, n_waves: 4}}}");
  EXPECT_EQ(t.atmosphere->Name(), "table");
  EXPECT_DOUBLE_EQ(t.solar_time.ls0_deg, 142.0);
}

TEST(EnvironmentConfig, EveryWindModelAndTheSum) {
  const std::string atm = "atmosphere: {model: table, table: {file: data/mars_climatology.csv}}\n";
  const std::string winds[] = {
      "wind: {model: none}",
      "wind: {model: sinusoid, sinusoid: {mean_east_mps: 3, diurnal: {east_amplitude_mps: 5, east_phase_h: 15}}}",
      "wind: {model: fourier, fourier: {sigma_mps: 4, fundamental_wavelength_m: 50000, harmonics: 16}}",
      "wind: {model: grid, grid: {file: data/mountain_wind.csv, centre_lat_deg: 19.3, centre_lon_deg: 326.5,"
      " half_east_m: 20000, half_north_m: 20000, alt_min_m: 0, alt_max_m: 8000, taper_width_m: 4000,"
      " taper_alt_m: 1000}}",
      "wind: {model: table, table: {}}",
      "wind: {model: sum, parts: [{model: table, table: {}}, {model: fourier, fourier: {sigma_mps: 2}}]}",
  };
  const char* names[] = {"none", "sinusoid", "fourier", "grid", "table", "table+fourier"};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(Parse(atm + winds[i]).wind->Name(), names[i]);
}

TEST(EnvironmentConfigOffNominal, LoadErrorsNameTheKey) {
  EXPECT_NE(ExpectError("atmosphere: {model: msis}").find("atmosphere.model"), std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: us1976, colour: red}").find("colour"), std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: table, table: {file: data/nowhere.csv}}").find("atmosphere.table.file"),
            std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: table, table: {file: data/pathfinder_cd.csv}}").find("expected header"),
            std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: glenn}\nwind: {model: table, table: {}}").find("wind.table"),
            std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: glenn}\nwind: {model: grid, grid: {file: data/mountain_wind.csv,"
                        " centre_lat_deg: 0, centre_lon_deg: 0, half_east_m: 90000, half_north_m: 1000,"
                        " alt_min_m: 0, alt_max_m: 8000}}")
                .find("does not cover"),
            std::string::npos);
  EXPECT_NE(ExpectError("atmosphere: {model: glenn}\nwind: {model: sum, parts: [{model: fourier, fourier: {harmonics: 0}}]}")
                .find("wind.parts[0].fourier.harmonics"),
            std::string::npos);
}

// atmosphere.density_factor: density times f for every model (and every
// model a switch can select), pressure and temperature as without it.
TEST(EnvironmentConfig, DensityFactorScalesTheDensityOfEveryModel) {
  const std::string table = " table: {file: data/mars_climatology.csv},";
  for (const char* m : {"exponential", "glenn", "glenn+exponential", "us1976", "table"}) {
    SCOPED_TRACE(m);
    const std::string head = std::string("atmosphere: {model: ") + m + "," + table;
    const EnvironmentConfig base = Parse(head + " blend_width_m: 10000}");
    const EnvironmentConfig disp = Parse(head + " density_factor: 1.25}");
    EXPECT_EQ(base.density_factor, 1.0);
    EXPECT_EQ(disp.density_factor, 1.25);
    EXPECT_EQ(disp.atmosphere->Name(), m);
    EXPECT_EQ(disp.atmospheres.size(), base.atmospheres.size());
    for (const auto& [name, model] : disp.atmospheres) {
      for (double alt : {0.0, 6000.0, 25000.0, 36000.0}) {
        const AtmosphereQuery q{alt, 0.39, 5.9, 100.0};
        const AtmosphereState a = base.atmospheres.at(name)->Evaluate(q);
        const AtmosphereState b = model->Evaluate(q);
        EXPECT_EQ(b.density, 1.25 * a.density) << name << " " << alt;
        EXPECT_EQ(b.ddensity_dalt, 1.25 * a.ddensity_dalt) << name << " " << alt;
        EXPECT_EQ(b.pressure, a.pressure) << name << " " << alt;
        EXPECT_EQ(b.temperature, a.temperature) << name << " " << alt;
        EXPECT_EQ(b.speed_of_sound, a.speed_of_sound) << name << " " << alt;
      }
    }
    // Through the per-body sample the environment publishes.
    const msg::BodyState s = Body(1, 10.0, 20.0, 12000.0, Vec3(0, 0, -100.0));
    const msg::AtmosphereSample a = EvaluateSample(base, s, 0.0), b = EvaluateSample(disp, s, 0.0);
    EXPECT_EQ(b.density(), 1.25 * a.density());
    EXPECT_EQ(b.pressure(), a.pressure());
    EXPECT_EQ(b.temperature(), a.temperature());
    EXPECT_EQ(b.mach(), a.mach());
    EXPECT_DOUBLE_EQ(b.qbar(), 1.25 * a.qbar());
  }
  // Composes with the table's own Mars-GRAM factor: a product on density.
  const EnvironmentConfig t1 = Parse("atmosphere: {model: table, table: {file: data/mars_climatology.csv}}");
  const EnvironmentConfig t2 = Parse(
      "atmosphere: {model: table, density_factor: 1.5, table: {file: data/mars_climatology.csv, density_factor: 1.2}}");
  for (double alt : {1000.0, 30000.0, 80000.0}) {
    const AtmosphereQuery q{alt, 0.3, 1.0, 0.0};
    const double rho = t1.atmosphere->Evaluate(q).density;
    EXPECT_NEAR(t2.atmosphere->Evaluate(q).density, 1.8 * rho, 1e-14 * rho) << alt;
  }
}

TEST(EnvironmentConfigOffNominal, BadDensityFactorNamesTheKey) {
  for (const char* v : {"0", "-0.5", ".nan", ".inf", "heavy", "[1]"}) {
    const std::string e = ExpectError(std::string("atmosphere: {model: us1976, density_factor: ") + v + "}");
    EXPECT_NE(e.find("inline.yaml:1:"), std::string::npos) << e;
    EXPECT_NE(e.find("atmosphere.density_factor"), std::string::npos) << e;
  }
}

TEST(EnvironmentConfigOffNominal, AerodynamicsWithoutAtmosphereIsALoadError) {
  const std::string e = ExpectError("vehicle: {bodies: [{name: capsule, cd_table: data/pathfinder_cd.csv}]}");
  EXPECT_NE(e.find("capsule"), std::string::npos) << e;
  EXPECT_NE(e.find("no 'atmosphere'"), std::string::npos) << e;
  // No aerodynamics, no atmosphere: fine (vacuum), and a missing wind is fine.
  const EnvironmentConfig c = Parse("vehicle: {bodies: [{name: probe}]}");
  EXPECT_EQ(c.atmosphere, nullptr);
  EXPECT_EQ(c.wind->Name(), "none");
}

TEST(EnvironmentSample, EveryBodyAndTheInertialWind) {
  const EnvironmentConfig c = Parse(
      "planet: {preset: mars}\natmosphere: {model: us1976}\n"
      "wind: {model: sinusoid, sinusoid: {mean_east_mps: 10}}");
  const double w = c.planet.rotation_rate;
  for (std::uint32_t id : {1u, 2u, 7u}) {  // any ids, e.g. after a separation
    const msg::BodyState s = Body(id, 0.0, 0.0, 1000.0 * id, Vec3(0, 0, -100.0));
    const msg::AtmosphereSample a = EvaluateSample(c, s, 0.0);
    EXPECT_EQ(a.body_id(), id);
    EXPECT_EQ(a.alt(), 1000.0 * id);
    // At lat 0, lon 0 east is +y of P (= N at t = 0); co-rotation w r along +y.
    const double r = 3389.5e3 + 1000.0 * id;
    EXPECT_NEAR(a.wind_N()[1], 10.0, 1e-9);
    EXPECT_NEAR(a.wind_inertial_N()[1], w * r + 10.0, 1e-9);
    EXPECT_NEAR(a.v_air_N()[1], -(w * r + 10.0), 1e-9);
    EXPECT_NEAR(a.v_air_N()[2], -100.0, 1e-9);
    EXPECT_EQ(a.model(), "us1976");
    EXPECT_EQ(a.wind_model(), "sinusoid");
    EXPECT_GT(a.density(), 0.0);
  }
}

}  // namespace
}  // namespace edl::env
