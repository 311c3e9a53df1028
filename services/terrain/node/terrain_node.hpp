// The terrain service node: answers the terrain height below every body at
// each step from the scenario's surface (sphere, tangent plane or DEM over a
// sphere fallback).
#pragma once

#include <memory>

#include "edl/node.hpp"
#include "edl/scenario.hpp"
#include "edl/terrain/terrain_stack.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace edl::terrain {

struct TerrainServiceConfig {
  PlanetParams planet;
  std::shared_ptr<TerrainStack> stack;
  std::size_t body_count{0};
};

// Parses `terrain`. Throws config::ConfigError.
TerrainServiceConfig ParseTerrainConfig(const config::Node& root);

class TerrainNode : public ServiceNode {
 public:
  explicit TerrainNode(NodeOptions options) : ServiceNode(Service::kTerrain, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;

 private:
  TerrainServiceConfig config_;
  std::unique_ptr<dds::Writer<msg::TerrainHeight, msg::TerrainHeightPubSubType>> writer_;
};

}  // namespace edl::terrain
