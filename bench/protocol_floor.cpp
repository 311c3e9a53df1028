// The idealised floor of the six-process step protocol (docs/architecture.md,
// "The step protocol"): six bare processes with the same roles, topics, QoS
// profiles, message types and sample sizes as the real loop, and no model
// work. For step k the orchestrator writes Tick(k) with three body states;
// the environment, the terrain and the state machine answer the tick with
// their acknowledgements (three atmosphere samples, three terrain heights,
// three machine statuses); the dynamics answers the environment's and the
// instruments the terrain's, each forwarding it; the orchestrator waits for
// the dynamics', the instruments' and the state machine's, then ticks k+1.
//   edl_bench_protocol DOMAIN STEPS     (forks the five services itself)
// Prints JSON: steps, loop_wall_s, steps_per_s, us_per_step, the slowest
// step and the steps over 50 ms.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "edl/dds.hpp"
#include "edl/topics.hpp"
#include "edl_idl/run.h"
#include "edl_idl/runPubSubTypes.h"

namespace {

using Clock = std::chrono::steady_clock;
using edl::Service;
namespace msg = edl::msg;
constexpr char kRun[] = "floor";
constexpr int kBodies = 3;

msg::BodyState Body(std::uint32_t id) {
  msg::BodyState s;
  s.run_id(kRun);
  s.body_id(id);
  s.body_name(id == 1 ? "entry_vehicle" : id == 2 ? "heatshield" : "lander");
  return s;
}

// Fills the outputs a real service of this role puts in its acknowledgement.
void Outputs(Service s, std::uint64_t k, msg::StepAck& a) {
  for (std::uint32_t id = 1; id <= kBodies; ++id) {
    switch (s) {
      case Service::kEnvironment: {
        msg::AtmosphereSample x;
        x.run_id(kRun);
        x.step(k);
        x.body_id(id);
        a.atmosphere().push_back(x);
        break;
      }
      case Service::kDynamics: {
        a.states().push_back(Body(id));
        msg::BodyLoads l;
        l.run_id(kRun);
        l.step(k);
        l.body_id(id);
        a.loads().push_back(l);
        break;
      }
      case Service::kTerrain: {
        msg::TerrainHeight h;
        h.run_id(kRun);
        h.step(k);
        h.body_id(id);
        a.terrain().push_back(h);
        break;
      }
      case Service::kInstruments:
        if (id == 1) {
          msg::AltimeterMeasurement m;
          m.run_id(kRun);
          m.step(k);
          a.altimeters().push_back(m);
        }
        break;
      case Service::kStatemachine: {
        msg::MachineStatus m;
        m.run_id(kRun);
        m.step(k);
        a.machines().push_back(m);
        break;
      }
      case Service::kOrchestrator: break;
    }
  }
}

void Matched(const std::function<bool()>& all) {
  const auto t0 = Clock::now();
  while (!all() && Clock::now() - t0 < std::chrono::seconds(30)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

int RunService(int domain, Service s, std::uint64_t steps) {
  edl::dds::Participant p(domain, "floor-" + std::string(edl::ServiceName(s)));
  edl::dds::Writer<msg::StepAck, msg::StepAckPubSubType> ack(p, edl::AckTopic(s), edl::qos::kStepWriter);
  std::unique_ptr<edl::dds::StepInbox<msg::Tick, msg::TickPubSubType>> ticks;
  std::unique_ptr<edl::dds::StepInbox<msg::StepAck, msg::StepAckPubSubType>> upstream;
  edl::dds::Waiter w;
  for (Service u : edl::kSteppedServices) {
    if (edl::AckConsumer(u) == s) {
      upstream = std::make_unique<edl::dds::StepInbox<msg::StepAck, msg::StepAckPubSubType>>(
          p, edl::AckTopic(u), edl::qos::kStepReader, kRun);
      w.AddInbox(*upstream);
    }
  }
  if (!upstream) {
    ticks = std::make_unique<edl::dds::StepInbox<msg::Tick, msg::TickPubSubType>>(p, edl::topics::kTick,
                                                                                 edl::qos::kStepReader, kRun);
    w.AddInbox(*ticks);
  }
  Matched([&] {
    return ack.Matched() >= 1 && (upstream ? upstream->reader().Matched() >= 1 : ticks->reader().Matched() >= 1);
  });
  for (std::uint64_t k = 0; k < steps; ++k) {
    msg::StepAck a;
    a.run_id(kRun);
    a.step(k);
    a.service(static_cast<std::uint8_t>(s));
    a.reports().resize(1);
    if (upstream) {
      if (!w.WaitUntil([&] { return upstream->CountAt(k) > 0; }, Clock::now() + std::chrono::seconds(30))) return 1;
      msg::StepAck up = upstream->TakeFirst(k);
      upstream->EraseBefore(k + 1);
      Outputs(s, k, a);
      for (auto& r : up.reports()) a.reports().push_back(r);
      for (auto& x : up.atmosphere()) a.atmosphere().push_back(x);
      for (auto& x : up.terrain()) a.terrain().push_back(x);
    } else {
      if (!w.WaitUntil([&] { return ticks->CountAt(k) > 0; }, Clock::now() + std::chrono::seconds(30))) return 1;
      ticks->TakeFirst(k);
      ticks->EraseBefore(k + 1);
      Outputs(s, k, a);
    }
    ack.Write(a);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const int domain = argc > 1 ? std::atoi(argv[1]) : 202;
  const auto steps = static_cast<std::uint64_t>(argc > 2 ? std::atoll(argv[2]) : 10000);
  std::vector<pid_t> children;
  for (Service s : edl::kSteppedServices) {
    const pid_t pid = fork();
    if (pid == 0) std::_Exit(RunService(domain, s, steps));
    children.push_back(pid);
  }
  edl::dds::Participant p(domain, "floor-orchestrator");
  edl::dds::Writer<msg::Tick, msg::TickPubSubType> tick(p, edl::topics::kTick, edl::qos::kStepWriter);
  std::vector<std::unique_ptr<edl::dds::StepInbox<msg::StepAck, msg::StepAckPubSubType>>> acks;
  edl::dds::Waiter w;
  for (Service s : edl::kSteppedServices) {
    if (edl::AckConsumer(s) != Service::kOrchestrator) continue;
    acks.push_back(std::make_unique<edl::dds::StepInbox<msg::StepAck, msg::StepAckPubSubType>>(
        p, edl::AckTopic(s), edl::qos::kStepReader, kRun));
    w.AddInbox(*acks.back());
  }
  Matched([&] {
    bool ok = tick.Matched() >= 3;
    for (auto& a : acks) ok = ok && a->reader().Matched() >= 1;
    return ok;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the services' own matching
  const auto t0 = Clock::now();
  std::uint64_t done = 0, over_50ms = 0;
  double max_step_s = 0.0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    const auto s0 = Clock::now();
    msg::Tick t;
    t.run_id(kRun);
    t.step(k);
    for (std::uint32_t id = 1; id <= kBodies; ++id) t.bodies().push_back(Body(id));
    tick.Write(t);
    const bool ok = w.WaitUntil(
        [&] {
          for (auto& a : acks) if (a->CountAt(k) == 0) return false;
          return true;
        },
        Clock::now() + std::chrono::seconds(30));
    if (!ok) break;
    for (auto& a : acks) {
      a->TakeFirst(k);
      a->EraseBefore(k + 1);
    }
    done = k + 1;
    const double step_s = std::chrono::duration<double>(Clock::now() - s0).count();
    max_step_s = std::max(max_step_s, step_s);
    over_50ms += step_s > 0.05 ? 1 : 0;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  int rc = done == steps ? 0 : 1;
  for (pid_t c : children) {
    int st = 0;
    waitpid(c, &st, 0);
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) rc = 1;
  }
  std::printf("{\"steps\": %llu, \"loop_wall_s\": %.6f, \"steps_per_s\": %.1f, \"us_per_step\": %.1f, "
              "\"max_step_ms\": %.3f, \"steps_over_50ms\": %llu}\n",
              static_cast<unsigned long long>(done), wall, static_cast<double>(done) / wall, 1e6 * wall / static_cast<double>(done),
              1e3 * max_step_s, static_cast<unsigned long long>(over_50ms));
  return rc;
}
