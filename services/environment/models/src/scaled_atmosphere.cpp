#include "edl/env/scaled_atmosphere.hpp"

#include <stdexcept>
#include <utility>

#include "validate.hpp"

namespace edl::env {

DensityScaledAtmosphere::DensityScaledAtmosphere(std::shared_ptr<const AtmosphereModel> model, double factor)
    : model_(std::move(model)), factor_(factor) {
  if (!model_) throw std::invalid_argument("density-scaled atmosphere: model must not be null");
  detail::RequirePositive("density-scaled atmosphere", "density_factor", factor_);
}

AtmosphereState DensityScaledAtmosphere::Evaluate(const AtmosphereQuery& q) const {
  AtmosphereState s = model_->Evaluate(q);
  s.density *= factor_;
  s.ddensity_dalt *= factor_;
  return s;
}

}  // namespace edl::env
