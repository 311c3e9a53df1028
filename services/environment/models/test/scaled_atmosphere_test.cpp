// DensityScaledAtmosphere: the density dispersion of every atmosphere model.
// Expected values: the wrapped model's own output, density and its gradient
// times the factor, every other field identical (a density dispersion keeps
// the model's pressure and temperature).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/env/blended_atmosphere.hpp"
#include "edl/env/climatology.hpp"
#include "edl/env/exponential_atmosphere.hpp"
#include "edl/env/glenn_mars_atmosphere.hpp"
#include "edl/env/scaled_atmosphere.hpp"
#include "edl/env/us1976_atmosphere.hpp"

namespace edl::env {
namespace {

struct Case {
  std::shared_ptr<const AtmosphereModel> model;
  std::vector<double> alts;  // [m] inside the model's domain
};

std::vector<Case> EveryModel() {
  TableAtmosphereConfig t;
  t.table = ClimatologyTable::FromCsvFile(std::string(EDL_SCENARIO_DATA_DIR) + "/mars_climatology.csv");
  t.time.ls0_deg = 142.0;
  return {
      {std::make_shared<ExponentialAtmosphere>(), {0.0, 8000.0, 40000.0, 90000.0, 130000.0}},
      {std::make_shared<GlennMarsAtmosphere>(), {0.0, 5000.0, 7000.0, 15000.0, 39000.0}},
      {MakeGlennExponentialAtmosphere(), {0.0, 20000.0, 32000.0, 35000.0, 60000.0}},  // below, in, above the blend
      {std::make_shared<US1976Atmosphere>(), {0.0, 11000.0, 32000.0, 70000.0, 100000.0}},
      {std::make_shared<TableAtmosphere>(t), {1000.0, 15000.0, 23000.0, 55000.0, 95000.0}},
  };
}

TEST(DensityScaledAtmosphere, DensityTimesFactorEverythingElseTheModels) {
  for (const Case& c : EveryModel()) {
    for (double f : {0.85, 1.15, 3.0}) {
      const DensityScaledAtmosphere s(c.model, f);
      EXPECT_EQ(s.Name(), c.model->Name());
      EXPECT_EQ(s.factor(), f);
      for (double alt : c.alts) {
        SCOPED_TRACE(std::string(c.model->Name()) + " f " + std::to_string(f) + " h " + std::to_string(alt));
        const AtmosphereQuery q{alt, 0.39, 5.9, 100.0};
        const AtmosphereState a = c.model->Evaluate(q);
        const AtmosphereState b = s.Evaluate(q);
        ASSERT_GT(a.density, 0.0);
        EXPECT_EQ(b.density, f * a.density);
        EXPECT_NEAR(b.density / a.density, f, 1e-15 * f);
        EXPECT_EQ(b.ddensity_dalt, f * a.ddensity_dalt);
        // The local scale height is the model's.
        const double inv_h = a.ddensity_dalt / a.density;
        EXPECT_NEAR(b.ddensity_dalt / b.density, inv_h, 1e-15 * std::abs(inv_h));
        EXPECT_EQ(b.pressure, a.pressure);
        EXPECT_EQ(b.temperature, a.temperature);
        EXPECT_EQ(b.speed_of_sound, a.speed_of_sound);
        EXPECT_EQ(b.dspeed_of_sound_dalt, a.dspeed_of_sound_dalt);
        EXPECT_EQ(b.gamma, a.gamma);
        EXPECT_EQ(b.gas_constant, a.gas_constant);
      }
    }
  }
}

TEST(DensityScaledAtmosphere, FactorOneIsTheModelBitForBit) {
  for (const Case& c : EveryModel()) {
    const DensityScaledAtmosphere s(c.model, 1.0);
    for (double alt : c.alts) {
      const AtmosphereQuery q{alt, 0.39, 5.9, 100.0};
      EXPECT_EQ(s.Evaluate(q).density, c.model->Evaluate(q).density);
      EXPECT_EQ(s.Evaluate(q).ddensity_dalt, c.model->Evaluate(q).ddensity_dalt);
    }
  }
}

TEST(DensityScaledAtmosphere, ComposesWithTheTablesDensityFactor) {
  TableAtmosphereConfig t;
  t.table = ClimatologyTable::FromCsvFile(std::string(EDL_SCENARIO_DATA_DIR) + "/mars_climatology.csv");
  const auto plain = std::make_shared<TableAtmosphere>(t);
  t.density_factor = 1.2;
  const auto table12 = std::make_shared<TableAtmosphere>(t);
  const DensityScaledAtmosphere both(table12, 1.5);
  for (double alt : {2000.0, 30000.0, 80000.0}) {
    const AtmosphereQuery q{alt, 0.3, 1.0, 0.0};
    EXPECT_NEAR(both.Evaluate(q).density, 1.8 * plain->Evaluate(q).density, 1e-14 * plain->Evaluate(q).density);
    // The table's own factor scales pressure (Mars-GRAM); the wrapper does not.
    EXPECT_EQ(both.Evaluate(q).pressure, table12->Evaluate(q).pressure);
    EXPECT_EQ(both.Evaluate(q).temperature, plain->Evaluate(q).temperature);
  }
}

TEST(DensityScaledAtmosphereOffNominal, RejectsNullAndBadFactors) {
  const auto m = std::make_shared<ExponentialAtmosphere>();
  for (double f : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      DensityScaledAtmosphere s(m, f);
      ADD_FAILURE() << "accepted factor " << f;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("density_factor"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(DensityScaledAtmosphere(nullptr, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace edl::env
