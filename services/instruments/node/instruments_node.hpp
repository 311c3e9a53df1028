// The instruments service node: radar altimeters looking along the local
// vertical at the terrain the terrain service reports, with seeded noise.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "edl/instruments/altimeter.hpp"
#include "edl/node.hpp"
#include "edl/rng.hpp"
#include "edl/scenario.hpp"
#include "edl_idl/instruments.h"
#include "edl_idl/instrumentsPubSubTypes.h"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace edl::instruments {

struct AltimeterSetup {
  std::uint32_t id{0};
  std::uint32_t body_id{0};
  AltimeterConfig config;
  bool enabled{true};
};

struct InstrumentsConfig {
  std::size_t body_count{0};
  std::vector<AltimeterSetup> altimeters;
};

// Parses `instruments`. Throws config::ConfigError.
InstrumentsConfig ParseInstrumentsConfig(const config::Node& root);

class InstrumentsNode : public ServiceNode {
 public:
  explicit InstrumentsNode(NodeOptions options) : ServiceNode(Service::kInstruments, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;

 private:
  struct Unit {
    AltimeterSetup setup;
    Altimeter model;
    Rng rng;
  };
  InstrumentsConfig config_;
  std::vector<Unit> units_;
  std::unique_ptr<dds::Writer<msg::AltimeterMeasurement, msg::AltimeterMeasurementPubSubType>> writer_;
};

}  // namespace edl::instruments
