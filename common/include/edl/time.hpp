// Simulation time is an integer count of nanoseconds; seconds appear only at
// the edges (configuration, reports).
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace edl {

using SimTimeNs = std::int64_t;

inline constexpr SimTimeNs kNsPerSecond = 1'000'000'000;

inline constexpr double ToSeconds(SimTimeNs t) { return static_cast<double>(t) * 1e-9; }

// Rounds to the nearest nanosecond. Throws std::invalid_argument on a
// non-finite value or one outside +-292 years.
inline SimTimeNs FromSeconds(double s) {
  if (!std::isfinite(s) || std::fabs(s) > 9.2e9) {
    throw std::invalid_argument("time in seconds is not finite or out of range");
  }
  return static_cast<SimTimeNs>(std::llround(s * 1e9));
}

}  // namespace edl
