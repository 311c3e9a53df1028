#include "edl/env/exponential_atmosphere.hpp"

#include <cmath>

#include "validate.hpp"

namespace edl::env {

namespace {
constexpr std::string_view kModel = "exponential atmosphere";
}

ExponentialAtmosphere::ExponentialAtmosphere(const ExponentialAtmosphereConfig& config)
    : config_(config), speed_of_sound_(0.0) {
  detail::RequirePositive(kModel, "rho0", config.rho0);
  detail::RequirePositive(kModel, "scale_height", config.scale_height);
  detail::RequirePositive(kModel, "temperature", config.temperature);
  detail::RequirePositive(kModel, "gas_constant", config.gas_constant);
  detail::RequirePositive(kModel, "gamma", config.gamma);
  speed_of_sound_ = std::sqrt(config.gamma * config.gas_constant * config.temperature);
}

AtmosphereState ExponentialAtmosphere::Evaluate(const AtmosphereQuery& q) const {
  AtmosphereState s;
  s.density = config_.rho0 * std::exp(-q.alt / config_.scale_height);
  s.ddensity_dalt = -s.density / config_.scale_height;
  s.temperature = config_.temperature;
  s.gas_constant = config_.gas_constant;
  s.gamma = config_.gamma;
  s.pressure = s.density * s.gas_constant * s.temperature;
  s.speed_of_sound = speed_of_sound_;
  s.dspeed_of_sound_dalt = 0.0;
  return s;
}

}  // namespace edl::env
