// Internal: configuration checks that throw std::invalid_argument.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace edl::env::detail {

// Throws "<model>: <field> must be > 0 (got <value>)" unless value is finite and > 0.
inline void RequirePositive(std::string_view model, std::string_view field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream os;
  os << model << ": " << field << " must be > 0 (got " << value << ")";
  throw std::invalid_argument(os.str());
}

inline void RequireFinite(std::string_view model, std::string_view field, double value) {
  if (std::isfinite(value)) return;
  std::ostringstream os;
  os << model << ": " << field << " must be finite (got " << value << ")";
  throw std::invalid_argument(os.str());
}

}  // namespace edl::env::detail
