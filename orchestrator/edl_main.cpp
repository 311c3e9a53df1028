// edl: the command-line front end. `edl run` validates a scenario, starts the
// five services and the orchestrator on this host (or hosts them all on
// threads of this process with --single-process), supervises them and prints
// the event timeline. `edl validate` only checks a scenario.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <sys/mman.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "dynamics_node.hpp"
#include "edl/config.hpp"
#include "edl/domain.hpp"
#include "edl/sys.hpp"
#include "edl/terrain/patch_buffer.hpp"
#include "edl/topics.hpp"
#include "environment_node.hpp"
#include "instruments_node.hpp"
#include "orchestrator.hpp"
#include "scenario_check.hpp"
#include "statemachine_node.hpp"
#include "terrain_node.hpp"

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void OnSignal(int) { g_interrupted = 1; }


std::string UtcStamp() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

// Starts exe with args, its output to out_file. With a wrapper (the words of
// `edl run --launch SERVICE=WRAPPER`, e.g. {"ssh", "hostb"} or {"ip", "netns",
// "exec", "nsb"}), runs WRAPPER exe args instead, found on PATH.
pid_t Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& out_file,
            const std::vector<std::string>& wrapper = {}) {
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    // Child: its own output file, default signal dispositions, exec.
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    FILE* f = std::fopen(out_file.c_str(), "w");
    if (f != nullptr) {
      ::dup2(fileno(f), 1);
      ::dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    for (const auto& w : wrapper) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (wrapper.empty()) {
      ::execv(exe.c_str(), argv.data());
    } else {
      ::execvp(wrapper.front().c_str(), argv.data());
    }
    std::fprintf(stderr, "cannot execute %s\n", wrapper.empty() ? exe.c_str() : wrapper.front().c_str());
    ::_exit(127);
  }
  return pid;
}

// The terrain server's shared-memory patch segment of the run: its writer
// unlinks it when it exits normally; a terrain service that was killed cannot,
// so the supervisor removes it once every process of the run has ended.
void RemoveRunSegments(const std::string& run_id) {
  const std::string seg = edl::terrain::PatchSegmentName(run_id);
  if (::shm_unlink(seg.c_str()) == 0) std::cerr << "edl: removed the stale shared-memory segment " << seg << "\n";
}

std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by signal ") + std::to_string(WTERMSIG(status));
  return "ended";
}

int PrintSummary(const fs::path& out) {
  const fs::path p = out / "summary.json";
  if (!fs::exists(p)) {
    std::cerr << "edl: no summary was written (" << p << ")\n";
    return 1;
  }
  nlohmann::json j;
  std::ifstream(p) >> j;
  std::cout << "event timeline:\n";
  for (const auto& e : j["events"]) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "  %10.3f s  ", e["t_s"].get<double>());
    std::cout << buf << e["source"].get<std::string>() << ": " << e["name"].get<std::string>();
    const std::string d = e["detail"].get<std::string>();
    if (!d.empty()) std::cout << " (" << d << ")";
    std::cout << "\n";
  }
  std::printf("steps %llu, simulated %.3f s in %.3f s wall, overruns %llu\n",
              static_cast<unsigned long long>(j["steps"].get<std::uint64_t>()), j["simulated_s"].get<double>(),
              j["wall_s"].get<double>(), static_cast<unsigned long long>(j["overruns"].get<std::uint64_t>()));
  std::printf("peak deceleration %.2f g at %.2f s, peak dynamic pressure %.1f Pa at %.2f s\n",
              j["peak_deceleration_g"].get<double>(), j["peak_deceleration_t_s"].get<double>(),
              j["peak_dynamic_pressure_pa"].get<double>(), j["peak_dynamic_pressure_t_s"].get<double>());
  const std::string status = j["status"].get<std::string>();
  std::cout << "status: " << status;
  if (status != "ok") std::cout << ": " << j["error"].get<std::string>();
  std::cout << "\noutputs: " << out.string() << "\n";
  std::cout.flush();
  return status == "ok" ? 0 : 1;
}

struct RunArgs {
  std::string scenario;
  std::string out;
  double rate{-1.0};
  bool single_process{false};
  int domain{-1};
  std::vector<std::string> overrides;
  std::vector<std::string> launch;  // SERVICE=WRAPPER
};

// `--launch SERVICE=WRAPPER` entries, checked: a stepped service's name and a
// non-empty wrapper, split at spaces. Throws std::invalid_argument naming the
// entry.
std::map<std::string, std::vector<std::string>> ParseLaunch(const std::vector<std::string>& entries) {
  std::map<std::string, std::vector<std::string>> out;
  for (const std::string& e : entries) {
    const auto eq = e.find('=');
    const std::string name = e.substr(0, eq);
    bool known = false;
    for (edl::Service s : edl::kSteppedServices) known = known || edl::ServiceName(s) == name;
    if (eq == std::string::npos || !known) {
      throw std::invalid_argument("--launch '" + e +
                                  "': expected SERVICE=WRAPPER with SERVICE one of dynamics, environment, terrain, "
                                  "instruments, statemachine");
    }
    std::vector<std::string> words;
    std::istringstream in(e.substr(eq + 1));
    for (std::string w; in >> w;) words.push_back(w);
    if (words.empty()) throw std::invalid_argument("--launch '" + e + "': the wrapper command is empty");
    if (!out.emplace(name, words).second) throw std::invalid_argument("--launch: " + name + " given twice");
  }
  return out;
}

int RunScenario(const RunArgs& a) {
  // 1. Validate everything before anything starts.
  edl::config::Document doc;
  edl::orch::RunParams params;
  std::map<std::string, std::vector<std::string>> launch;
  try {
    launch = ParseLaunch(a.launch);
    if (!launch.empty() && a.single_process) throw std::invalid_argument("--launch needs separate processes, not --single-process");
  } catch (const std::invalid_argument& e) {
    std::cerr << "edl: " << e.what() << "\n";
    return 2;
  }
  try {
    doc = edl::config::LoadFile(a.scenario);
    edl::config::ApplyOverrides(doc, a.overrides);
    params = edl::orch::ValidateScenario(doc);
  } catch (const edl::config::ConfigError& e) {
    std::cerr << "edl: invalid scenario: " << e.what() << "\n";
    return 2;
  }
  // 2. A domain no other run on this host uses (or the one asked for).
  std::optional<edl::DomainLease> lease;
  try {
    lease.emplace(a.domain >= 0 ? edl::DomainLease::AcquireExactly(a.domain) : edl::DomainLease::AcquireFree());
  } catch (const std::exception& e) {
    std::cerr << "edl: " << e.what() << "\n";
    return 2;
  }
  const std::string run_id = params.name + "-" + UtcStamp() + "-" + std::to_string(::getpid());
  const fs::path out = a.out.empty() ? fs::path("runs") / run_id : fs::path(a.out);
  {
    std::error_code ec;
    fs::create_directories(out / "logs", ec);
    if (ec) {
      std::cerr << "edl: cannot create the output folder '" << (out / "logs").string() << "': " << ec.message()
                << "\n";
      return 2;
    }
    fs::remove(out / "summary.json", ec);
    fs::remove(out / "lost", ec);
  }
  const std::string resolved = edl::config::Emit(doc);
  { std::ofstream(out / "scenario.yaml") << "# resolved from " << a.scenario << "\n" << resolved; }
  std::cout << "edl: run " << run_id << " on DDS domain " << lease->id() << " ("
            << (a.single_process ? "single process" : "six processes") << "), outputs in " << out.string() << std::endl;

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (a.single_process) {
    edl::NodeOptions no;
    no.domain_id = lease->id();
    no.run_id = run_id;
    std::vector<std::unique_ptr<edl::ServiceNode>> nodes;
    auto with_log = [&](const char* name) {
      edl::NodeOptions o = no;
      o.log_file = (out / "logs" / (std::string(name) + ".log")).string();
      o.out_dir = out.string();
      o.startup_timeout_s = params.startup_timeout_s;
      return o;
    };
    try {
      nodes.push_back(std::make_unique<edl::dyn::DynamicsNode>(with_log("dynamics")));
      nodes.push_back(std::make_unique<edl::env::EnvironmentNode>(with_log("environment")));
      nodes.push_back(std::make_unique<edl::terrain::TerrainNode>(with_log("terrain")));
      nodes.push_back(std::make_unique<edl::instruments::InstrumentsNode>(with_log("instruments")));
      nodes.push_back(std::make_unique<edl::sm::StatemachineNode>(with_log("statemachine")));
    } catch (const std::exception& e) {
      std::cerr << "edl: " << e.what() << "\n";
      return 1;
    }
    edl::orch::OrchestratorOptions oo;
    oo.domain_id = lease->id();
    oo.run_id = run_id;
    oo.out_dir = out.string();
    oo.scenario_yaml = resolved;
    oo.scenario_path = (out / "scenario.yaml").string();
    oo.rate = a.rate;
    oo.log_file = (out / "logs" / "orchestrator.log").string();
    edl::orch::Orchestrator orch(oo);
    std::vector<std::thread> threads;
    std::vector<std::atomic<int>> codes(nodes.size());
    std::vector<std::atomic<bool>> finished(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      finished[i] = false;
      threads.emplace_back([&, i] {
        codes[i] = nodes[i]->Run();
        finished[i] = true;
      });
    }
    std::atomic<bool> orch_done{false};
    std::thread watcher([&] {
      std::vector<bool> reported(nodes.size(), false);
      while (!orch_done) {
        if (g_interrupted) orch.RequestStop();
        for (std::size_t i = 0; i < nodes.size(); ++i) {
          if (finished[i] && !reported[i]) {
            reported[i] = true;
            orch.ReportLost(std::string(edl::ServiceName(nodes[i]->service())), "its thread ended");
          }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    orch.Run();
    orch_done = true;
    watcher.join();
    for (auto& n : nodes) n->RequestStop();
    for (auto& t : threads) t.join();
    RemoveRunSegments(run_id);
    return PrintSummary(out);
  }

  // Multi-process: five services and the orchestrator, supervised here.
  const fs::path bin = edl::ExecutableDir();
  std::map<pid_t, std::string> children;
  const std::vector<std::string> common = {"--domain", std::to_string(lease->id()), "--run-id", run_id,
                                           "--startup-timeout", std::to_string(params.startup_timeout_s)};
  pid_t orch_pid = -1;
  try {
    for (edl::Service s : edl::kSteppedServices) {
      const std::string name(edl::ServiceName(s));
      std::vector<std::string> args = common;
      args.push_back("--log");
      args.push_back((out / "logs" / (name + ".log")).string());
      args.push_back("--out");
      args.push_back(out.string());
      const auto w = launch.find(name);
      children[Spawn((bin / ("edl-" + name)).string(), args, (out / "logs" / (name + ".out")).string(),
                     w == launch.end() ? std::vector<std::string>{} : w->second)] = name;
    }
    std::vector<std::string> oargs = {"--domain", std::to_string(lease->id()), "--run-id", run_id,
                                      "--out", out.string(), "--scenario", (out / "scenario.yaml").string(),
                                      "--log", (out / "logs" / "orchestrator.log").string()};
    if (a.rate >= 0) {
      oargs.push_back("--rate");
      oargs.push_back(std::to_string(a.rate));
    }
    orch_pid = Spawn((bin / "edl-orchestrator").string(), oargs, (out / "logs" / "orchestrator.out").string());
  } catch (const std::exception& e) {
    std::cerr << "edl: " << e.what() << "\n";
    for (auto& [pid, n] : children) ::kill(pid, SIGKILL);
    return 1;
  }
  bool orch_running = true;
  bool forwarded_interrupt = false;
  while (orch_running) {
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, WNOHANG);
    if (pid == orch_pid) {
      orch_running = false;
    } else if (pid > 0) {
      const std::string name = children[pid];
      children.erase(pid);
      std::ofstream(out / "lost", std::ios::app) << name << " process " << pid << " " << DescribeExit(st) << "\n";
      ::kill(orch_pid, SIGUSR1);
    } else {
      if (g_interrupted && !forwarded_interrupt) {
        ::kill(orch_pid, SIGTERM);
        forwarded_interrupt = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // Services exit on RUN_STOP/RUN_ABORT; give them 3 s, then insist.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  bool termed = false;
  while (!children.empty()) {
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, WNOHANG);
    if (pid > 0) {
      children.erase(pid);
      continue;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      for (auto& [p, n] : children) ::kill(p, termed ? SIGKILL : SIGTERM);
      if (termed) break;
      termed = true;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  while (::waitpid(-1, nullptr, WNOHANG) > 0) {
  }
  RemoveRunSegments(run_id);
  return PrintSummary(out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"edl: distributed Entry, Descent and Landing simulator"};
  app.require_subcommand(1);
  RunArgs ra;
  auto* run = app.add_subcommand("run", "run a scenario");
  run->add_option("scenario", ra.scenario, "scenario YAML file")->required();
  run->add_option("--out", ra.out, "output folder (default runs/<run id>)");
  run->add_option("--rate", ra.rate, "0 = as fast as possible, R = paced at R x real time (default: the scenario's run.rate)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--single-process", ra.single_process, "host every node on threads of this process");
  run->add_option("--domain", ra.domain, "DDS domain id (default: a free one)")->check(CLI::Range(0, 232));
  run->add_option("--set", ra.overrides, "override a scenario value: key.path=value (repeatable)");
  run->add_option("--launch", ra.launch,
                  "start a service through a wrapper command, SERVICE=WRAPPER (repeatable), e.g. "
                  "'instruments=ssh hostb' or 'instruments=ip netns exec nsb'; see orchestrator/README.md");
  std::string vscenario;
  std::vector<std::string> voverrides;
  auto* validate = app.add_subcommand("validate", "check a scenario without running it");
  validate->add_option("scenario", vscenario, "scenario YAML file")->required();
  validate->add_option("--set", voverrides, "override a scenario value: key.path=value (repeatable)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (*run) return RunScenario(ra);
  try {
    auto doc = edl::config::LoadFile(vscenario);
    edl::config::ApplyOverrides(doc, voverrides);
    const auto p = edl::orch::ValidateScenario(doc);
    std::cout << vscenario << ": ok (" << p.name << ", " << p.bodies.size() << " bodies)\n";
    return 0;
  } catch (const edl::config::ConfigError& e) {
    std::cerr << "edl: invalid scenario: " << e.what() << "\n";
    return 2;
  }
}
