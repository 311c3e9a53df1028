// Density dispersion of any atmosphere model: a constant multiplier on density.
//
//   rho = f rho_model,  d rho/dh = f (d rho/dh)_model;
//   pressure, temperature, gamma, R, speed of sound and its gradient are the
//   model's, unchanged.
//
// This is the atmosphere-density dispersion of Monte Carlo EDL analyses,
// a multiplier on density (e.g. Striepe, S. A. et al., "Mars Science
// Laboratory Simulations for Entry, Descent, and Landing", J. Spacecraft and
// Rockets 43(2), 2006). Since only density is scaled, p = rho R T no longer
// holds when f != 1 (the state keeps the model's p, T, R); the speed of
// sound follows the model's temperature. Compare TableAtmosphere's own
// Mars-GRAM density_factor (climatology.hpp), which scales pressure too; the
// scenario key atmosphere.density_factor composes with it as a product on
// density.
#pragma once

#include <memory>

#include "edl/env/atmosphere.hpp"

namespace edl::env {

class DensityScaledAtmosphere final : public AtmosphereModel {
 public:
  // Throws std::invalid_argument if model is null or factor is not finite
  // and > 0.
  DensityScaledAtmosphere(std::shared_ptr<const AtmosphereModel> model, double factor);

  AtmosphereState Evaluate(const AtmosphereQuery& q) const override;
  // The wrapped model's name (the factor is a dispersion, not another model).
  std::string_view Name() const override { return model_->Name(); }

  double factor() const { return factor_; }
  const AtmosphereModel& model() const { return *model_; }

 private:
  std::shared_ptr<const AtmosphereModel> model_;
  double factor_;
};

}  // namespace edl::env
