// Atmosphere model interface: the state of the air at a point and time.
// All quantities SI. Altitude is measured above the model's reference radius
// (each concrete model documents which radius it assumes).
#pragma once

#include <string_view>

namespace edl::env {

struct AtmosphereQuery {
  double alt{0};  // [m] above the reference radius
  double lat{0};  // [rad] areocentric latitude
  double lon{0};  // [rad] east longitude
  double t{0};    // [s] simulation time
};

struct AtmosphereState {
  double density{0};               // [kg/m^3]
  double ddensity_dalt{0};         // [kg/m^4] d(density)/d(alt)
  double pressure{0};              // [Pa]
  double temperature{0};           // [K]
  double speed_of_sound{0};        // [m/s]
  double dspeed_of_sound_dalt{0};  // [1/s] d(speed_of_sound)/d(alt)
  double gamma{0};                 // [-] ratio of specific heats
  double gas_constant{0};          // [J/(kg K)] specific gas constant
};

class AtmosphereModel {
 public:
  virtual ~AtmosphereModel() = default;
  virtual AtmosphereState Evaluate(const AtmosphereQuery& q) const = 0;
  virtual std::string_view Name() const = 0;
};

}  // namespace edl::env
