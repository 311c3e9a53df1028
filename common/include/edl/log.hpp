// One spdlog logger per service. Every line carries the service name, the run
// id and the simulation time of the step being computed ("t=12.340").
#pragma once

#include <spdlog/spdlog.h>

#include <atomic>
#include <memory>
#include <string>

#include "edl/time.hpp"

namespace edl {

class SimClock {
 public:
  void Set(SimTimeNs t) { t_.store(t, std::memory_order_relaxed); }
  SimTimeNs Get() const { return t_.load(std::memory_order_relaxed); }

 private:
  std::atomic<SimTimeNs> t_{0};
};

// Creates (or replaces) the logger `service`: to `log_file` if not empty, and
// warnings and errors also to stderr. The pattern includes the run id and the
// simulation time read from `clock`.
std::shared_ptr<spdlog::logger> MakeServiceLogger(const std::string& service, const std::string& run_id,
                                                  const std::string& log_file,
                                                  std::shared_ptr<const SimClock> clock);

}  // namespace edl
