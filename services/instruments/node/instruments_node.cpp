#include "instruments_node.hpp"

#include <set>

namespace edl::instruments {

InstrumentsConfig ParseInstrumentsConfig(const config::Node& root) {
  InstrumentsConfig cfg;
  const auto bodies = ListBodies(root);
  cfg.body_count = bodies.size();
  const auto node = root.OptionalChild("instruments");
  if (!node) return cfg;
  std::uint32_t id = 1;
  std::set<std::string> names;
  for (const config::Node& a : node->OptionalSequence("altimeters")) {
    AltimeterSetup s;
    s.id = id++;
    s.config.name = a.String("name");
    if (!names.insert(s.config.name).second) a.FailKey("name", "duplicate instrument name '" + s.config.name + "'");
    const std::string body = a.String("body", bodies.front().name);
    bool found = false;
    for (const auto& b : bodies) {
      if (b.name == body) {
        s.body_id = b.id;
        found = true;
      }
    }
    if (!found) a.FailKey("body", "no body named '" + body + "' in vehicle.bodies");
    s.config.noise_sigma = a.Number("noise_sigma_m", s.config.noise_sigma, config::kNonNegative);
    s.config.noise_fraction = a.Number("noise_fraction", s.config.noise_fraction, config::kNonNegative);
    s.config.bias = a.Number("bias_m", s.config.bias);
    s.config.min_range = a.Number("min_range_m", s.config.min_range, config::kNonNegative);
    s.config.max_range = a.Number("max_range_m", s.config.max_range, config::kPositive);
    s.enabled = a.Bool("enabled", true);
    try {
      Validate(s.config);
    } catch (const std::invalid_argument& e) {
      a.Fail(e.what());
    }
    a.Finish();
    cfg.altimeters.push_back(s);
  }
  node->Finish();
  return cfg;
}

void InstrumentsNode::Configure(const config::Node& scenario, std::uint64_t seed) {
  config_ = ParseInstrumentsConfig(scenario);
  for (const auto& s : config_.altimeters) {
    units_.push_back({s, Altimeter(s.config), Rng(DeriveSeed(seed, "instruments/altimeter/" + s.config.name))});
  }
  writer_ = MakeWriter<msg::AltimeterMeasurement, msg::AltimeterMeasurementPubSubType>(
      topics::kAltimeter, qos::kStepWriter, SubscriberCount(topics::kAltimeter));
  log().info("{} altimeter(s)", units_.size());
}

bool InstrumentsNode::Step(std::uint64_t k, SimTimeNs t, SimTimeNs /*dt*/) {
  for (const msg::Command& c : Commands()) {
    bool found = false;
    for (auto& u : units_) {
      if (u.setup.config.name != c.target_name()) continue;
      found = true;
      if (c.kind() == msg::CMD_ENABLE) u.setup.enabled = true;
      else if (c.kind() == msg::CMD_DISABLE) u.setup.enabled = false;
      else throw std::runtime_error("instruments cannot execute command kind " + std::to_string(static_cast<int>(c.kind())));
      PublishEvent(k, t, c.kind() == msg::CMD_ENABLE ? "instrument_enabled" : "instrument_disabled", c.target_name());
    }
    if (!found) throw std::runtime_error("command for unknown instrument '" + c.target_name() + "'");
  }
  // The terrain heights of step k come with the terrain's acknowledgement.
  const auto& heights = UpstreamAck().terrain();
  if (heights.size() != config_.body_count) throw std::runtime_error("the terrain acknowledged the wrong number of heights");
  for (auto& u : units_) {
    const msg::TerrainHeight* h = nullptr;
    for (const auto& s : heights) {
      if (s.body_id() == u.setup.body_id) h = &s;
    }
    if (h == nullptr) throw std::runtime_error("no terrain height for the body of " + u.setup.config.name);
    // Beam along the local vertical (nadir): the true range is the height
    // above the terrain. Pointing with attitude comes with the 6-DOF bodies.
    const double true_range = h->valid() ? h->height_above_terrain() : -1.0;
    AltimeterReading r = u.model.Measure(true_range, u.rng);
    msg::AltimeterMeasurement m;
    m.run_id(run_id());
    m.step(k);
    m.t_ns(t);
    m.instrument_id(u.setup.id);
    m.instrument_name(u.setup.config.name);
    m.body_id(u.setup.body_id);
    m.enabled(u.setup.enabled);
    m.valid(u.setup.enabled && r.valid);
    m.range(m.valid() ? r.range : 0.0);
    m.true_range(true_range);
    m.sigma(r.sigma);
    writer_->Write(m);
    Ack().altimeters().push_back(m);
  }
  return false;
}

}  // namespace edl::instruments
