// Air-relative flight condition of a body in the planet-centred inertial
// frame N. The atmosphere co-rotates with the planet (angular velocity
// planet_rate about +z of N) plus a wind perturbation:
//   v_air_N = v_NB_N - (omega x p_NB_N) - wind_N
//   airspeed = |v_air_N|, mach = airspeed / a, qbar = 0.5 rho airspeed^2
// Standard flight-mechanics relations; no external reference.
#pragma once

#include "edl/env/atmosphere.hpp"
#include "edl/math.hpp"

namespace edl::env {

struct FlightCondition {
  Vec3 v_air_N{Vec3::Zero()};  // [m/s] velocity relative to the air, in N
  double airspeed{0};          // [m/s]
  double mach{0};              // [-]
  double qbar{0};              // [Pa] dynamic pressure
};

// wind_N: wind perturbation already rotated into N (R_NP * WindP).
// mach is 0 if the state's speed of sound is not > 0.
FlightCondition ComputeFlightCondition(const Vec3& p_NB_N, const Vec3& v_NB_N, double planet_rate,
                                       const Vec3& wind_N, const AtmosphereState& atmosphere);

}  // namespace edl::env
