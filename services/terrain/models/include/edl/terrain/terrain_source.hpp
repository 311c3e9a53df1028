// Terrain sources: height above the reference sphere and outward surface
// normal at an areocentric latitude / east longitude in the planet-fixed
// frame P (see edl/math.hpp for frames).
#pragma once

#include <string>

#include "edl/math.hpp"

namespace edl::terrain {

struct TerrainQuery {
  double lat{0.0};  // [rad] areocentric latitude, planet-fixed
  double lon{0.0};  // [rad] east longitude, planet-fixed
};

struct TerrainAnswer {
  double height{0.0};         // [m] above the reference sphere; NaN when !valid
  Vec3 normal_P{Vec3::Zero()};  // outward unit surface normal in P; NaN when !valid
  bool valid{false};          // false: this source has no answer here
};

// A source answers a query or says it cannot (valid == false); it never
// throws from Query. A non-finite query is always invalid.
class TerrainSource {
 public:
  virtual ~TerrainSource() = default;
  virtual TerrainAnswer Query(const TerrainQuery& q) const = 0;
  virtual std::string Describe() const = 0;
};

// [m] The largest |height| a DEM sample may have about its reference radius.
// No planetary surface comes near it (Olympus Mons rises 22 km above the Mars
// datum, the Hellas floor lies 8 km below it; Everest is 8.8 km), so a DEM
// value beyond it is a unit error (km as mm), a corrupt file or a fill value
// not declared as nodata, and the readers refuse it, naming the sample.
inline constexpr double kMaxDemHeight = 100e3;

// The answer returned when a source has nothing to say.
TerrainAnswer InvalidAnswer();

}  // namespace edl::terrain
