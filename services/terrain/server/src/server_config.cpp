#include "edl/terrain/server_config.hpp"

#include <cmath>

#include "edl/scenario.hpp"
#include "edl/time.hpp"

namespace edl::terrain {

std::optional<TerrainServerConfig> ParseTerrainServer(const config::Node& root, double dt) {
  const auto terrain = root.OptionalChild("terrain");
  if (!terrain) return std::nullopt;
  const auto s = terrain->OptionalChild("server");
  if (!s) return std::nullopt;
  TerrainServerConfig c;
  c.transport = s->OneOf("transport", {"shm", "dds"}, "shm");
  c.use_oracle = s->Bool("oracle", true);
  OracleConfig& o = c.oracle;
  o.horizon = s->Number("horizon_s", o.horizon, {0.0, 600.0});
  o.samples = static_cast<int>(s->Integer("samples", o.samples, 1, 1000));
  o.latency = s->Number("latency_s", o.latency, {0.0, 60.0});
  o.tile_size = static_cast<std::int32_t>(s->Integer("tile_size", o.tile_size, 2, 1024));
  o.backup_size = static_cast<std::int32_t>(s->Integer("backup_size", o.backup_size, 2, 2048));
  o.margin = s->Number("margin_m", o.margin, config::kNonNegative);
  o.margin_fraction = s->Number("margin_fraction", o.margin_fraction, config::kNonNegative);
  o.backup_hold = s->Number("backup_hold_s", o.backup_hold, {0.0, 600.0});
  o.relief = s->Number("relief_m", o.relief, config::kNonNegative);
  o.max_tiles_per_footprint = static_cast<int>(s->Integer("max_tiles_per_footprint", o.max_tiles_per_footprint, 1, 100000));
  o.pyramid.max_level = static_cast<int>(s->Integer("max_level", o.pyramid.max_level, 0, 24));
  SchedulerConfig& q = c.scheduler;
  q.tile_slots = static_cast<std::uint32_t>(s->Integer("tile_slots", q.tile_slots, 1, 4000));
  q.budget_px_per_step = static_cast<std::uint64_t>(s->Integer("budget_px_per_step", static_cast<std::int64_t>(q.budget_px_per_step), 1, std::int64_t{1} << 40));
  // The latency in whole steps of the scenario's major step (the terrain
  // server recomputes it with the step in force at each step).
  q.latency_steps = StepsCovering(o.latency, FromSeconds(dt));
  // Read by the terrain alone (ParseNominal): only its Oracle uses them.
  s->Claim("nominal");
  s->Claim("use_nominal");
  s->Finish();
  if (const auto run = root.OptionalChild("run")) c.paced_rate = run->Number("rate", 0.0, config::kNonNegative);
  return c;
}

void ParseNominal(const config::Node& root, OracleConfig& oracle) {
  const config::Node s = root.Child("terrain").Child("server");
  if (!s.Bool("use_nominal", true)) {
    s.Claim("nominal");
    return;
  }
  const auto bodies = ListBodies(root);
  const double rotation_rate = ParsePlanet(root).rotation_rate;
  for (const config::Node& n : s.OptionalSequence("nominal")) {
    const std::string body = n.String("body");
    std::uint32_t id = 0;
    for (const auto& b : bodies) id = b.name == body ? b.id : id;
    if (id == 0) n.FailKey("body", "no body named '" + body + "' in vehicle.bodies");
    if (oracle.nominal.count(id) > 0) n.FailKey("body", "a second nominal trajectory for body '" + body + "'");
    const std::string file = n.File("file");
    try {
      oracle.nominal[id] = std::make_shared<const NominalTrajectory>(ReadNominalTrajectory(file, rotation_rate));
    } catch (const std::runtime_error& e) {
      n.FailKey("file", e.what());
    }
    n.Finish();
  }
}

InstrumentPointing ParsePointing(const config::Node& a, const std::string& name, std::uint32_t body_id) {
  InstrumentPointing p;
  p.name = name;
  p.body_id = body_id;
  if (a.Has("boresight_L")) {
    const auto v = a.Numbers("boresight_L");
    if (v.size() != 3) a.FailKey("boresight_L", "expected 3 numbers [north, east, down]");
    p.boresight_L = Vec3(v[0], v[1], v[2]);
    if (!(p.boresight_L.norm() > 0.0)) a.FailKey("boresight_L", "must not be the zero vector");
    p.boresight_L.normalize();
  }
  if (a.Has("boresight_B")) {
    if (a.Has("boresight_L")) a.FailKey("boresight_B", "give at most one of boresight_L or boresight_B");
    const auto v = a.Numbers("boresight_B");
    if (v.size() != 3) a.FailKey("boresight_B", "expected 3 numbers [x, y, z] in the body axes");
    p.boresight_B = Vec3(v[0], v[1], v[2]);
    if (!(p.boresight_B.norm() > 0.0)) a.FailKey("boresight_B", "must not be the zero vector");
    p.boresight_B.normalize();
    p.body_frame = true;
  }
  p.field_of_regard = a.Number("field_of_regard_deg", 30.0, {0.0, 89.0}) * kDegToRad;
  p.footprint_half_angle = a.Number("footprint_half_angle_deg", 3.0, {0.0, 89.0}) * kDegToRad;
  p.angular_resolution = a.Number("angular_resolution_mrad", 1.0, config::kPositive) * 1e-3;
  p.max_range = a.Number("max_range_m", 20000.0, config::kPositive);
  return p;
}

}  // namespace edl::terrain
