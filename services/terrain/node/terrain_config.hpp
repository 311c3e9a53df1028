// The terrain service's configuration: `terrain` (its surface, the terrain
// server and the pointing of the instruments it serves), without DDS (the
// node, the orchestrator's scenario check and the batch launcher link it).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "edl/config.hpp"
#include "edl/scenario.hpp"
#include "edl/terrain/server_config.hpp"
#include "edl/terrain/terrain_stack.hpp"

namespace edl::terrain {

struct TerrainServiceConfig {
  PlanetParams planet;
  std::shared_ptr<TerrainStack> stack;
  std::size_t body_count{0};
  double nominal_height{0.0};  // [m] height of the surface the model describes (sphere, plane, DEM fallback, crater plains)
  // The instrument terrain server (terrain.server), with the pointing of
  // every instrument it serves (instruments.altimeters, in order).
  std::optional<TerrainServerConfig> server;
  std::vector<InstrumentPointing> pointings;
  // terrain.model synthetic: the CompositeTerrain (null for other models).
  std::shared_ptr<const PatchGenerator> generator;
};

// Parses `terrain`; run_seed seeds the synthetic terrain. Throws
// config::ConfigError.
TerrainServiceConfig ParseTerrainConfig(const config::Node& root, std::uint64_t run_seed = 0);

}  // namespace edl::terrain
