// The environment service node: evaluates the atmosphere (and wind) at every
// body's state of step k (carried by the tick) and publishes AtmosphereSample(k) with the altitude
// gradients the dynamics needs across its sub-steps.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "edl/node.hpp"
#include "environment_config.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/environment.h"
#include "edl_idl/environmentPubSubTypes.h"

namespace edl::env {

// One body's sample (pure; the node's Step calls it per body). The seam for
// geodetic altitude: `alt` is what the caller passes (today the spherical
// altitude carried in BodyState, as for every other service).
msg::AtmosphereSample EvaluateSample(const EnvironmentConfig& cfg, const msg::BodyState& s, double t);

class EnvironmentNode : public ServiceNode {
 public:
  explicit EnvironmentNode(NodeOptions options) : ServiceNode(Service::kEnvironment, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;

 private:
  EnvironmentConfig config_;
  std::unique_ptr<dds::Writer<msg::AtmosphereSample, msg::AtmosphereSamplePubSubType>> writer_;
};

}  // namespace edl::env
