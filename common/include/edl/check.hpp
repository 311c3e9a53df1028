// Programmer invariants: always armed, abort with file and line. Bad user
// input is a ConfigError (config.hpp); an expected outcome is a return value.
#pragma once

#include <cstdio>
#include <cstdlib>

#define EDL_CHECK(cond)                                                              \
  do {                                                                               \
    if (!(cond)) {                                                                   \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                  \
    }                                                                                \
  } while (false)
