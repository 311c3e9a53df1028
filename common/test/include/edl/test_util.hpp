// Helpers shared by the unit tests (edl_add_test puts this folder on their
// include path).
#pragma once

#include <stdexcept>
#include <string>

namespace edl::test {

// Message of the exception of type E thrown by f, or "" if none.
template <class E, class F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// Message of the std::invalid_argument thrown by f, or "" if none.
template <class F>
std::string InvalidArgumentMessage(F&& f) {
  return ThrownMessage<std::invalid_argument>(f);
}

}  // namespace edl::test
