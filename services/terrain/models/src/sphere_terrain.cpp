#include "edl/terrain/sphere_terrain.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace edl::terrain {

TerrainAnswer InvalidAnswer() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  return TerrainAnswer{nan, Vec3(nan, nan, nan), false};
}

SphereTerrain::SphereTerrain(SphereTerrainConfig config) : config_(config) {
  if (!std::isfinite(config_.height)) {
    throw std::invalid_argument("SphereTerrainConfig.height must be finite");
  }
}

TerrainAnswer SphereTerrain::Query(const TerrainQuery& q) const {
  if (!std::isfinite(q.lat) || !std::isfinite(q.lon)) return InvalidAnswer();
  return TerrainAnswer{config_.height, FromSpherical(q.lat, q.lon, 1.0), true};
}

std::string SphereTerrain::Describe() const {
  std::ostringstream os;
  os << "SphereTerrain(height=" << config_.height << " m)";
  return os.str();
}

}  // namespace edl::terrain
