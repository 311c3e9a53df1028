// edl-terrain: the terrain service process.
#include "terrain_node.hpp"

int main(int argc, char** argv) {
  return edl::RunServiceMain(argc, argv, edl::Service::kTerrain, [](edl::NodeOptions o) {
    return std::make_unique<edl::terrain::TerrainNode>(std::move(o));
  });
}
