// The scenario check without DDS: this test links edl_scenario_check (every
// service's configuration library) and nothing of the DDS side, and
// validates the shipped scenarios as `edl validate` does; the ctest
// scenario_check_no_dds checks that the executable does not load Fast DDS.
#include <gtest/gtest.h>

#include <string>

#include "edl/config.hpp"
#include "scenario_check.hpp"

namespace edl::orch {
namespace {

TEST(ScenarioCheck, ShippedScenariosValidateWithoutDds) {
  for (const std::string name : {"pathfinder.yaml", "pathfinder_terrain.yaml"}) {
    config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/" + name);
    const RunParams p = ValidateScenario(doc);
    EXPECT_EQ(p.bodies.size(), 3U) << name;
    EXPECT_EQ(p.altimeters.size(), 1U) << name;
  }
}

TEST(ScenarioCheck, AnErrorNamesFileAndKey) {
  config::Document doc = config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
  try {
    config::ApplyOverrides(doc, {"vehicle.bodies[0].mass_kg=heavy"});
    ValidateScenario(doc);
    FAIL() << "a mass of 'heavy' validated";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace edl::orch
