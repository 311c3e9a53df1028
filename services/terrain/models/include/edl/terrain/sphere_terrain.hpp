// Constant height above the reference sphere; normal is the local radial.
#pragma once

#include "edl/terrain/terrain_source.hpp"

namespace edl::terrain {

struct SphereTerrainConfig {
  double height{0.0};  // [m] above the reference sphere, finite
};

class SphereTerrain final : public TerrainSource {
 public:
  // Throws std::invalid_argument naming the field if height is not finite.
  explicit SphereTerrain(SphereTerrainConfig config);
  TerrainAnswer Query(const TerrainQuery& q) const override;
  std::string Describe() const override;
  const SphereTerrainConfig& config() const { return config_; }

 private:
  SphereTerrainConfig config_;
};

}  // namespace edl::terrain
