// In-process speed of the full Pathfinder entry, descent and landing, per
// integrator: scenarios/pathfinder.yaml loaded with the project's loader, the
// real three-body vehicle (entry_vehicle = backshell with parachute and RAD
// rockets, heatshield, lander; their aerodynamics models and the 12.7 m
// disk-gap-band parachute) built by ParseDynamicsConfig/FlightDynamics, the
// code the dynamics node runs, and the scenario's atmosphere (glenn+exponential)
// evaluated every step at every free body by env::EvaluateSample, the code the
// environment node runs, on the BodyState the dynamics node would publish
// (MakeBodyState). No DDS traffic: the DDS libraries are linked (the node
// libraries carry them) but no participant is created.
//
// Commands: NOT the state-machine engine. A fixed schedule of the dynamics
// commands at the times the state machines of scenarios/pathfinder_sequence.yaml
// gave them in a reference run (`edl run scenarios/pathfinder.yaml`, RK4,
// 10 ms major step x 10 sub-steps, the dynamics' rows of the run's
// events.csv): parachute deploy, heat-shield separation with the
// backshell aerodynamics switch, RAD rockets on, bridle cut (lander
// separation) and rockets off. The state machine's guards read the radar
// altimeter (instruments service, with noise) and the terrain, which this
// benchmark does not host; with another integrator the vehicle reaches the
// trigger conditions at slightly different times than the schedule says.
// The `set_step 0.005` of the sequence (airbags) is applied to major steps
// longer than 5 ms; at a 1 ms major step it changes nothing.
//
// End: the lander's height above the scenario's terrain sphere (terrain
// radius_km) <= 0, the scenario's end condition. Checked outside the timed
// region: the touchdown time must be within kTouchdownTolerance of the
// reference run's 285.31 s, else the benchmark reports
// an error: it must fly the real entry.
//
//   cmake --build build --target edl_bench_pathfinder -j2
//   build/bin/edl_bench_pathfinder --benchmark_counters_tabular=true --benchmark_repetitions=3
//
// Time is wall time per full entry (UseRealTime), CPU the thread's CPU time;
// rates (steps_per_s, bodies_x_steps_per_s) are per wall second.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "dynamics_node.hpp"
#include "edl/config.hpp"
#include "environment_node.hpp"

namespace {

using edl::dyn::DynamicsCommand;
using Kind = DynamicsCommand::Kind;
using Method = edl::dyn::IntegratorConfig::Method;

constexpr double kReferenceTouchdown = 285.31;  // [s] this tree's reference run (docs/validation.md lists 285.33 s)
constexpr double kTouchdownTolerance = 1.0;     // [s] see the check below
constexpr edl::SimTimeNs kSetStepTime = 277'650'000'000;  // airbags: set_step 0.005, effective step 27765
constexpr edl::SimTimeNs kSetStepDt = 5'000'000;

struct Scheduled {
  edl::SimTimeNs t;  // [ns] step at which the command is executed
  DynamicsCommand command;
};

// The dynamics commands of the reference run, at the step the dynamics
// executed them (the dynamics' rows of its events.csv).
std::vector<Scheduled> Schedule() {
  return {
      {174'190'000'000, {Kind::kDeploy, "main", 0.0, ""}},
      {194'190'000'000, {Kind::kSeparate, "heatshield", 0.0, ""}},
      {194'190'000'000, {Kind::kSwitchModel, "entry_vehicle.aero", 0.0, "backshell"}},
      {280'905'000'000, {Kind::kThrottle, "retro", 1.0, ""}},
      {283'110'000'000, {Kind::kSeparate, "lander", 0.0, ""}},
      {283'110'000'000, {Kind::kThrottle, "retro", 0.0, ""}},
  };
}

struct Scenario {
  edl::config::Document doc;
  edl::dyn::DynamicsConfig dynamics;
  edl::env::EnvironmentConfig environment;
  double terrain_radius{0};
};

const Scenario& Pathfinder() {
  static const Scenario s = [] {
    Scenario out;
    out.doc = edl::config::LoadFile(std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml");
    const edl::config::Node root = edl::config::RootOf(out.doc);
    const auto seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, INT64_MAX));
    out.dynamics = edl::dyn::ParseDynamicsConfig(root);
    out.environment = edl::env::ParseEnvironmentConfig(root, seed);
    out.terrain_radius = root.Child("terrain").Number("radius_km", edl::config::kPositive) * 1e3;
    return out;
  }();
  return s;
}

// The fields of a BodyState that env::EvaluateSample reads (body id and name,
// p_NB_N, v_NB_N, p_PB_P, alt, lat_deg, lon_deg), computed as MakeBodyState
// computes them (ComputeKinematics), without the telemetry-only rest (Euler
// angles, q_PB, composite CoM, mass, gravity): same sample, less work.
edl::msg::BodyState SampleState(const edl::PlanetParams& planet, const edl::dyn::Vehicle& v,
                                const edl::dyn::BodyConfig& b, double ts) {
  const edl::dyn::RigidState st = v.State(b.id);
  const edl::Kinematics kin = edl::ComputeKinematics(st.p_NB_N, st.v_NB_N, ts, planet);
  edl::msg::BodyState s;
  s.body_id(b.id);
  s.body_name(b.name);
  for (int i = 0; i < 3; ++i) {
    s.p_NB_N()[i] = st.p_NB_N[i];
    s.v_NB_N()[i] = st.v_NB_N[i];
    s.p_PB_P()[i] = kin.p_P[i];
  }
  s.alt(kin.alt);
  s.lat_deg(kin.lat * edl::kRadToDeg);
  s.lon_deg(kin.lon * edl::kRadToDeg);
  return s;
}

std::uint32_t IdOf(const edl::dyn::DynamicsConfig& c, const std::string& name) {
  for (const auto& b : c.bodies) {
    if (b.name == name) return b.id;
  }
  throw std::invalid_argument("pathfinder_bench: no body '" + name + "' in scenarios/pathfinder.yaml");
}

struct Flight {
  std::int64_t steps{0}, body_steps{0};
  std::uint64_t rhs{0}, internal{0}, rejected{0};
  double touchdown{0}, v_touchdown{0}, max_g{0};
};

// One entry from the entry interface to the lander's touchdown.
// full_state: the environment's input is the complete BodyState of
// MakeBodyState (what the dynamics node publishes), else SampleState.
Flight Fly(const Scenario& sc, Method method, edl::SimTimeNs dt0, int substeps, bool full_state) {
  edl::dyn::DynamicsConfig cfg = sc.dynamics;
  cfg.integrator.method = method;
  cfg.integrator.substeps = substeps;
  edl::dyn::FlightDynamics fd(cfg);
  const std::vector<Scheduled> schedule = Schedule();
  const std::uint32_t lander = IdOf(cfg, "lander");
  const std::string run_id = "bench";
  std::vector<edl::dyn::AtmosphereInput> atmosphere;
  Flight f;
  edl::SimTimeNs t = 0, dt = dt0;
  std::size_t next = 0;
  std::uint64_t k = 0;
  while (true) {
    if (t >= kSetStepTime && dt > kSetStepDt) dt = kSetStepDt;
    const double ts = edl::ToSeconds(t);
    for (; next < schedule.size() && schedule[next].t <= t; ++next) fd.Execute(schedule[next].command, ts);
    // The environment node's sample at every free body (the dynamics reads
    // the roots' samples only).
    atmosphere.clear();
    for (const std::uint32_t id : fd.vehicle().FreeBodyIds()) {
      const edl::msg::BodyState s = full_state
                                        ? edl::dyn::MakeBodyState(cfg.planet, fd.vehicle(), cfg.bodies[id - 1], k, t, run_id)
                                        : SampleState(cfg.planet, fd.vehicle(), cfg.bodies[id - 1], ts);
      atmosphere.push_back(edl::dyn::AtmosphereInputOf(edl::env::EvaluateSample(sc.environment, s, ts)));
    }
    const std::vector<edl::dyn::BodyLoadsOutput> loads = fd.Step(k, t, dt, atmosphere);
    f.max_g = std::max(f.max_g, loads[0].accel_g);
    const edl::dyn::Effort e = fd.LastEffort();
    f.rhs += e.rhs_evals;
    f.internal += e.internal_steps;
    f.rejected += e.rejected_steps;
    f.body_steps += static_cast<std::int64_t>(atmosphere.size());
    ++f.steps;
    ++k;
    t += dt;
    const edl::dyn::RigidState s = fd.vehicle().State(lander);
    if (s.p_NB_N.norm() - sc.terrain_radius <= 0.0) {
      const edl::Vec3 w(0.0, 0.0, cfg.planet.rotation_rate);
      f.touchdown = edl::ToSeconds(t);
      f.v_touchdown = (s.v_NB_N - w.cross(s.p_NB_N)).norm();
      return f;
    }
    if (t > 600'000'000'000) throw std::runtime_error("pathfinder_bench: no touchdown by 600 s");
  }
}

// range(0) = method, range(1) = major step [us], range(2) = sub-steps,
// range(3) = 1: the environment samples the full BodyState (MakeBodyState),
// 0: SampleState.
void BM_PathfinderEntry(benchmark::State& state) {
  const auto method = static_cast<Method>(state.range(0));
  const edl::SimTimeNs dt = state.range(1) * 1000;
  const int substeps = static_cast<int>(state.range(2));
  const bool full_state = state.range(3) != 0;
  const Scenario& sc = Pathfinder();
  Flight f;
  std::int64_t steps = 0, body_steps = 0;
  for (auto _ : state) {
    f = Fly(sc, method, dt, substeps, full_state);
    steps += f.steps;
    body_steps += f.body_steps;
  }
  // The check that this is the real entry (outside the timed region): the
  // schedule is fixed in time, so only the integration error and the
  // sampling of the atmosphere (once per major step) move the touchdown.
  if (std::abs(f.touchdown - kReferenceTouchdown) > kTouchdownTolerance) {
    state.SkipWithError(("touchdown at " + std::to_string(f.touchdown) + " s, reference 285.31 s").c_str());
    return;
  }
  state.counters["steps"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["bodies_x_steps_per_s"] =
      benchmark::Counter(static_cast<double>(body_steps), benchmark::Counter::kIsRate);
  state.counters["rhs_per_step"] = static_cast<double>(f.rhs) / static_cast<double>(f.steps);
  state.counters["internal_per_step"] = static_cast<double>(f.internal) / static_cast<double>(f.steps);
  state.counters["rejected"] = static_cast<double>(f.rejected);
  state.counters["touchdown_s"] = f.touchdown;
  state.counters["v_td_mps"] = f.v_touchdown;
  state.counters["peak_g"] = f.max_g;
  char v_td[32];
  std::snprintf(v_td, sizeof v_td, "%.9f", f.v_touchdown);
  state.SetLabel(std::string(edl::dyn::MethodName(method)) + (full_state ? " full-state" : "") + " v_td " + v_td);
}

constexpr auto kRk4 = static_cast<std::int64_t>(Method::kRk4);
constexpr auto kRk8 = static_cast<std::int64_t>(Method::kRk8);
constexpr auto kAdams = static_cast<std::int64_t>(Method::kCvodeAdams);
constexpr auto kBdf = static_cast<std::int64_t>(Method::kCvodeBdf);
constexpr auto kErk = static_cast<std::int64_t>(Method::kArkodeErk);

// 1 ms integration step: 1 ms major step x 1 for every method; RK4 also as
// the scenario flies it (10 ms x 10 sub-steps, 5 ms x 10 after set_step),
// which reproduces the reference run's touchdown to the step.
BENCHMARK(BM_PathfinderEntry)
    ->Args({kRk4, 1000, 1, 1})
    ->Args({kRk4, 1000, 1, 0})
    ->Args({kRk4, 10000, 10, 1})
    ->Args({kRk4, 10000, 10, 0})
    ->Args({kRk8, 1000, 1, 0})
    ->Args({kAdams, 1000, 1, 0})
    ->Args({kBdf, 1000, 1, 0})
    ->Args({kErk, 1000, 1, 0})
    // Not a 1 ms step: SUNDIALS at a 10 ms major step (their own internal
    // step inside it), RK8 at 10 ms x 10 sub-steps.
    ->Args({kRk8, 10000, 10, 0})
    ->Args({kAdams, 10000, 1, 0})
    ->Args({kBdf, 10000, 1, 0})
    ->Args({kErk, 10000, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
