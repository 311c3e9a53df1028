#include "edl/terrain/patch_message.hpp"

#include <utility>

namespace edl::terrain {

msg::TerrainPatch PatchMessage(const Patch& patch, SlotRole role, std::uint32_t instrument, std::uint32_t slot,
                               const std::string& run_id, std::uint64_t step, std::uint32_t index) {
  msg::TerrainPatch m;
  m.run_id(run_id);
  m.step(step);
  m.index(index);
  m.slot(slot);
  m.role(static_cast<std::int32_t>(role));
  m.instrument(instrument);
  m.level(patch.key.level);
  m.row0(patch.key.row0);
  m.col0(patch.key.col0);
  m.rows(patch.key.rows);
  m.cols(patch.key.cols);
  m.step_rad(patch.step);
  m.height(patch.height);
  return m;
}

Patch PatchOfMessage(msg::TerrainPatch& m) {
  Patch p;
  p.key = PatchKey{m.level(), m.row0(), m.col0(), m.rows(), m.cols()};
  p.step = m.step_rad();
  p.height = std::move(m.height());
  return p;
}

msg::TerrainServerStatus StatusMessage(const ServerStats& stats, const std::string& run_id, std::uint64_t step,
                                       std::uint32_t patches) {
  msg::TerrainServerStatus s;
  s.run_id(run_id);
  s.step(step);
  s.patches(patches);
  s.patches_generated(stats.patches_generated);
  s.backups_generated(stats.backups_generated);
  s.pixels_generated(stats.pixels_generated);
  s.late_patches(stats.late_patches);
  s.worst_lateness_s(stats.worst_lateness);
  s.mean_generation_ns_per_px(stats.mean_generation_ns_per_px);
  s.mean_transport_ns_per_px(stats.mean_transport_ns_per_px);
  s.dropped_needs(stats.dropped_needs);
  s.latency_steps(stats.latency_steps);
  return s;
}

ServerStats StatsOfMessage(const msg::TerrainServerStatus& m) {
  ServerStats s;
  s.patches_generated = m.patches_generated();
  s.backups_generated = m.backups_generated();
  s.pixels_generated = m.pixels_generated();
  s.late_patches = m.late_patches();
  s.worst_lateness = m.worst_lateness_s();
  s.mean_generation_ns_per_px = m.mean_generation_ns_per_px();
  s.mean_transport_ns_per_px = m.mean_transport_ns_per_px();
  s.dropped_needs = m.dropped_needs();
  s.latency_steps = m.latency_steps();
  return s;
}

}  // namespace edl::terrain
