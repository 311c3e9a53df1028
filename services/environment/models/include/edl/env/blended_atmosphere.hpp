// Smooth altitude blend of two atmosphere models.
// Blend weight: the C1 "smoothstep" polynomial w(s) = 3 s^2 - 2 s^3,
// s = (h - h_start) / (h_end - h_start), so w and dw/dh are continuous at both
// ends (dw/dh = 0 there). Inside the blend:
//   ln rho = (1 - w) ln rho_lo + w ln rho_up   (geometric mean of densities)
//   T, R, gamma linear in w;  p = rho R T;  a = sqrt(gamma R T)
// Gradients are analytic, including the dw/dh terms.
//
// Limitation: AtmosphereState carries no dT/dh, so the component temperature
// gradient is recovered as dT/dh = 2 T (da/dh) / a, which assumes each
// component's gamma and R are independent of altitude (true for the
// exponential and Glenn models; NOT true for a BlendedAtmosphere inside its
// own blend region, so do not nest blends with overlapping blend regions).
#pragma once

#include <memory>
#include <string>

#include "edl/env/atmosphere.hpp"
#include "edl/env/exponential_atmosphere.hpp"
#include "edl/env/glenn_mars_atmosphere.hpp"

namespace edl::env {

class BlendedAtmosphere final : public AtmosphereModel {
 public:
  // Throws std::invalid_argument if a model is null, an altitude is not
  // finite, or blend_start_alt >= blend_end_alt.
  BlendedAtmosphere(std::unique_ptr<AtmosphereModel> lower, std::unique_ptr<AtmosphereModel> upper,
                    double blend_start_alt, double blend_end_alt);

  AtmosphereState Evaluate(const AtmosphereQuery& q) const override;
  // "<lower>+<upper>", e.g. "glenn+exponential".
  std::string_view Name() const override { return name_; }

  double blend_start_alt() const { return start_; }
  double blend_end_alt() const { return end_; }

 private:
  std::unique_ptr<AtmosphereModel> lower_;
  std::unique_ptr<AtmosphereModel> upper_;
  double start_;
  double end_;
  std::string name_;
};

// Glenn fit below, exponential above, blended over
// [glenn.max_alt - blend_width, glenn.max_alt] so the Glenn fit is never used
// above its documented validity (default: 30 km to 40 km).
std::unique_ptr<BlendedAtmosphere> MakeGlennExponentialAtmosphere(
    const GlennMarsAtmosphereConfig& glenn = {}, const ExponentialAtmosphereConfig& exponential = {},
    double blend_width = 10000.0);

}  // namespace edl::env
