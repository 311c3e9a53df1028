#include "statemachine_node.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>

namespace edl::sm {
namespace {

const char* const kBodyVars[] = {"alt_m", "agl_m", "v_rel_mps", "fpa_deg", "lat_deg", "lon_deg",
                                 "mach",  "qbar_pa", "density_kgpm3", "accel_g"};
constexpr std::size_t kBodyVarCount = sizeof(kBodyVars) / sizeof(kBodyVars[0]);

// Commands a state machine may send, and who executes them.
struct CommandSpec {
  const char* name;
  msg::CommandKind kind;
  Service service;
};
const CommandSpec kCommands[] = {
    {"deploy", msg::CMD_DEPLOY, Service::kDynamics},
    {"separate", msg::CMD_SEPARATE, Service::kDynamics},
    {"throttle", msg::CMD_THROTTLE, Service::kDynamics},
    {"set_step", msg::CMD_SET_STEP, Service::kOrchestrator},
    {"switch_model", msg::CMD_SWITCH_MODEL, Service::kDynamics},
    {"enable", msg::CMD_ENABLE, Service::kInstruments},
    {"disable", msg::CMD_DISABLE, Service::kInstruments},
};
constexpr char kCommandList[] = "deploy, separate, throttle, set_step, switch_model, enable, disable";
// switch_model slots: the atmosphere is the environment's, the rest the dynamics'.
// Model slots: the environment's atmosphere, the dynamics' integrator, and
// per body "<body>.aero" (its aerodynamics model) and "<body>.dof" (3 or 6).
const char* const kModelSlots[] = {"atmosphere", "integrator"};
const char* const kAtmosphereModels[] = {"exponential", "glenn", "glenn+exponential", "us1976", "table"};
bool IsBodySlot(const std::string& target) {
  for (const std::string suffix : {".aero", ".dof"}) {
    if (target.size() > suffix.size() && target.compare(target.size() - suffix.size(), suffix.size(), suffix) == 0) {
      return true;
    }
  }
  return false;
}

bool KnownCommand(const std::string& name) {
  for (const auto& c : kCommands) {
    if (name == c.name) return true;
  }
  return false;
}

template <std::size_t N>
bool OneOf(const std::string& v, const char* const (&list)[N]) {
  for (const char* x : list) {
    if (v == x) return true;
  }
  return false;
}

std::vector<Action> ParseActions(const config::Node& parent, const std::string& key,
                                 const std::vector<std::string>& altimeters) {
  std::vector<Action> out;
  for (const config::Node& a : parent.OptionalSequence(key)) {
    Action act;
    int kinds = 0;
    if (a.Has("command")) {
      ++kinds;
      act.kind = Action::kCommand;
      act.command = a.String("command");
      if (!KnownCommand(act.command)) {
        a.FailKey("command", "'" + act.command + "' is not a command (one of: " + kCommandList + ")");
      }
      if (act.command == "set_step") {
        // [s] the new major step, from the step after the one issuing it.
        act.target = a.String("target", "");
        act.value = a.Number("value", {kMinStepS, kMaxStepS, false, false});
      } else if (act.command == "throttle") {
        act.target = a.String("target");
        act.value = a.Number("value", {0.0, 1.0, false, false});
      } else if (act.command == "switch_model") {
        act.target = a.String("target");
        if (!OneOf(act.target, kModelSlots) && !IsBodySlot(act.target)) {
          a.FailKey("target", "'" + act.target + "' is not a model slot (atmosphere, integrator, <body>.aero, <body>.dof)");
        }
        act.text = a.String("model");
        if (act.text.empty()) a.FailKey("model", "empty model name");
        if (act.target == "atmosphere" && !OneOf(act.text, kAtmosphereModels)) {
          a.FailKey("model", "'" + act.text + "' is not an atmosphere model (exponential, glenn, glenn+exponential, us1976, table)");
        }
      } else {
        act.target = a.String("target");
        if (act.target.empty()) a.FailKey("target", "empty target");
        act.value = a.Number("value", 0.0);
        if ((act.command == "enable" || act.command == "disable") &&
            std::find(altimeters.begin(), altimeters.end(), act.target) == altimeters.end()) {
          a.FailKey("target", "'" + act.target + "' is not an instrument of this scenario");
        }
      }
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

// A CSV field: quoted, inner quotes doubled.
std::string Csv(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

std::string DescribeCommand(const Command& c) {
  std::string d = c.command;
  if (!c.target.empty()) d += " " + c.target;
  if (c.command == "set_step" || c.command == "throttle" || c.value != 0.0) d += " value=" + Num(c.value);
  if (!c.text.empty()) d += " model=" + c.text;
  return d;
}

}  // namespace

CommandRoute RouteCommand(const std::string& name, const std::string& target) {
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    CommandRoute r{c.kind, c.service};
    if (r.kind == msg::CMD_SWITCH_MODEL && target == "atmosphere") r.service = Service::kEnvironment;
    return r;
  }
  throw std::invalid_argument("RouteCommand: '" + name + "' is not a command (one of: " + kCommandList + ")");
}

bool IsLogOnly(const StatemachineConfig& config, const std::string& command, const std::string& target) {
  for (const std::string& l : config.log_only_commands) {
    if (l == command || l == command + ":" + target) return true;
  }
  return false;
}

std::string DescribeActive(const std::vector<MachineStatus>& machines) {
  std::string out;
  for (const auto& m : machines) {
    if (!out.empty()) out += ';';
    out += m.machine + "=" + m.state;
  }
  return out;
}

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
  cfg.picture = sm.Bool("picture", true);
  for (const config::Node& l : sm.OptionalSequence("log_only_commands")) {
    const std::string v = l.AsString();
    const std::string kind = v.substr(0, v.find(':'));
    if (!KnownCommand(kind)) l.Fail("'" + kind + "' is not a command (one of: " + std::string(kCommandList) + ")");
    if (v.find(':') != std::string::npos && v.find(':') + 1 == v.size()) l.Fail("empty target after ':'");
    cfg.log_only_commands.push_back(v);
  }
  for (const config::Node& m : sm.Sequence("machines")) {
    MachineConfig mc;
    mc.name = m.String("name");
    mc.initial = m.String("initial");
    // States, depth first; a state with `states` is composite (its
    // substates get it as parent) and names its `initial` substate.
    std::function<void(const config::Node&, const std::string&)> parse_state = [&](const config::Node& s,
                                                                                  const std::string& parent) {
      State st;
      st.name = s.String("name");
      st.parent = parent;
      st.terminal = s.Bool("terminal", false);
      st.on_entry = ParseActions(s, "on_entry", cfg.altimeters);
      st.during = ParseActions(s, "during", cfg.altimeters);
      st.on_exit = ParseActions(s, "on_exit", cfg.altimeters);
      for (const config::Node& tr : s.OptionalSequence("transitions")) {
        Transition t;
        t.to = tr.String("to");
        t.guard = tr.String("guard", "");
        t.actions = ParseActions(tr, "actions", cfg.altimeters);
        tr.Finish();
        st.transitions.push_back(t);
      }
      const std::vector<config::Node> subs = s.OptionalSequence("states");
      if (!subs.empty()) st.initial = s.String("initial");
      const std::string name = st.name;
      mc.states.push_back(std::move(st));
      for (const config::Node& sub : subs) parse_state(sub, name);
      s.Finish();
    };
    for (const config::Node& s : m.Sequence("states")) parse_state(s, "");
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
  if (!out_dir().empty()) {
    const std::string path = out_dir() + "/statemachine_events.csv";
    timeline_.open(path, std::ios::trunc);
    if (!timeline_) throw std::runtime_error("cannot write " + path);
    timeline_ << "step,effective_step,t_s,machine,event,from,to,detail\n";
    if (config_.picture) picture_ = std::make_unique<LivePicture>(out_dir());
  }
  log().info("{} machine(s), {} telemetry names, output folder {}, picture {}", config_.machines.size(),
             config_.telemetry_names.size(), out_dir().empty() ? "none" : out_dir(), picture_ ? "on" : "off");
}

void StatemachineNode::WriteTimeline(const std::string& line) {
  if (timeline_.is_open()) timeline_ << line << '\n';
}

void StatemachineNode::OnStop() {
  if (timeline_.is_open()) timeline_.flush();
  if (!picture_) return;
  picture_->Flush();  // the picture after the last transition is on disk before the node exits
  log().info("picture: {} rendering(s) written, {} coalesced{}", picture_->renders(), picture_->coalesced(),
             picture_->last_error().empty() ? "" : ", last error: " + picture_->last_error());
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
    // A body the tick does not carry has unknown (NaN) values, never stale ones.
    for (std::size_t v : {0, 2, 3, 4, 5}) set_body(i, v, unknown);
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
  const double ts = ToSeconds(t);
  const StepResult r = engine_->Step(k, ts, telemetry_);
  bool transitioned = false;
  // Events in execution order; a command's event carries both step numbers.
  for (const Event& e : r.events) {
    if (e.kind == Event::kTransition) {
      transitioned = true;
      const std::string detail = e.from + " -> " + e.to + (e.text.empty() ? "" : " [" + e.text + "]");
      PublishEvent(k, t, e.machine + ":" + e.to, detail);
      WriteTimeline(std::to_string(k) + ",," + Num(ts) + "," + e.machine + ",transition," + Csv(e.from) + "," +
                    Csv(e.to) + "," + Csv(e.text));
    } else {
      PublishEvent(k, t, e.machine + ":log", e.text);
      WriteTimeline(std::to_string(k) + ",," + Num(ts) + "," + e.machine + ",log," + Csv(e.from) + "," + Csv(e.to) +
                    "," + Csv(e.text));
    }
  }
  for (const Command& c : r.commands) {
    const CommandRoute route = RouteCommand(c.command, c.target);
    const bool log_only = IsLogOnly(config_, c.command, c.target);
    const std::string what = DescribeCommand(c);
    const std::string steps = "issued step " + std::to_string(c.issued_step) + ", effective step " +
                              std::to_string(c.effective_step);
    if (!log_only) {
      msg::Command out;
      out.kind(route.kind);
      out.target(static_cast<std::uint8_t>(route.service));
      out.target_name(c.target);
      out.value(c.value);
      // The model for switch_model (idl/command.idl); otherwise the issuing machine.
      out.text(route.kind == msg::CMD_SWITCH_MODEL ? c.text : c.machine);
      PublishCommand(out);
    }
    PublishEvent(k, t, c.machine + (log_only ? ":command_log_only" : ":command"),
                 what + " to " + std::string(ServiceName(route.service)) + " (" + steps + ")");
    WriteTimeline(std::to_string(c.issued_step) + "," + std::to_string(c.effective_step) + "," + Num(ts) + "," +
                  c.machine + "," + (log_only ? "command_log_only" : "command") + ",,," + Csv(what));
  }
  if (r.end_run_requested) {
    PublishEvent(k, t, "end_run_requested", r.end_run_reason);
    WriteTimeline(std::to_string(k) + ",," + Num(ts) + ",,end_run,,," + Csv(r.end_run_reason));
  }
  if (timeline_.is_open() && (!r.events.empty() || !r.commands.empty())) timeline_.flush();
  if (picture_ && transitioned) {
    picture_->Update(k, ts, DescribeActive(r.machines), engine_->ToDot(engine_->ActiveStates()));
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
  if (picture_ && !picture_->last_error().empty()) {
    throw std::runtime_error("state-machine picture: " + picture_->last_error());
  }
  return r.end_run_requested;
}

}  // namespace edl::sm
