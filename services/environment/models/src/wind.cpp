#include "edl/env/wind.hpp"

namespace edl::env {

Vec3 NoWind::WindP(const WindQuery& /*q*/) const { return Vec3::Zero(); }

}  // namespace edl::env
