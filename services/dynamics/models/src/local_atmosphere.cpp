#include "edl/dyn/local_atmosphere.hpp"

#include <algorithm>
#include <cmath>

namespace edl::dyn {

double LocalAtmosphere::DensityAt(double alt) const {
  if (!(density > 0.0)) return 0.0;
  return density * std::exp((ddensity_dalt / density) * (alt - alt0));
}

double LocalAtmosphere::SpeedOfSoundAt(double alt) const {
  return std::max(speed_of_sound + dspeed_of_sound_dalt * (alt - alt0), kMinSpeedOfSound);
}

}  // namespace edl::dyn
