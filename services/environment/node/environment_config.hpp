// The environment service's configuration: `atmosphere` and `wind` parsed
// into models, without DDS (the node, the orchestrator's scenario check and
// the batch launcher link it).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "edl/config.hpp"
#include "edl/env/atmosphere.hpp"
#include "edl/env/solar_time.hpp"
#include "edl/env/wind.hpp"
#include "edl/env/wind_models.hpp"
#include "edl/scenario.hpp"

namespace edl::env {

struct EnvironmentConfig {
  PlanetParams planet;
  std::string model_name;                             // "none" without an atmosphere section
  std::shared_ptr<const AtmosphereModel> atmosphere;  // null: vacuum (no body needs air)
  // Every model the section can build, by name, so a state machine can switch
  // to another at a step boundary (CMD_SWITCH_MODEL, target "atmosphere").
  std::map<std::string, std::shared_ptr<const AtmosphereModel>> atmospheres;
  // `atmosphere.density_factor`: multiplies the density of every model above
  // (DensityScaledAtmosphere; pressure and temperature kept). With the
  // table model it multiplies on top of `atmosphere.table.density_factor`.
  double density_factor{1.0};
  std::shared_ptr<const WindModel> wind;              // never null (NoWind)
  // The planet-fixed regions of the local (gridded) wind fields, reported at
  // start-up (log and <out>/wind_regions.csv) so terrain can be matched to them.
  std::vector<WindRegion> wind_regions;
  MarsSolarTimeConfig solar_time;
};

// Parses `atmosphere` and `wind`. `seed` is the run seed; models that draw
// random numbers get DeriveSeed(seed, "<their key path>"). A scenario with
// no `atmosphere` section but a body with aerodynamics (`aero`, `cd_table`
// or `parachutes`) is an error. Throws config::ConfigError.
EnvironmentConfig ParseEnvironmentConfig(const config::Node& root, std::uint64_t seed = 1);

}  // namespace edl::env
