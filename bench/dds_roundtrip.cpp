// The floor for the lockstep: round trip of a small reliable sample between
// two processes over the same QoS profile the step protocol uses. The parent
// writes a Tick, the child echoes it as a StepAck; median and percentiles of
// N round trips are printed as JSON.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "edl/dds.hpp"
#include "edl_idl/run.h"
#include "edl_idl/runPubSubTypes.h"

using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int domain = argc > 1 ? std::atoi(argv[1]) : 200;
  const int n = argc > 2 ? std::atoi(argv[2]) : 5000;
  const pid_t child = fork();
  if (child == 0) {
    edl::dds::Participant p(domain, "bench-echo");
    edl::dds::StepInbox<edl::msg::Tick, edl::msg::TickPubSubType> in(p, "bench/ping", edl::qos::kStepReader, "bench");
    edl::dds::Writer<edl::msg::StepAck, edl::msg::StepAckPubSubType> out(p, "bench/pong", edl::qos::kStepWriter);
    edl::dds::Waiter w;
    w.AddInbox(in);
    for (int k = 0; k < n + 100; ++k) {
      const auto step = static_cast<std::uint64_t>(k);
      if (!w.WaitUntil([&] { return in.CountAt(step) > 0; }, Clock::now() + std::chrono::seconds(20))) return 1;
      edl::msg::StepAck a;
      a.run_id("bench");
      a.step(step);
      out.Write(a);
      in.EraseBefore(step + 1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    return 0;
  }
  edl::dds::Participant p(domain, "bench-ping");
  edl::dds::Writer<edl::msg::Tick, edl::msg::TickPubSubType> out(p, "bench/ping", edl::qos::kStepWriter);
  edl::dds::StepInbox<edl::msg::StepAck, edl::msg::StepAckPubSubType> in(p, "bench/pong", edl::qos::kStepReader, "bench");
  edl::dds::Waiter w;
  w.AddInbox(in);
  const auto t0 = Clock::now();
  while ((out.Matched() < 1 || in.reader().Matched() < 1) && Clock::now() - t0 < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<double> rtt;
  for (int k = 0; k < n + 100; ++k) {
    const auto step = static_cast<std::uint64_t>(k);
    edl::msg::Tick t;
    t.run_id("bench");
    t.step(step);
    const auto s = Clock::now();
    out.Write(t);
    if (!w.WaitUntil([&] { return in.CountAt(step) > 0; }, Clock::now() + std::chrono::seconds(20))) {
      std::fprintf(stderr, "timeout at %d\n", k);
      return 1;
    }
    if (k >= 100) rtt.push_back(std::chrono::duration<double, std::micro>(Clock::now() - s).count());
    in.EraseBefore(step + 1);
  }
  int st = 0;
  waitpid(child, &st, 0);
  std::sort(rtt.begin(), rtt.end());
  auto pct = [&](double q) { return rtt[static_cast<std::size_t>(q * static_cast<double>(rtt.size() - 1))]; };
  std::printf("{\"round_trips\": %zu, \"median_us\": %.1f, \"p10_us\": %.1f, \"p90_us\": %.1f, \"p99_us\": %.1f}\n",
              rtt.size(), pct(0.5), pct(0.1), pct(0.9), pct(0.99));
  return 0;
}
