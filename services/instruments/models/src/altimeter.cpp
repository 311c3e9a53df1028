#include "edl/instruments/altimeter.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace edl::instruments {
namespace {

void Require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("AltimeterConfig.") + field + " " + what);
}

}  // namespace

void Validate(const AltimeterConfig& c) {
  Require(!c.name.empty(), "name", "must not be empty");
  Require(std::isfinite(c.noise_sigma) && c.noise_sigma >= 0.0, "noise_sigma", "must be finite and >= 0");
  Require(std::isfinite(c.noise_fraction) && c.noise_fraction >= 0.0, "noise_fraction",
          "must be finite and >= 0");
  Require(std::isfinite(c.bias), "bias", "must be finite");
  Require(std::isfinite(c.min_range) && c.min_range >= 0.0, "min_range", "must be finite and >= 0");
  Require(std::isfinite(c.max_range) && c.max_range > c.min_range, "max_range",
          "must be finite and > min_range");
}

Altimeter::Altimeter(AltimeterConfig config) : config_(std::move(config)) { Validate(config_); }

AltimeterReading Altimeter::Measure(double true_range, Rng& rng) const {
  const double n = rng.Normal();  // always drawn: see header
  AltimeterReading r;
  r.true_range = true_range;
  r.sigma = std::hypot(config_.noise_sigma, config_.noise_fraction * true_range);
  r.valid = std::isfinite(true_range) && true_range >= config_.min_range && true_range <= config_.max_range;
  r.range = r.valid ? true_range + config_.bias + r.sigma * n : std::numeric_limits<double>::quiet_NaN();
  return r;
}

}  // namespace edl::instruments
