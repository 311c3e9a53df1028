// NASA Glenn Research Center curve-fit Mars atmosphere.
// Reference: NASA Glenn Research Center, "Mars Atmosphere Model - Metric
// Units", grc.nasa.gov (Beginner's Guide to Aeronautics), from Mars Global
// Surveyor data, April 1996. See /work/shared/reference/mars-and-pathfinder.md.
//
// With h in metres above the reference radius:
//   T [deg C] = -31   - 0.000998 h   for h <  7000 m
//   T [deg C] = -23.4 - 0.00222  h   for h >= 7000 m
//   p [kPa]   = 0.699 exp(-0.00009 h)
//   rho       = p / (0.1921 (T + 273.1))
// Hence T [K] = T [deg C] + 273.1 (the fit's own offset, not 273.15) and the
// gas constant implied by the fit is 0.1921 kJ/(kg K) = 192.1 J/(kg K); this
// model reports that value so that p = rho R T holds exactly.
//
// The published temperature has a jump of about 0.95 K at 7 km; it is kept
// as published (density and speed of sound jump with it). The fit is for the
// lower atmosphere: max_alt (default 40 km) is its documented validity limit,
// above which it should be blended into another model (MakeGlennExponentialAtmosphere
// in blended_atmosphere.hpp). Evaluate does not clamp; the formula
// temperature reaches 0 K near 112.5 km, where it becomes meaningless.
#pragma once

#include "edl/env/atmosphere.hpp"

namespace edl::env {

struct GlennMarsAtmosphereConfig {
  double gamma{1.29};       // [-] ratio of specific heats (not part of the fit)
  double max_alt{40000.0};  // [m] documented upper validity limit of the fit
};

class GlennMarsAtmosphere final : public AtmosphereModel {
 public:
  static constexpr double kGasConstant = 192.1;     // [J/(kg K)] 0.1921 kJ/(kg K)
  static constexpr double kKelvinOffset = 273.1;    // [K] as used by the fit
  static constexpr double kBreakAltitude = 7000.0;  // [m] temperature-law switch

  // Throws std::invalid_argument naming the field if gamma is not finite and
  // > 0, or max_alt is not finite, > 0 and below the 0 K altitude (~112.5 km).
  explicit GlennMarsAtmosphere(const GlennMarsAtmosphereConfig& config = {});

  AtmosphereState Evaluate(const AtmosphereQuery& q) const override;
  std::string_view Name() const override { return "glenn"; }

  double max_alt() const { return config_.max_alt; }
  const GlennMarsAtmosphereConfig& config() const { return config_; }

 private:
  GlennMarsAtmosphereConfig config_;
};

}  // namespace edl::env
