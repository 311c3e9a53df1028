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

// The range of a major step, in seconds: for `time.dt_s`, for the set_step
// command and for the orchestrator that applies it (one definition).
inline constexpr double kMinStepS = 1e-6;
inline constexpr double kMaxStepS = 10.0;

inline bool StepInRange(double s) { return std::isfinite(s) && s >= kMinStepS && s <= kMaxStepS; }

// A major step given in seconds, to the nearest nanosecond. Throws
// std::invalid_argument naming the range if it is outside it.
inline SimTimeNs StepFromSeconds(double s) {
  if (!StepInRange(s)) {
    throw std::invalid_argument("a step must be between 1e-06 and 10 s");
  }
  return FromSeconds(s);
}

// Whole steps of dt that a duration of `seconds` takes (rounded up; a
// duration within a nanosecond of a whole number of steps is that number).
inline std::uint64_t StepsCovering(double seconds, SimTimeNs dt) {
  if (!(seconds > 0.0) || dt <= 0) return 0;
  return static_cast<std::uint64_t>(std::ceil((seconds - 1e-9) / ToSeconds(dt)));
}

}  // namespace edl
