// Quoting for error messages, shared by the expression parser and the engine.
#pragma once

#include <string>
#include <string_view>

namespace edl::sm::detail {

// 'text' in single quotes. (append, not operator+: GCC 12 -O3 raises a false
// -Wrestrict on "x" + string.)
inline std::string Quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('\'');
  out.append(s);
  out.push_back('\'');
  return out;
}

}  // namespace edl::sm::detail
