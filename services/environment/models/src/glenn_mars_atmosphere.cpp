#include "edl/env/glenn_mars_atmosphere.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "validate.hpp"

namespace edl::env {

namespace {
constexpr std::string_view kModel = "glenn mars atmosphere";
// Published fit coefficients (see header).
constexpr double kT0Low = -31.0, kLapseLow = 0.000998;    // [C], [C/m], h < 7000 m
constexpr double kT0High = -23.4, kLapseHigh = 0.00222;  // [C], [C/m], h >= 7000 m
constexpr double kP0Kpa = 0.699, kPressureRate = 0.00009;  // [kPa], [1/m]
// Altitude where the upper temperature law reaches 0 K.
constexpr double kZeroKelvinAlt = (kT0High + GlennMarsAtmosphere::kKelvinOffset) / kLapseHigh;
}  // namespace

GlennMarsAtmosphere::GlennMarsAtmosphere(const GlennMarsAtmosphereConfig& config) : config_(config) {
  detail::RequirePositive(kModel, "gamma", config.gamma);
  detail::RequirePositive(kModel, "max_alt", config.max_alt);
  if (!(config.max_alt < kZeroKelvinAlt)) {
    std::ostringstream os;
    os << kModel << ": max_alt must be < " << kZeroKelvinAlt << " (got " << config.max_alt << ")";
    throw std::invalid_argument(os.str());
  }
}

AtmosphereState GlennMarsAtmosphere::Evaluate(const AtmosphereQuery& q) const {
  const double h = q.alt;
  const bool low = h < kBreakAltitude;
  const double t_c = low ? kT0Low - kLapseLow * h : kT0High - kLapseHigh * h;
  const double dt_dh = low ? -kLapseLow : -kLapseHigh;  // [K/m]
  const double t_k = t_c + kKelvinOffset;
  const double p_pa = 1000.0 * kP0Kpa * std::exp(-kPressureRate * h);

  AtmosphereState s;
  s.temperature = t_k;
  s.pressure = p_pa;
  s.gas_constant = kGasConstant;
  s.gamma = config_.gamma;
  s.density = p_pa / (kGasConstant * t_k);
  // ln rho = ln p - ln R - ln T  =>  rho' = rho (p'/p - T'/T)
  s.ddensity_dalt = s.density * (-kPressureRate - dt_dh / t_k);
  s.speed_of_sound = std::sqrt(config_.gamma * kGasConstant * t_k);
  s.dspeed_of_sound_dalt = 0.5 * s.speed_of_sound * dt_dh / t_k;
  return s;
}

}  // namespace edl::env
