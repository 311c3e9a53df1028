// The terrain service node: answers the terrain height below every body at
// each step from the scenario's surface (sphere, tangent plane, DEM over a
// sphere fallback, or synthetic cratered and rocky terrain).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "edl/node.hpp"
#include "edl/terrain/terrain_server.hpp"
#include "terrain_config.hpp"
#include "edl_idl/body.h"
#include "edl_idl/bodyPubSubTypes.h"
#include "edl_idl/terrain.h"
#include "edl_idl/terrainPubSubTypes.h"

namespace edl::terrain {

// The DDS transport of the terrain server's patches (terrain.server.transport:
// dds), the one that crosses hosts: each upload is published at once as one
// TerrainPatch sample (so the server's measured transport time is the
// publication's), numbered within its step; the statistics are kept for the
// step's acknowledgement (TerrainServerStatus).
class DdsPatchSink : public PatchSink {
 public:
  using PatchWriter = dds::Writer<msg::TerrainPatch, msg::TerrainPatchPubSubType>;
  DdsPatchSink(PatchWriter& writer, std::string run_id) : writer_(writer), run_id_(std::move(run_id)) {}
  // Throws std::runtime_error if a step uploads more patches than the
  // writer's history holds (edl_patch_writer: qos::kPatchDepth).
  void Write(std::uint32_t slot, const Patch& patch, SlotRole role, std::uint32_t instrument,
             std::uint64_t uploaded_step) override;
  void WriteStats(const ServerStats& stats) override { stats_ = stats; }
  // The status of step k: patches published for k, and the statistics.
  msg::TerrainServerStatus Status(std::uint64_t k) const;

 private:
  PatchWriter& writer_;
  std::string run_id_;
  std::uint64_t step_{0};
  std::uint32_t count_{0};  // patches published for step_
  ServerStats stats_;
};

class TerrainNode : public ServiceNode {
 public:
  explicit TerrainNode(NodeOptions options) : ServiceNode(Service::kTerrain, std::move(options)) {}

 protected:
  void Configure(const config::Node& scenario, std::uint64_t seed) override;
  bool Step(std::uint64_t k, SimTimeNs t, SimTimeNs dt) override;

 private:
  TerrainServiceConfig config_;
  // Describe() of each source of the stack, made once (it formats text: per
  // body per step it was 5 % of an in-process case).
  std::vector<std::string> source_names_;
  std::unique_ptr<dds::Writer<msg::TerrainHeight, msg::TerrainHeightPubSubType>> writer_;
  std::unique_ptr<TerrainServer> server_;
  std::unique_ptr<DdsPatchSink::PatchWriter> patch_writer_;  // transport dds
  DdsPatchSink* dds_sink_{nullptr};                          // owned by server_
  std::uint64_t logged_late_{0};

  void OnStop() override;  // logs the server's statistics
};

}  // namespace edl::terrain
