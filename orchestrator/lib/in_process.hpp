// The five services hosted on the orchestrator's thread (`edl run
// --single-process`, batch cases): the same node classes and the same step
// protocol as the six-process run, but the tick and each acknowledgement are
// handed from node to node directly, in protocol order, with no DDS between
// them and no thread wake-up per hand-over:
//
//   tick(k) -> environment -> dynamics ----> ack(dynamics)
//           -> terrain -----> instruments -> ack(instruments)
//           -> state machine --------------> ack(state machine)
//
// The commands issued at step k reach their targets with the tick of k+1 (as
// over DDS, where each waits for the count the tick announces). Terrain
// patches of `terrain.server.transport: dds` travel on a local bus. Public
// topics go out on the participant given (run.publish), none if it is null.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/config.hpp"
#include "edl/dds.hpp"
#include "edl/node.hpp"
#include "edl/topics.hpp"
#include "edl_idl/run.h"

namespace edl::orch {

// A service that failed to construct or configure.
class ServiceError : public std::runtime_error {
 public:
  ServiceError(Service s, const std::string& what) : std::runtime_error(what), service(s) {}
  Service service;
};

class InProcessServices {
 public:
  struct Options {
    std::string run_id;
    std::string out_dir;
    std::string log_dir;                       // <log_dir>/<service>.log
    dds::Participant* participant{nullptr};    // for the public topics; nullptr: publish nothing
  };
  // Constructs the five nodes; throws ServiceError naming the one that failed.
  explicit InProcessServices(const Options& options);
  ~InProcessServices();
  InProcessServices(const InProcessServices&) = delete;
  InProcessServices& operator=(const InProcessServices&) = delete;

  // Configures each service from the resolved scenario, in service order.
  void Configure(const config::Node& scenario, std::uint64_t seed);
  // Runs step k of every service. Returns the acknowledgements of the
  // services whose consumer is the orchestrator (AckConsumer), in service
  // order, each carrying its upstream's report and outputs.
  std::vector<msg::StepAck> Step(std::uint64_t k, const msg::Tick& tick);
  // Ends the run for every service (OnStop, final status).
  void End(bool ok, const std::string& detail);

 private:
  ServiceNode& Node(Service s) { return *nodes_.at(s); }
  dds::LocalBus bus_;
  std::map<Service, std::unique_ptr<ServiceNode>> nodes_;
  std::vector<msg::Command> issued_;  // issued at the last step: effective now
};

}  // namespace edl::orch
