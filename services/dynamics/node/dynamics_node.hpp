// The dynamics service node: hosts one point-mass model per body, maps the
// atmosphere samples of step k to the model's local atmosphere, obeys deploy
// commands, publishes BodyLoads(k) and the complete BodyState(k), and hands
// the kinematics of step k+1 to the orchestrator in its acknowledgement.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "edl/dyn/pointmass.hpp"
#include "edl/node.hpp"
#include "edl/scenario.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/environment.h"
#include "edl_idl/environmentPubSubTypes.h"

namespace edl::dyn {

struct InitialState {
  double radius{0};       // [m] from the planet centre
  double lat{0}, lon{0};  // [rad] areocentric, planet-fixed at t = 0 (N and P coincide then)
  double speed{0};        // [m/s] inertial
  double fpa{0};          // [rad] inertial flight-path angle
  double azimuth{0};      // [rad] inertial azimuth, clockwise from north
};

struct BodyConfig {
  std::uint32_t id{0};
  std::string name;
  double mass{0};
  PointMassConfig model;
  InitialState initial;
};

struct DynamicsConfig {
  PlanetParams planet;
  std::vector<BodyConfig> bodies;
};

// Parses `vehicle` (and reads `planet`). Throws config::ConfigError.
DynamicsConfig ParseDynamicsConfig(const config::Node& root);
// Inertial state from the scenario's entry-interface description.
PointMassState InitialInertialState(const InitialState& s, double mass);
// The BodyState sample of a body: kinematics in N and P, geodetic, path
// angles; the flight-condition fields are NaN (filled in by the caller when
// the atmosphere at this state is known).
msg::BodyState MakeBodyState(const PlanetParams& planet, const BodyConfig& body, const PointMassState& state,
                             std::uint64_t step, SimTimeNs t, const std::string& run_id);
// BodyState(0) of every body, in body id order: what the dynamics node starts
// from, and what the orchestrator puts in Tick(0).
std::vector<msg::BodyState> InitialBodyStates(const DynamicsConfig& config, const std::string& run_id);

class DynamicsNode : public ServiceNode {
 public:
  explicit DynamicsNode(NodeOptions options) : ServiceNode(Service::kDynamics, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;
  void Effort(std::uint32_t& rhs_evals, std::uint32_t& substeps) const override {
    rhs_evals = effort_.rhs_evals;
    substeps = effort_.substeps;
  }

 private:
  struct Body {
    BodyConfig config;
    std::unique_ptr<PointMassDynamics> model;
    PointMassState state;
    std::vector<double> deploy_time;  // [s] per parachute, NaN = stowed
  };

  DynamicsConfig config_;
  std::vector<Body> bodies_;
  PointMassDynamics::Effort effort_{0, 0};
  std::unique_ptr<dds::Writer<msg::BodyState, msg::BodyStatePubSubType>> state_writer_;
  std::unique_ptr<dds::Writer<msg::BodyLoads, msg::BodyLoadsPubSubType>> loads_writer_;
};

}  // namespace edl::dyn
