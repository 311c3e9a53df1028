// Flat ground: the plane tangent, at the site, to the sphere of radius
// reference_radius + height. A query (lat, lon) is answered where the radial
// line through (lat, lon) meets the plane:
//   height = (R + h) / cos(angle from site) - R,  normal = site radial.
// Invalid beyond kMaxAngleFromSite (60 deg) from the site.
#pragma once

#include "edl/terrain/terrain_source.hpp"

namespace edl::terrain {

struct PlaneTerrainConfig {
  double reference_radius{0.0};  // [m] R, > 0
  double site_lat{0.0};          // [rad] in [-pi/2, pi/2]
  double site_lon{0.0};          // [rad] finite
  double height{0.0};            // [m] h of the plane at the site, > -R
};

class PlaneTerrain final : public TerrainSource {
 public:
  static constexpr double kMaxAngleFromSite = 60.0 * kDegToRad;  // [rad]

  // Throws std::invalid_argument naming the offending field.
  explicit PlaneTerrain(PlaneTerrainConfig config);
  TerrainAnswer Query(const TerrainQuery& q) const override;
  std::string Describe() const override;
  const PlaneTerrainConfig& config() const { return config_; }

 private:
  PlaneTerrainConfig config_;
  Vec3 site_up_P_;  // unit radial at the site
};

}  // namespace edl::terrain
