// Scenario keys of the instrument terrain server, parsed by both services
// that use them (the terrain hosts the server, the instruments read its
// buffers), so both always agree on defaults.
//
//   terrain.server:            (optional; absent = no terrain server)
//     transport: shm           shared memory on this host, or dds (TerrainPatch samples, across hosts)
//     oracle: true             false = no look-ahead (footprint of now only)
//     horizon_s, samples, latency_s, budget_px_per_step, tile_size,
//     backup_size, backup_hold_s, tile_slots, max_tiles_per_footprint,
//     margin_m, margin_fraction, relief_m, max_level
//     nominal: [{body: <name>, file: <csv>}]  nominal trajectories (nominal.hpp)
//     (table with defaults: services/terrain/README.md)
//
//   instruments.altimeters[].  (pointing, read by the Oracle; the instruments'
//                               own parser reads the same keys)
//     boresight_B: [x, y, z]   body axes (follows the attitude q_PB), or
//     boresight_L: [n, e, d]   local NED; default boresight_L [0, 0, 1] (nadir)
//     field_of_regard_deg      default 30
//     footprint_half_angle_deg default 3
//     angular_resolution_mrad  default 1
//     max_range_m              default 20000 (the altimeter's)
#pragma once

#include <optional>
#include <vector>

#include "edl/config.hpp"
#include "edl/terrain/terrain_server.hpp"

namespace edl::terrain {

// The `terrain.server` section, or nothing if absent. The oracle's
// reference_radius and surface_height are left for the caller to fill.
// Throws config::ConfigError.
std::optional<TerrainServerConfig> ParseTerrainServer(const config::Node& root, double dt);

// `terrain.server.nominal` / `use_nominal` into oracle.nominal (the server
// must exist). Only the terrain reads them (ParseTerrainServer claims
// them): the files are read once, by the service whose Oracle uses them.
// Throws config::ConfigError naming the entry, or the file, line and column.
void ParseNominal(const config::Node& root, OracleConfig& oracle);

// The pointing keys of one instrument entry (no Finish: the entry belongs to
// the instruments' parser). Throws config::ConfigError.
InstrumentPointing ParsePointing(const config::Node& entry, const std::string& name, std::uint32_t body_id);

}  // namespace edl::terrain
