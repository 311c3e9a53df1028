#include "statemachine_node.hpp"

#include <limits>
#include <set>

namespace edl::sm {
namespace {

const char* const kBodyVars[] = {"alt_m", "agl_m", "v_rel_mps", "fpa_deg", "lat_deg", "lon_deg",
                                 "mach",  "qbar_pa", "density_kgpm3", "accel_g"};
constexpr std::size_t kBodyVarCount = sizeof(kBodyVars) / sizeof(kBodyVars[0]);

// Commands a state machine may send in this version, and who executes them.
struct CommandSpec {
  const char* name;
  msg::CommandKind kind;
  Service target;
};
const CommandSpec kCommands[] = {
    {"deploy", msg::CMD_DEPLOY, Service::kDynamics},
    {"enable", msg::CMD_ENABLE, Service::kInstruments},
    {"disable", msg::CMD_DISABLE, Service::kInstruments},
};

std::vector<Action> ParseActions(const config::Node& parent, const std::string& key) {
  std::vector<Action> out;
  for (const config::Node& a : parent.OptionalSequence(key)) {
    Action act;
    int kinds = 0;
    if (a.Has("command")) {
      ++kinds;
      act.kind = Action::kCommand;
      act.command = a.String("command");
      bool known = false;
      for (const auto& c : kCommands) known = known || act.command == c.name;
      if (!known) a.FailKey("command", "'" + act.command + "' is not a command this version executes (deploy, enable, disable)");
      act.target = a.String("target");
      act.value = a.Number("value", 0.0);
    }
    if (a.Has("set_flag")) { ++kinds; act.kind = Action::kSetFlag; act.target = a.String("set_flag"); }
    if (a.Has("clear_flag")) { ++kinds; act.kind = Action::kClearFlag; act.target = a.String("clear_flag"); }
    if (a.Has("start_timer")) { ++kinds; act.kind = Action::kStartTimer; act.target = a.String("start_timer"); }
    if (a.Has("log")) { ++kinds; act.kind = Action::kLogEvent; act.text = a.String("log"); }
    if (a.Has("end_run")) { ++kinds; act.kind = Action::kEndRun; act.text = a.String("end_run"); }
    if (kinds != 1) a.Fail("an action has exactly one of: command, set_flag, clear_flag, start_timer, log, end_run");
    a.Finish();
    out.push_back(act);
  }
  return out;
}

}  // namespace

StatemachineConfig ParseStatemachineConfig(const config::Node& root) {
  StatemachineConfig cfg;
  cfg.bodies = ListBodies(root);
  if (auto inst = root.OptionalChild("instruments")) {
    for (const config::Node& a : inst->OptionalSequence("altimeters")) cfg.altimeters.push_back(a.String("name"));
  }
  for (const char* v : kBodyVars) cfg.telemetry_names.emplace_back(v);
  for (const auto& b : cfg.bodies) {
    for (const char* v : kBodyVars) cfg.telemetry_names.push_back(b.name + "." + v);
  }
  for (const auto& a : cfg.altimeters) {
    cfg.telemetry_names.push_back(a + ".range_m");
    cfg.telemetry_names.push_back(a + ".valid");
  }
  const config::Node sm = root.Child("statemachine");
  for (const config::Node& m : sm.Sequence("machines")) {
    MachineConfig mc;
    mc.name = m.String("name");
    mc.initial = m.String("initial");
    for (const config::Node& s : m.Sequence("states")) {
      State st;
      st.name = s.String("name");
      st.terminal = s.Bool("terminal", false);
      st.on_entry = ParseActions(s, "on_entry");
      st.during = ParseActions(s, "during");
      st.on_exit = ParseActions(s, "on_exit");
      for (const config::Node& tr : s.OptionalSequence("transitions")) {
        Transition t;
        t.to = tr.String("to");
        t.guard = tr.String("guard", "");
        t.actions = ParseActions(tr, "actions");
        tr.Finish();
        st.transitions.push_back(t);
      }
      s.Finish();
      mc.states.push_back(std::move(st));
    }
    m.Finish();
    cfg.machines.push_back(std::move(mc));
  }
  try {
    Engine trial(cfg.machines, cfg.telemetry_names);
  } catch (const EngineError& e) {
    sm.Fail(e.what());
  }
  sm.Finish();
  return cfg;
}

void StatemachineNode::Configure(const config::Node& scenario, std::uint64_t /*seed*/) {
  config_ = ParseStatemachineConfig(scenario);
  engine_ = std::make_unique<Engine>(config_.machines, config_.telemetry_names);
  telemetry_.assign(config_.telemetry_names.size(), 0.0);
  status_writer_ = MakeWriter<msg::MachineStatus, msg::MachineStatusPubSubType>(topics::kMachineStatus, qos::kStepWriter,
                                                                                SubscriberCount(topics::kMachineStatus));
  log().info("{} machine(s), {} telemetry names", config_.machines.size(), config_.telemetry_names.size());
}

bool StatemachineNode::Step(std::uint64_t k, SimTimeNs t, SimTimeNs /*dt*/) {
  const std::size_t nb = config_.bodies.size();
  const std::size_t na = config_.altimeters.size();
  const msg::Tick& tick = CurrentTick();
  if (k > 0 && (tick.prev_atmosphere().size() != nb || tick.prev_terrain().size() != nb ||
                tick.prev_loads().size() != nb || tick.prev_altimeters().size() != na)) {
    throw std::runtime_error("the tick does not carry the outputs of the previous step");
  }
  // Step k-1 values are unknown at step 0: NaN, so a comparison on them is false.
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  auto set_body = [&](std::size_t body_index, std::size_t var, double value) {
    telemetry_[kBodyVarCount * (body_index + 1) + var] = value;
    if (body_index == 0) telemetry_[var] = value;
  };
  for (std::size_t i = 0; i < nb; ++i) {
    const std::uint32_t id = config_.bodies[i].id;
    for (const auto& s : Bodies()) {
      if (s.body_id() != id) continue;
      set_body(i, 0, s.alt());
      set_body(i, 2, s.v_rel());
      set_body(i, 3, s.fpa_deg());
      set_body(i, 4, s.lat_deg());
      set_body(i, 5, s.lon_deg());
    }
    for (std::size_t v : {1, 6, 7, 8, 9}) set_body(i, v, unknown);
    for (const auto& h : tick.prev_terrain()) {
      // Height above terrain of step k: the state of k over the terrain height of k-1.
      if (h.body_id() == id) set_body(i, 1, telemetry_[kBodyVarCount * (i + 1)] - h.height());
    }
    for (const auto& a : tick.prev_atmosphere()) {
      if (a.body_id() != id) continue;
      set_body(i, 6, a.mach());
      set_body(i, 7, a.qbar());
      set_body(i, 8, a.density());
    }
    for (const auto& l : tick.prev_loads()) {
      if (l.body_id() == id) set_body(i, 9, l.accel_g());
    }
  }
  const std::size_t base = kBodyVarCount * (nb + 1);
  for (std::size_t j = 0; j < na; ++j) {
    telemetry_[base + 2 * j] = unknown;
    telemetry_[base + 2 * j + 1] = 0.0;
    for (const auto& m : tick.prev_altimeters()) {
      if (m.instrument_name() != config_.altimeters[j]) continue;
      telemetry_[base + 2 * j] = m.valid() ? m.range() : unknown;
      telemetry_[base + 2 * j + 1] = m.valid() ? 1.0 : 0.0;
    }
  }
  const StepResult r = engine_->Step(k, ToSeconds(t), telemetry_);
  for (const Command& c : r.commands) {
    msg::Command out;
    for (const auto& spec : kCommands) {
      if (c.command == spec.name) {
        out.kind(spec.kind);
        out.target(static_cast<std::uint8_t>(spec.target));
      }
    }
    out.target_name(c.target);
    out.value(c.value);
    out.text(c.machine);
    PublishCommand(out);
  }
  for (const Event& e : r.events) {
    if (e.kind == Event::kTransition) {
      PublishEvent(k, t, e.machine + ":" + e.to, e.from + " -> " + e.to + (e.text.empty() ? "" : " [" + e.text + "]"));
    } else {
      PublishEvent(k, t, e.machine + ":log", e.text);
    }
  }
  // Machine status on change only (and at step 0): a visualiser keeps the
  // last one (transient-free, keyed by machine).
  std::uint32_t mid = 0;
  if (last_states_.size() != r.machines.size()) last_states_.assign(r.machines.size(), "");
  for (const auto& m : r.machines) {
    if (last_states_[mid] == m.state) {
      ++mid;
      continue;
    }
    last_states_[mid] = m.state;
    msg::MachineStatus st;
    st.run_id(run_id());
    st.step(k);
    st.t_ns(t);
    st.machine_id(mid++);
    st.machine(m.machine);
    st.state(m.state);
    st.time_in_state(m.time_in_state);
    st.terminal(m.stopped);
    status_writer_->Write(st);
    Ack().machines().push_back(st);
  }
  if (r.end_run_requested) log().info("end of run requested: {}", r.end_run_reason);
  return r.end_run_requested;
}

}  // namespace edl::sm
