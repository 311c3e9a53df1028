// Isothermal exponential Mars atmosphere.
// Reference: NASA NSSDC Mars Fact Sheet (nssdc.gsfc.nasa.gov/planetary/
// factsheet/marsfact.html): surface density ~0.020 kg/m^3, scale height
// 11.1 km, mean temperature ~210 K, gas constant 191.18 J/(kg K)
// (M = 43.49 g/mol); ratio of specific heats ~1.29 in the lower atmosphere.
// See also /work/shared/reference/mars-and-pathfinder.md.
//
//   rho(h) = rho0 exp(-h / H),  p = rho R T,  a = sqrt(gamma R T)
//   d rho/dh = -rho / H,        d a/dh = 0 (isothermal)
// h is measured above the mean radius (3389.5 km) to match rho0.
#pragma once

#include "edl/env/atmosphere.hpp"

namespace edl::env {

struct ExponentialAtmosphereConfig {
  double rho0{0.020};          // [kg/m^3] density at h = 0
  double scale_height{11.1e3};  // [m]
  double temperature{210.0};   // [K]
  double gas_constant{191.18};  // [J/(kg K)]
  double gamma{1.29};          // [-]
};

class ExponentialAtmosphere final : public AtmosphereModel {
 public:
  // Throws std::invalid_argument naming the field if any value is not
  // finite and > 0.
  explicit ExponentialAtmosphere(const ExponentialAtmosphereConfig& config = {});

  AtmosphereState Evaluate(const AtmosphereQuery& q) const override;
  std::string_view Name() const override { return "exponential"; }

  const ExponentialAtmosphereConfig& config() const { return config_; }

 private:
  ExponentialAtmosphereConfig config_;
  double speed_of_sound_;
};

}  // namespace edl::env
