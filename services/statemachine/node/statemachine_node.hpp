// The state-machine service node: evaluates the scenario's machines at every
// step boundary on the telemetry of that step and turns their actions into
// commands (effective next step) and timeline events.
//
// Telemetry a guard can name (for the first body without prefix, for every
// body also as BODY.NAME): alt_m, agl_m, v_rel_mps, fpa_deg, lat_deg, lon_deg,
// mach, qbar_pa, density_kgpm3 (all of step k), accel_g (of step k-1, as an
// IMU reaches flight software one cycle late; 0 at step 0); for every
// altimeter INSTR.range_m and INSTR.valid (of step k-1).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "edl/node.hpp"
#include "edl/scenario.hpp"
#include "edl/sm/engine.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/environment.h"
#include "edl_idl/environmentPubSubTypes.h"
#include "edl_idl/instruments.h"
#include "edl_idl/instrumentsPubSubTypes.h"
#include "edl_idl/statemachine.h"
#include "edl_idl/statemachinePubSubTypes.h"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace edl::sm {

struct StatemachineConfig {
  std::vector<BodyInfo> bodies;
  std::vector<std::string> altimeters;
  std::vector<MachineConfig> machines;
  std::vector<std::string> telemetry_names;
};

// Parses `statemachine` and builds a trial engine, so a bad guard is a load
// error naming the machine, state, transition and column.
StatemachineConfig ParseStatemachineConfig(const config::Node& root);

class StatemachineNode : public ServiceNode {
 public:
  explicit StatemachineNode(NodeOptions options) : ServiceNode(Service::kStatemachine, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;

 private:
  StatemachineConfig config_;
  std::unique_ptr<Engine> engine_;
  std::vector<double> telemetry_;
  std::unique_ptr<dds::StepInbox<msg::BodyState, msg::BodyStatePubSubType>> states_;
  std::unique_ptr<dds::StepInbox<msg::AtmosphereSample, msg::AtmosphereSamplePubSubType>> atmosphere_;
  std::unique_ptr<dds::StepInbox<msg::TerrainHeight, msg::TerrainHeightPubSubType>> terrain_;
  std::unique_ptr<dds::StepInbox<msg::BodyLoads, msg::BodyLoadsPubSubType>> loads_;
  std::unique_ptr<dds::StepInbox<msg::AltimeterMeasurement, msg::AltimeterMeasurementPubSubType>> altimeter_;
  std::unique_ptr<dds::Writer<msg::MachineStatus, msg::MachineStatusPubSubType>> status_writer_;
};

}  // namespace edl::sm
