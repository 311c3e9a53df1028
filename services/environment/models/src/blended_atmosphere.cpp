#include "edl/env/blended_atmosphere.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "validate.hpp"

namespace edl::env {

namespace {
constexpr std::string_view kModel = "blended atmosphere";

// Temperature gradient of a component, assuming its gamma and R do not vary
// with altitude: a^2 = gamma R T  =>  dT/dh = 2 T a' / a.
double TemperatureGradient(const AtmosphereState& s) {
  return 2.0 * s.temperature * s.dspeed_of_sound_dalt / s.speed_of_sound;
}
}  // namespace

BlendedAtmosphere::BlendedAtmosphere(std::unique_ptr<AtmosphereModel> lower,
                                     std::unique_ptr<AtmosphereModel> upper, double blend_start_alt,
                                     double blend_end_alt)
    : lower_(std::move(lower)), upper_(std::move(upper)), start_(blend_start_alt), end_(blend_end_alt) {
  if (!lower_) throw std::invalid_argument("blended atmosphere: lower model must not be null");
  if (!upper_) throw std::invalid_argument("blended atmosphere: upper model must not be null");
  detail::RequireFinite(kModel, "blend_start_alt", start_);
  detail::RequireFinite(kModel, "blend_end_alt", end_);
  if (!(start_ < end_)) {
    std::ostringstream os;
    os << kModel << ": blend_start_alt must be < blend_end_alt (got " << start_ << " and " << end_ << ")";
    throw std::invalid_argument(os.str());
  }
  name_ = std::string(lower_->Name()) + "+" + std::string(upper_->Name());
}

AtmosphereState BlendedAtmosphere::Evaluate(const AtmosphereQuery& q) const {
  if (q.alt <= start_) return lower_->Evaluate(q);
  if (q.alt >= end_) return upper_->Evaluate(q);

  const AtmosphereState lo = lower_->Evaluate(q);
  const AtmosphereState up = upper_->Evaluate(q);

  const double width = end_ - start_;
  const double sn = (q.alt - start_) / width;
  const double w = sn * sn * (3.0 - 2.0 * sn);
  const double dw = 6.0 * sn * (1.0 - sn) / width;  // dw/dh [1/m]
  const auto mix = [w](double a, double b) { return a + w * (b - a); };

  AtmosphereState s;
  const double ln_lo = std::log(lo.density), ln_up = std::log(up.density);
  s.density = std::exp(mix(ln_lo, ln_up));
  const double dln_rho =
      mix(lo.ddensity_dalt / lo.density, up.ddensity_dalt / up.density) + dw * (ln_up - ln_lo);
  s.ddensity_dalt = s.density * dln_rho;

  s.temperature = mix(lo.temperature, up.temperature);
  s.gas_constant = mix(lo.gas_constant, up.gas_constant);
  s.gamma = mix(lo.gamma, up.gamma);
  s.pressure = s.density * s.gas_constant * s.temperature;
  s.speed_of_sound = std::sqrt(s.gamma * s.gas_constant * s.temperature);

  const double dt = mix(TemperatureGradient(lo), TemperatureGradient(up)) + dw * (up.temperature - lo.temperature);
  const double dr = dw * (up.gas_constant - lo.gas_constant);
  const double dg = dw * (up.gamma - lo.gamma);
  // a = sqrt(gamma R T)  =>  a'/a = (gamma'/gamma + R'/R + T'/T) / 2
  s.dspeed_of_sound_dalt =
      0.5 * s.speed_of_sound * (dg / s.gamma + dr / s.gas_constant + dt / s.temperature);
  return s;
}

std::unique_ptr<BlendedAtmosphere> MakeGlennExponentialAtmosphere(const GlennMarsAtmosphereConfig& glenn,
                                                                  const ExponentialAtmosphereConfig& exponential,
                                                                  double blend_width) {
  detail::RequirePositive(kModel, "blend_width", blend_width);
  auto lower = std::make_unique<GlennMarsAtmosphere>(glenn);
  const double end = lower->max_alt();
  return std::make_unique<BlendedAtmosphere>(std::move(lower), std::make_unique<ExponentialAtmosphere>(exponential),
                                             end - blend_width, end);
}

}  // namespace edl::env
