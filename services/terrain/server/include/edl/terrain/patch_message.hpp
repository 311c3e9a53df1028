// The messages of the DDS patch transport (terrain.server.transport: dds),
// in one place for the terrain that writes them and the instruments that
// read them: a TerrainPatch carries one patch and its slot, a
// TerrainServerStatus (in the terrain's acknowledgement) the number of
// patches of the step and the server's statistics (docs/topics.md).
#pragma once

#include <cstdint>
#include <string>

#include "edl/terrain/patch.hpp"
#include "edl/terrain/patch_buffer.hpp"
#include "edl_idl/terrain.h"

namespace edl::terrain {

msg::TerrainPatch PatchMessage(const Patch& patch, SlotRole role, std::uint32_t instrument, std::uint32_t slot,
                               const std::string& run_id, std::uint64_t step, std::uint32_t index);
// The patch of a message; the heights are moved out of m.
Patch PatchOfMessage(msg::TerrainPatch& m);

msg::TerrainServerStatus StatusMessage(const ServerStats& stats, const std::string& run_id, std::uint64_t step,
                                       std::uint32_t patches);
ServerStats StatsOfMessage(const msg::TerrainServerStatus& m);

}  // namespace edl::terrain
