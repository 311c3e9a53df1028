// Small facts about this process and host, shared by the nodes, the
// orchestrator and the CLI.
#pragma once

#include <filesystem>
#include <string>

namespace edl {

// This host's name ("unknown" if it cannot be read).
std::string HostName();
// Folder of the running executable (/proc/self/exe), or the working directory.
std::filesystem::path ExecutableDir();

// Real-time scheduling for a paced run: SCHED_FIFO at `priority` for every
// thread of the process (the DDS threads included; threads created later
// inherit it) and mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT: every page
// stays in memory once touched), each where permitted.
// Called when the run starts stepping, not at start-up, so the heavy work of
// a start-up (terrain generation, parsing, discovery) does not take a CPU
// from the host's other processes at real-time priority. Nothing is fatal:
// what could not be done is said in `detail` ("SCHED_FIFO 20, memory locked"
// / "SCHED_FIFO not permitted (Operation not permitted), ..."). Under a
// sanitizer the memory is not locked (its shadow memory is terabytes of
// reserved address space).
struct RealtimeResult {
  bool fifo{false};
  bool locked{false};
  std::string detail;
};
RealtimeResult ApplyRealtime(int priority);
// Back to SCHED_OTHER for every thread of the process (a paced run that has
// fallen behind and would otherwise hold a CPU at real-time priority).
void DropRealtime();

// The environment variable `edl run` sets for its service processes in a
// paced run: the SCHED_FIFO priority they apply at start-up.
inline constexpr char kRealtimeEnv[] = "EDL_REALTIME_PRIORITY";

}  // namespace edl
