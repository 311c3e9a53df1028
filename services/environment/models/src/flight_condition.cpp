#include "edl/env/flight_condition.hpp"

namespace edl::env {

FlightCondition ComputeFlightCondition(const Vec3& p_NB_N, const Vec3& v_NB_N, double planet_rate,
                                       const Vec3& wind_N, const AtmosphereState& atmosphere) {
  const Vec3 omega_N(0.0, 0.0, planet_rate);
  FlightCondition fc;
  fc.v_air_N = v_NB_N - omega_N.cross(p_NB_N) - wind_N;
  fc.airspeed = fc.v_air_N.norm();
  fc.mach = atmosphere.speed_of_sound > 0.0 ? fc.airspeed / atmosphere.speed_of_sound : 0.0;
  fc.qbar = 0.5 * atmosphere.density * fc.airspeed * fc.airspeed;
  return fc;
}

}  // namespace edl::env
