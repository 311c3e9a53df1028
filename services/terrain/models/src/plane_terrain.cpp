#include "edl/terrain/plane_terrain.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace edl::terrain {

PlaneTerrain::PlaneTerrain(PlaneTerrainConfig config) : config_(config) {
  if (!std::isfinite(config_.reference_radius) || config_.reference_radius <= 0.0) {
    throw std::invalid_argument("PlaneTerrainConfig.reference_radius must be finite and > 0");
  }
  if (!std::isfinite(config_.site_lat) || std::fabs(config_.site_lat) > kPi / 2.0) {
    throw std::invalid_argument("PlaneTerrainConfig.site_lat must be in [-pi/2, pi/2] rad");
  }
  if (!std::isfinite(config_.site_lon)) {
    throw std::invalid_argument("PlaneTerrainConfig.site_lon must be finite");
  }
  if (!std::isfinite(config_.height) || config_.height <= -config_.reference_radius) {
    throw std::invalid_argument("PlaneTerrainConfig.height must be finite and > -reference_radius");
  }
  site_up_P_ = FromSpherical(config_.site_lat, config_.site_lon, 1.0);
}

TerrainAnswer PlaneTerrain::Query(const TerrainQuery& q) const {
  if (!std::isfinite(q.lat) || !std::isfinite(q.lon)) return InvalidAnswer();
  const double cos_angle = FromSpherical(q.lat, q.lon, 1.0).dot(site_up_P_);
  if (cos_angle < std::cos(kMaxAngleFromSite)) return InvalidAnswer();
  const double r_plane = config_.reference_radius + config_.height;
  return TerrainAnswer{r_plane / cos_angle - config_.reference_radius, site_up_P_, true};
}

std::string PlaneTerrain::Describe() const {
  std::ostringstream os;
  os << "PlaneTerrain(site_lat=" << config_.site_lat * kRadToDeg
     << " deg, site_lon=" << config_.site_lon * kRadToDeg << " deg, height=" << config_.height
     << " m, R=" << config_.reference_radius << " m)";
  return os.str();
}

}  // namespace edl::terrain
