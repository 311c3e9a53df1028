// Radar altimeter: measured range = true range + bias + sigma * N(0, 1), with
//   sigma = hypot(noise_sigma, noise_fraction * true_range),
// valid only for true_range in [min_range, max_range].
//
// State: the model itself is immutable; its only state is the Rng, owned by
// the caller and passed explicitly to Measure (seed it with
// DeriveSeed(run_seed, config.name)). Exactly one Rng::Normal() draw is made on
// every call, valid or not, so the random sequence (and so every later
// reading) does not depend on which readings were in range.
#pragma once

#include <string>

#include "edl/rng.hpp"

namespace edl::instruments {

struct AltimeterConfig {
  std::string name{"radar_altimeter"};  // non-empty
  double noise_sigma{1.0};     // [m] 1-sigma floor, >= 0
  double noise_fraction{0.0};  // [-] extra 1-sigma as a fraction of range, >= 0
  double bias{0.0};            // [m] constant, finite
  double max_range{20000.0};   // [m] > min_range
  double min_range{0.0};       // [m] >= 0
};

// Throws std::invalid_argument naming the offending field.
void Validate(const AltimeterConfig& config);

struct AltimeterReading {
  bool valid{false};
  double range{0.0};       // [m] measured; NaN when !valid
  double true_range{0.0};  // [m] the input
  double sigma{0.0};       // [m] 1-sigma noise applied (computed even when !valid)
};

class Altimeter {
 public:
  // Validates config (std::invalid_argument naming the field).
  explicit Altimeter(AltimeterConfig config);

  // One reading of true_range [m]; a non-finite true_range is invalid.
  AltimeterReading Measure(double true_range, Rng& rng) const;

  const AltimeterConfig& config() const { return config_; }

 private:
  AltimeterConfig config_;
};

}  // namespace edl::instruments
