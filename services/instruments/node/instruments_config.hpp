// The instruments service's configuration: `instruments` (the altimeters,
// their pointing and the terrain server they are served by), without DDS
// (the node, the orchestrator's scenario check and the batch launcher link it).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "edl/config.hpp"
#include "edl/instruments/altimeter.hpp"
#include "edl/scenario.hpp"
#include "edl/terrain/server_config.hpp"

namespace edl::instruments {

struct AltimeterSetup {
  std::uint32_t id{0};
  std::uint32_t body_id{0};
  AltimeterConfig config;
  bool enabled{true};
  // Pointing (used with a terrain server; without one the beam is nadir on
  // the terrain service's height).
  terrain::InstrumentPointing pointing;
  // Off-nominal: from t_s on, the boresight is tilted by tilt_deg about the
  // local east axis (toward north), and the Oracle is not told.
  bool has_jump{false};
  double jump_t{0.0};     // [s]
  double jump_tilt{0.0};  // [rad]
};

struct InstrumentsConfig {
  std::size_t body_count{0};
  std::vector<AltimeterSetup> altimeters;
  double reference_radius{3389.5e3};  // [m] planet
  std::optional<terrain::TerrainServerConfig> server;  // terrain.server, if any
};

// Parses `instruments`. Throws config::ConfigError.
InstrumentsConfig ParseInstrumentsConfig(const config::Node& root);

}  // namespace edl::instruments
