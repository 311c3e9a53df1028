#include "instruments_config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace edl::instruments {

InstrumentsConfig ParseInstrumentsConfig(const config::Node& root) {
  InstrumentsConfig cfg;
  const auto bodies = ListBodies(root);
  cfg.body_count = bodies.size();
  cfg.reference_radius = ParsePlanet(root).reference_radius;
  cfg.server = terrain::ParseTerrainServer(root, ToSeconds(ParseTime(root).dt));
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
    s.pointing = terrain::ParsePointing(a, s.config.name, s.body_id);
    if (const auto j = a.OptionalChild("pointing_jump")) {
      s.has_jump = true;
      s.jump_t = j->Number("t_s", config::kNonNegative);
      s.jump_tilt = j->Number("tilt_deg", {-89.0, 89.0}) * kDegToRad;
      j->Finish();
    }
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

}  // namespace edl::instruments
