// The atmosphere as the dynamics sees it during one step.
//
// The environment model runs in another process, so the dynamics cannot call
// it at each integrator sub-step. Per the design rule that state-dependent
// inputs arrive with value and gradient, the environment sends the
// atmosphere evaluated at one altitude alt0 together with its altitude
// derivatives; the dynamics extrapolates to the altitude of each RK4
// sub-step evaluation.
#pragma once

#include "edl/math.hpp"

namespace edl::dyn {

struct LocalAtmosphere {
  // Below this the speed of sound is floored, so Mach stays finite even in a
  // zero-initialised (vacuum) atmosphere.
  static constexpr double kMinSpeedOfSound = 1.0;  // [m/s]

  double alt0{0.0};                  // [m] altitude where it was evaluated
  double density{0.0};               // [kg/m^3] at alt0
  double ddensity_dalt{0.0};         // [kg/m^4] at alt0
  double speed_of_sound{0.0};        // [m/s] at alt0
  double dspeed_of_sound_dalt{0.0};  // [1/s] at alt0
  Vec3 wind_N{Vec3::Zero()};         // [m/s] wind relative to the co-rotating air, in N

  // Exponential extrapolation with the local scale height -density/ddensity_dalt:
  //   rho(alt) = density * exp((ddensity_dalt / density) * (alt - alt0)).
  // Exact for an exponential atmosphere, always >= 0; a zero (or negative)
  // density at alt0 gives 0 everywhere.
  double DensityAt(double alt) const;

  // Linear extrapolation, floored at kMinSpeedOfSound.
  double SpeedOfSoundAt(double alt) const;
};

}  // namespace edl::dyn
