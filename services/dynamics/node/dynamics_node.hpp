// The dynamics service node: hosts the vehicle (rigid bodies, rigidly
// attached in composites, separating on command; edl_rigidbody), the
// aerodynamics and parachute models of each body (edl_aero), and maps topics
// to model inputs and outputs:
//  - in: the atmosphere samples of step k (value and altitude gradient at each
//    body, from the environment's acknowledgement) and the commands effective
//    at step k (deploy, separate, throttle, switch_model);
//  - out: BodyLoads(k) and the complete BodyState(k) of every body, and the
//    kinematics of step k+1 in its acknowledgement (for Tick(k+1)).
// Scenario keys: services/dynamics/README.md.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edl/node.hpp"
#include "edl/scenario.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/environment.h"
#include "edl_idl/environmentPubSubTypes.h"
#include "flight_dynamics.hpp"

namespace edl::dyn {

// The configuration types, ParseDynamicsConfig, BuildVehicle, MethodByName
// and the DDS-free per-step physics (FlightDynamics): flight_dynamics.hpp.

// The fields of an atmosphere sample the dynamics reads.
AtmosphereInput AtmosphereInputOf(const msg::AtmosphereSample& a);
// The dynamics' part of a command; throws std::runtime_error for a kind the
// dynamics does not execute.
DynamicsCommand DynamicsCommandOf(const msg::Command& c);

// BodyState(0) of every body, in body id order: what the dynamics node starts
// from, and what the orchestrator puts in Tick(0).
std::vector<msg::BodyState> InitialBodyStates(const DynamicsConfig& config, const std::string& run_id);

// The BodyState sample of one body of a vehicle at time t (kinematics; the
// flight-condition fields NaN).
msg::BodyState MakeBodyState(const PlanetParams& planet, const Vehicle& vehicle, const BodyConfig& body,
                             std::uint64_t step, SimTimeNs t, const std::string& run_id);

class DynamicsNode : public ServiceNode {
 public:
  explicit DynamicsNode(NodeOptions options) : ServiceNode(Service::kDynamics, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;
  void Effort(std::uint32_t& rhs_evals, std::uint32_t& substeps, std::uint32_t& rejected) const override {
    rhs_evals = static_cast<std::uint32_t>(effort_.rhs_evals);
    substeps = static_cast<std::uint32_t>(effort_.internal_steps);
    rejected = static_cast<std::uint32_t>(effort_.rejected_steps);
  }

 private:
  void ExecuteCommand(const msg::Command& c, std::uint64_t k, SimTimeNs t);

  std::unique_ptr<FlightDynamics> flight_;
  dyn::Effort effort_{};
  std::unique_ptr<dds::Writer<msg::BodyState, msg::BodyStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Writer<msg::BodyLoads, msg::BodyLoadsPubSubType>> loads_writer_;
};

}  // namespace edl::dyn
