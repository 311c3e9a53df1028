#include "edl/batch/campaign.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "edl/batch/draws.hpp"
#include "edl/config.hpp"
#include "edl/csv.hpp"
#include "edl/sm/expression.hpp"
#include "scenario_check.hpp"

namespace fs = std::filesystem;

namespace edl::batch {

std::string FormatNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string FormatValue(const Value& v) {
  if (const double* d = std::get_if<double>(&v)) return FormatNumber(*d);
  return std::get<std::string>(v);
}

const char* ModeName(Mode m) {
  switch (m) {
    case Mode::kGrid: return "grid";
    case Mode::kList: return "list";
    case Mode::kMonteCarlo: return "montecarlo";
  }
  return "?";
}

const char* KindName(Distribution::Kind k) {
  using K = Distribution::Kind;
  switch (k) {
    case K::kNormal: return "normal";
    case K::kTruncatedNormal: return "truncated_normal";
    case K::kUniform: return "uniform";
    case K::kLogNormal: return "lognormal";
    case K::kDiscrete: return "discrete";
    case K::kCorrelatedNormal: return "correlated_normal";
  }
  return "?";
}

std::vector<std::string> Campaign::InputKeys() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& k) {
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  };
  for (const Axis& a : grid) add(a.key);
  for (const auto& c : list) {
    for (const auto& [k, v] : c) add(k);
  }
  for (const Distribution& d : montecarlo) {
    for (const auto& k : d.keys) add(k);
  }
  return out;
}

std::vector<std::string> Case::Overrides(const Campaign& c) const {
  std::vector<std::string> out;
  for (const auto& [k, v] : c.set) out.push_back(k + "=" + FormatValue(v));
  for (const auto& [k, v] : params) out.push_back(k + "=" + FormatValue(v));
  out.push_back("seed=" + std::to_string(seed));
  return out;
}

namespace {

using config::Node;

// A scalar as a Value: a number when the whole text is one, else the text.
Value ScalarValue(const Node& n) {
  if (!n.IsScalar()) n.Fail("expected a number or a word, got a " + std::string(n.IsMap() ? "map" : "list"));
  const std::string s = n.AsString();
  double d = 0;
  if (csv::ParseNumber(s, d)) {
    if (!std::isfinite(d)) n.Fail("expected a finite number, got '" + s + "'");
    return d;
  }
  return s;
}

// A scenario key path as --set takes it: words, dots and [i].
void CheckKeyPath(const Node& n, const std::string& key) {
  bool ok = !key.empty() && key.front() != '.' && key.back() != '.';
  for (char ch : key) {
    const bool c = std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '.' || ch == '[' || ch == ']';
    ok = ok && c;
  }
  if (!ok) n.Fail("'" + key + "' is not a scenario key path (words, dots and [index], e.g. vehicle.bodies[0].mass_kg)");
}

std::map<std::string, std::string>* g_where = nullptr;  // the campaign being parsed

void NoteWhere(const Node& n, const std::string& key) {
  if (g_where) g_where->emplace(key, n.Where());
}

std::string KeyOf(const Node& entry) {
  const Node k = entry.Child("key");
  const std::string key = k.AsString();
  CheckKeyPath(k, key);
  NoteWhere(k, key);
  return key;
}

// x rounded to 15 significant digits: a range's points as a person writes
// them (338.17, not 338.16999999999996 from 338.07 + 2 * 0.05).
double Tidy(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", x);
  return std::strtod(buf, nullptr);
}

std::vector<Value> GridValues(const Node& e) {
  const bool has_values = e.Has("values");
  const bool has_range = e.Has("from") || e.Has("to") || e.Has("count") || e.Has("step");
  if (has_values == has_range) e.Fail("a grid axis takes either values: [...] or from/to with count or step");
  std::vector<Value> out;
  if (has_values) {
    for (const Node& v : e.Sequence("values")) out.push_back(ScalarValue(v));
    if (out.empty()) e.FailKey("values", "an axis needs at least one value");
    return out;
  }
  const double from = e.Number("from");
  const double to = e.Number("to");
  if (e.Has("count") == e.Has("step")) e.Fail("a range axis takes exactly one of count and step");
  if (e.Has("count")) {
    const auto n = e.Integer("count", 1, 100000);
    if (n == 1) {
      if (from != to) e.FailKey("count", "count 1 needs from == to");
      return {from};
    }
    for (std::int64_t i = 0; i < n; ++i) {
      // Endpoints exact; interior points from + i (to - from) / (n - 1).
      out.push_back(i == n - 1 ? to : Tidy(from + static_cast<double>(i) * (to - from) / static_cast<double>(n - 1)));
    }
    return out;
  }
  const double step = e.Number("step", config::kPositive);
  const double span = (to - from) / step;
  if (span < -1e-9) e.FailKey("step", "from " + FormatNumber(from) + " to " + FormatNumber(to) + " with a positive step is empty; swap from and to");
  const auto n = static_cast<std::int64_t>(std::floor(span + 1e-9)) + 1;
  if (n > 100000) e.FailKey("step", "makes " + std::to_string(n) + " values (at most 100000)");
  for (std::int64_t i = 0; i < n; ++i) out.push_back(Tidy(from + static_cast<double>(i) * step));
  return out;
}

Distribution ParseDistribution(const Node& e) {
  static const std::vector<std::string> kinds = {"normal",    "truncated_normal", "uniform",
                                                 "lognormal", "discrete",         "correlated_normal"};
  std::vector<std::string> present;
  for (const auto& k : kinds) {
    if (e.Has(k)) present.push_back(k);
  }
  if (present.size() != 1) {
    e.Fail("a montecarlo parameter takes exactly one distribution: normal, truncated_normal, uniform, lognormal, "
           "discrete or correlated_normal");
  }
  Distribution d;
  const std::string kind = present.front();
  const Node p = e.Child(kind);
  using K = Distribution::Kind;
  nlohmann::json spec;
  if (kind == "correlated_normal") {
    d.kind = K::kCorrelatedNormal;
    if (e.Has("key")) e.FailKey("key", "correlated_normal takes keys: [K1, K2, ...]");
    for (const Node& k : e.Sequence("keys")) {
      const std::string key = k.AsString();
      CheckKeyPath(k, key);
      NoteWhere(k, key);
      d.keys.push_back(key);
    }
    const std::size_t n = d.keys.size();
    if (n < 2) e.FailKey("keys", "correlated_normal needs at least two keys");
    d.mean = p.Numbers("mean");
    if (d.mean.size() != n) p.FailKey("mean", "needs " + std::to_string(n) + " values (one per key)");
    std::vector<double> cov(n * n);
    auto matrix = [&](const std::string& key) {
      const auto rows = p.Sequence(key);
      if (rows.size() != n) p.FailKey(key, "needs " + std::to_string(n) + " rows");
      std::vector<double> m;
      for (const Node& r : rows) {
        const auto& row = r.yaml();
        if (!row.IsSequence() || row.size() != n) r.Fail("needs " + std::to_string(n) + " numbers");
        for (const Node& x : r.Elements()) m.push_back(x.AsNumber());
      }
      return m;
    };
    if (p.Has("covariance")) {
      if (p.Has("sigma") || p.Has("correlation")) p.Fail("give covariance, or sigma and correlation, not both");
      cov = matrix("covariance");
      spec["covariance"] = cov;
    } else {
      const auto sigma = p.Numbers("sigma", config::kPositive);
      if (sigma.size() != n) p.FailKey("sigma", "needs " + std::to_string(n) + " values (one per key)");
      const auto r = matrix("correlation");
      for (std::size_t i = 0; i < n; ++i) {
        if (r[i * n + i] != 1.0) p.FailKey("correlation", "the diagonal must be 1");
        for (std::size_t j = 0; j < n; ++j) {
          if (std::fabs(r[i * n + j]) > 1.0) p.FailKey("correlation", "a correlation must be in [-1, 1]");
          cov[i * n + j] = r[i * n + j] * sigma[i] * sigma[j];
        }
      }
      spec["sigma"] = sigma;
      spec["correlation"] = r;
    }
    try {
      d.chol = Cholesky(cov, n);
    } catch (const std::domain_error& ex) {
      p.Fail(std::string("the covariance: ") + ex.what());
    }
    spec["mean"] = d.mean;
    spec["keys"] = d.keys;
  } else {
    d.keys.push_back(KeyOf(e));
    if (kind == "normal" || kind == "truncated_normal") {
      d.kind = kind == "normal" ? K::kNormal : K::kTruncatedNormal;
      d.a = p.Number("mean");
      d.b = p.Number("sigma", config::kPositive);
      spec["mean"] = d.a;
      spec["sigma"] = d.b;
      if (d.kind == K::kTruncatedNormal) {
        d.lo = p.Number("min");
        d.hi = p.Number("max");
        if (!(d.lo < d.hi)) p.FailKey("max", "must be above min");
        d.cdf_lo = NormalCdf((d.lo - d.a) / d.b);
        d.cdf_hi = NormalCdf((d.hi - d.a) / d.b);
        if (!(d.cdf_hi - d.cdf_lo > 1e-12)) {
          p.Fail("[min, max] holds less than 1e-12 of the normal's probability (more than about 7 sigma from the mean)");
        }
        spec["min"] = d.lo;
        spec["max"] = d.hi;
      }
    } else if (kind == "uniform") {
      d.kind = K::kUniform;
      d.lo = p.Number("min");
      d.hi = p.Number("max");
      if (!(d.lo < d.hi)) p.FailKey("max", "must be above min");
      spec["min"] = d.lo;
      spec["max"] = d.hi;
    } else if (kind == "lognormal") {
      d.kind = K::kLogNormal;
      d.a = p.Number("mu");
      d.b = p.Number("sigma", config::kPositive);
      spec["mu"] = d.a;
      spec["sigma"] = d.b;
    } else {
      d.kind = K::kDiscrete;
      for (const Node& v : p.Sequence("values")) d.values.push_back(ScalarValue(v));
      if (d.values.empty()) p.FailKey("values", "needs at least one value");
      std::vector<double> w = p.Has("weights") ? p.Numbers("weights", config::kNonNegative)
                                               : std::vector<double>(d.values.size(), 1.0);
      if (w.size() != d.values.size()) p.FailKey("weights", "needs one weight per value (" + std::to_string(d.values.size()) + ")");
      double total = 0;
      for (double x : w) total += x;
      if (!(total > 0) || !std::isfinite(total)) p.FailKey("weights", "must not all be zero");
      double acc = 0;
      for (double x : w) {
        acc += x;
        d.cumulative.push_back(acc / total);
      }
      d.cumulative.back() = 1.0;
      nlohmann::json vals = nlohmann::json::array();
      for (const auto& v : d.values) {
        if (const double* x = std::get_if<double>(&v)) vals.push_back(*x);
        else vals.push_back(std::get<std::string>(v));
      }
      spec["values"] = vals;
      spec["weights"] = w;
    }
  }
  p.Finish();
  e.Finish();
  d.spec_json = spec.dump();
  return d;
}

OutputSpec ParseOutput(const Node& e, const std::set<std::string>& earlier) {
  OutputSpec o;
  o.where = e.Where();
  const Node nn = e.Child("name");
  o.name = nn.AsString();
  bool ident = !o.name.empty() && (std::isalpha(static_cast<unsigned char>(o.name[0])) || o.name[0] == '_');
  for (char ch : o.name) ident = ident && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
  if (!ident) nn.Fail("an output name is a word of letters, digits and _ (it is a column of results.csv and a name in expressions)");
  if (edl::sm::Expression::FindFunction(o.name) || o.name == "and" || o.name == "or" || o.name == "not" ||
      o.name == "true" || o.name == "false" || o.name == "case" || o.name == "status" || o.name == "seed") {
    nn.Fail("'" + o.name + "' is reserved; choose another output name");
  }
  if (earlier.count(o.name)) nn.Fail("output '" + o.name + "' is defined twice");
  const int kinds = e.Has("summary") + e.Has("column") + e.Has("expr") + (e.Has("event") && !e.Has("column"));
  if (kinds != 1) e.Fail("an output takes one of summary: FIELD, event: NAME, column: BODY.COLUMN (with at: or event:) or expr: \"...\"");
  nlohmann::json spec;
  if (e.Has("summary")) {
    o.kind = OutputSpec::Kind::kSummary;
    o.field = e.String("summary");
    spec["summary"] = o.field;
  } else if (e.Has("expr")) {
    o.kind = OutputSpec::Kind::kExpr;
    o.expr = e.String("expr");
    spec["expr"] = o.expr;
    try {
      edl::sm::Expression::Parse(o.expr, [&](std::string_view n) -> std::optional<std::size_t> {
        if (earlier.count(std::string(n))) return 0;
        return std::nullopt;
      });
    } catch (const edl::sm::ParseError& ex) {
      e.FailKey("expr", std::string(ex.what()) + " (an expression names outputs defined above it)");
    }
  } else if (e.Has("column")) {
    o.kind = OutputSpec::Kind::kColumn;
    o.field = e.String("column");
    const auto dot = o.field.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == o.field.size()) {
      e.FailKey("column", "expected BODY.COLUMN (a column of the run's telemetry/BODY.csv), got '" + o.field + "'");
    }
    spec["column"] = o.field;
    if (e.Has("event")) {
      if (e.Has("at")) e.Fail("give at: or event:, not both");
      o.at = OutputSpec::At::kEvent;
      o.event = e.String("event");
      spec["event"] = o.event;
    } else {
      const std::string at = e.OneOf("at", {"end", "start", "min", "max"}, "end");
      o.at = at == "end" ? OutputSpec::At::kEnd : at == "start" ? OutputSpec::At::kStart
           : at == "min" ? OutputSpec::At::kMin : OutputSpec::At::kMax;
      spec["at"] = at;
    }
  } else {
    o.kind = OutputSpec::Kind::kEventTime;
    o.event = e.String("event");
    spec["event"] = o.event;
  }
  e.Finish();
  o.spec_json = spec.dump();
  return o;
}

std::vector<std::string> SplitWords(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

Campaign Parse(const config::Document& doc, const std::string& path, const std::string& text, int local_cores) {
  Campaign c;
  struct Scope {
    explicit Scope(std::map<std::string, std::string>* w) { g_where = w; }
    ~Scope() { g_where = nullptr; }
  } scope(&c.where_of_key);
  const Node root = config::RootOf(doc);
  if (!root.IsMap()) root.Fail("a campaign file is a map of keys (scenario, seed, vary, outputs, ...)");
  c.file = fs::absolute(path).lexically_normal().string();
  c.file_text = text;
  c.name = root.String("name", fs::path(path).stem().string());
  for (char& ch : c.name) {
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')) ch = '_';
  }
  {
    const Node s = root.Child("scenario");
    fs::path p = s.AsString();
    if (p.is_relative()) p = fs::path(c.file).parent_path() / p;
    p = p.lexically_normal();
    if (!fs::is_regular_file(p)) s.Fail("scenario '" + s.AsString() + "' not found (looked for " + p.string() + ")");
    c.scenario = p.string();
  }
  c.seed = static_cast<std::uint64_t>(root.Integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  if (auto s = root.OptionalChild("set")) {
    if (!s->IsMap()) s->Fail("set: is a map of scenario keys to values");
    for (auto it = s->yaml().begin(); it != s->yaml().end(); ++it) {
      const std::string key = it->first.as<std::string>();
      const Node v = s->Child(key);
      CheckKeyPath(v, key);
      NoteWhere(v, key);
      if (key == "seed") v.Fail("the run seed of each case comes from the campaign seed; set seed: at the top of the campaign");
      c.set.emplace_back(key, ScalarValue(v));
    }
  }
  const Node vary = root.Child("vary");
  const int modes = vary.Has("grid") + vary.Has("list") + vary.Has("montecarlo");
  if (modes != 1) vary.Fail("vary: takes exactly one of grid, list or montecarlo");
  std::set<std::string> keys_seen;
  auto once = [&](const Node& n, const std::string& key) {
    if (!keys_seen.insert(key).second) n.Fail("key '" + key + "' is varied twice");
    for (const auto& [k, v] : c.set) {
      if (k == key) n.Fail("key '" + key + "' is both in set: and varied");
    }
  };
  if (vary.Has("grid")) {
    c.mode = Mode::kGrid;
    std::size_t n = 1;
    for (const Node& e : vary.Sequence("grid")) {
      Axis a;
      a.key = KeyOf(e);
      once(e, a.key);
      a.values = GridValues(e);
      e.Finish();
      n *= a.values.size();
      if (n > 1'000'000) e.Fail("the grid has more than 1,000,000 cases");
      c.grid.push_back(std::move(a));
    }
    if (c.grid.empty()) vary.FailKey("grid", "needs at least one axis");
    c.cases = n;
  } else if (vary.Has("list")) {
    c.mode = Mode::kList;
    std::set<std::string> list_keys;
    for (const Node& e : vary.Sequence("list")) {
      if (!e.IsMap()) e.Fail("each case of list: is a map of scenario keys to values");
      std::vector<std::pair<std::string, Value>> cs;
      for (auto it = e.yaml().begin(); it != e.yaml().end(); ++it) {
        const std::string key = it->first.as<std::string>();
        const Node v = e.Child(key);
        CheckKeyPath(v, key);
        NoteWhere(v, key);
        if (key == "seed") v.Fail("the run seed of each case comes from the campaign seed");
        for (const auto& [k, x] : c.set) {
          if (k == key) v.Fail("key '" + key + "' is both in set: and varied");
        }
        cs.emplace_back(key, ScalarValue(v));
      }
      c.list.push_back(std::move(cs));
    }
    if (c.list.empty()) vary.FailKey("list", "needs at least one case");
    c.cases = c.list.size();
  } else {
    c.mode = Mode::kMonteCarlo;
    for (const Node& e : vary.Sequence("montecarlo")) {
      Distribution d = ParseDistribution(e);
      for (const auto& k : d.keys) once(e, k);
      c.montecarlo.push_back(std::move(d));
    }
    if (c.montecarlo.empty()) vary.FailKey("montecarlo", "needs at least one parameter");
  }
  vary.Finish();
  if (c.mode == Mode::kMonteCarlo) {
    c.cases = static_cast<std::size_t>(root.Integer("cases", 1, 10'000'000));
  } else if (root.Has("cases")) {
    root.FailKey("cases", "cases: N is the number of Monte Carlo draws; a " + std::string(ModeName(c.mode)) +
                              " study has as many cases as its " + (c.mode == Mode::kGrid ? "grid points" : "list"));
  }
  std::set<std::string> names;
  for (const Node& e : root.Sequence("outputs")) {
    c.outputs.push_back(ParseOutput(e, names));
    names.insert(c.outputs.back().name);
  }
  if (c.outputs.empty()) root.FailKey("outputs", "needs at least one output");
  c.seed_per_case = c.mode == Mode::kMonteCarlo;
  if (auto ex = root.OptionalChild("execution")) {
    c.seed_per_case = ex->OneOf("run_seed", {"per_case", "campaign"}, c.seed_per_case ? "per_case" : "campaign") == "per_case";
    c.timeout_s = ex->Number("timeout_s", c.timeout_s, config::kPositive);
    c.max_attempts = static_cast<int>(ex->Integer("max_attempts", c.max_attempts, 1, 100));
    c.single_process = ex->OneOf("processes", {"single", "six"}, "single") == "single";
    ex->Finish();
  }
  if (auto res = root.OptionalChild("resources")) {
    if (auto l = res->OptionalChild("local")) {
      Host h;
      h.name = "local";
      h.slots = static_cast<int>(l->Integer("slots", local_cores, 0, 4096));
      l->Finish();
      if (h.slots > 0) c.hosts.push_back(h);
    }
    std::set<std::string> host_names;
    for (const Host& h : c.hosts) host_names.insert(h.name);
    for (const Node& e : res->OptionalSequence("hosts")) {
      Host h;
      h.name = e.String("name");
      if (!host_names.insert(h.name).second) e.FailKey("name", "host '" + h.name + "' is listed twice");
      h.slots = static_cast<int>(e.Integer("slots", 1, 1, 4096));
      h.prefix_text = e.String("prefix");
      h.prefix = SplitWords(h.prefix_text);
      if (h.prefix.empty()) e.FailKey("prefix", "the launch prefix that reaches the host is empty (e.g. 'ssh " + h.name + "')");
      e.Finish();
      c.hosts.push_back(h);
    }
    if (auto s = res->OptionalChild("slurm")) {
      SlurmResources sr;
      sr.partition = s->String("partition", "");
      sr.cases_per_task = static_cast<int>(s->Integer("cases_per_task", 1, 1, 100000));
      sr.time_limit = s->String("time_limit", "");
      sr.max_parallel = static_cast<int>(s->Integer("max_parallel", 0, 0, 100000));
      for (const Node& o : s->OptionalSequence("sbatch_options")) sr.sbatch_options.push_back(o.AsString());
      s->Finish();
      if (!c.hosts.empty()) s->Fail("slurm: runs every case through the scheduler; give it without local: or hosts:");
      c.slurm = sr;
    }
    res->Finish();
  }
  if (c.hosts.empty() && !c.slurm) {
    Host h;
    h.name = "local";
    h.slots = std::max(1, local_cores);
    c.hosts.push_back(h);
  }
  root.Finish();
  return c;
}

// Every value the campaign can give a key must make a valid scenario, so a
// misspelt key or a bad value is refused before any case runs: case 0, and
// case 0 with each other value of each grid axis or discrete parameter, and
// every case of a list (Monte Carlo draws are numbers of the kinds case 0
// already checked).
void CheckAgainstScenario(const Campaign& c) {
  const Case first = MakeCase(c, 0);
  std::vector<std::vector<std::string>> checks = {first.Overrides(c)};
  auto with = [&](const std::string& key, const Value& v) {
    Case k = first;
    for (auto& [pk, pv] : k.params) {
      if (pk == key) pv = v;
    }
    checks.push_back(k.Overrides(c));
  };
  for (const Axis& a : c.grid) {
    for (std::size_t i = 1; i < a.values.size(); ++i) with(a.key, a.values[i]);
  }
  for (const Distribution& d : c.montecarlo) {
    for (std::size_t i = 0; i < d.values.size(); ++i) with(d.keys[0], d.values[i]);
  }
  for (std::size_t i = 1; i < c.list.size(); ++i) checks.push_back(MakeCase(c, i).Overrides(c));
  config::Document base;
  try {
    base = config::LoadFile(c.scenario);
  } catch (const config::ConfigError& e) {
    throw CampaignError(c.file + ": the base scenario is invalid: " + e.what());
  }
  for (const auto& overrides : checks) {
    try {
      config::Document doc = base;
      doc.root = YAML::Clone(base.root);
      config::ApplyOverrides(doc, overrides);
      edl::orch::ValidateScenario(doc);
    } catch (const config::ConfigError& e) {
      // Named at the campaign's entry for the key the error is about (the
      // overrides are named "--set KEY=VALUE" by the loader).
      const std::string msg = e.what();
      std::string where = c.file;
      std::size_t best = std::string::npos;
      for (const auto& [key, w] : c.where_of_key) {
        const auto at = msg.find("--set " + key + "=");
        if (at != std::string::npos && at < best) {
          best = at;
          where = w;
        }
      }
      throw CampaignError(where + ": a case of the campaign does not make a valid scenario: " + msg);
    }
  }
}

}  // namespace

Campaign LoadCampaignText(const std::string& text, const std::string& path, int local_cores) {
  Campaign c;
  try {
    const config::Document doc = config::LoadText(text, path);
    c = Parse(doc, path, text, local_cores);
  } catch (const config::ConfigError& e) {
    throw CampaignError(e.what());
  }
  CheckAgainstScenario(c);
  return c;
}

Campaign LoadCampaign(const std::string& path, int local_cores) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw CampaignError(path + ": no such campaign file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw CampaignError(path + ": cannot read");
  Campaign c;
  try {
    const config::Document doc = config::LoadFile(path);
    c = Parse(doc, path, s.str(), local_cores);
  } catch (const config::ConfigError& e) {
    throw CampaignError(e.what());
  }
  CheckAgainstScenario(c);
  return c;
}

Case MakeCase(const Campaign& c, std::size_t index) {
  Case k;
  k.index = index;
  k.seed = c.seed_per_case ? CaseSeed(c.seed, index) : c.seed;
  switch (c.mode) {
    case Mode::kGrid: {
      // Row-major: the last axis varies fastest.
      std::size_t rest = index;
      k.grid_index.assign(c.grid.size(), 0);
      for (std::size_t a = c.grid.size(); a-- > 0;) {
        k.grid_index[a] = rest % c.grid[a].values.size();
        rest /= c.grid[a].values.size();
      }
      for (std::size_t a = 0; a < c.grid.size(); ++a) k.params.emplace_back(c.grid[a].key, c.grid[a].values[k.grid_index[a]]);
      break;
    }
    case Mode::kList: k.params = c.list[index]; break;
    case Mode::kMonteCarlo: {
      using K = Distribution::Kind;
      for (std::size_t s = 0; s < c.montecarlo.size(); ++s) {
        const Distribution& d = c.montecarlo[s];
        auto u = [&](std::uint64_t j) { return Uniform01(c.seed, index, s, j); };
        switch (d.kind) {
          case K::kNormal: k.params.emplace_back(d.keys[0], d.a + d.b * InverseNormalCdf(u(0))); break;
          case K::kTruncatedNormal: {
            // Inverse CDF on [Phi(lo), Phi(hi)]; clamped against rounding at the ends.
            const double p = d.cdf_lo + u(0) * (d.cdf_hi - d.cdf_lo);
            const double x = d.a + d.b * InverseNormalCdf(std::clamp(p, 1e-300, 1.0 - 0x1.0p-53));
            k.params.emplace_back(d.keys[0], std::clamp(x, d.lo, d.hi));
            break;
          }
          case K::kUniform: k.params.emplace_back(d.keys[0], d.lo + u(0) * (d.hi - d.lo)); break;
          case K::kLogNormal: k.params.emplace_back(d.keys[0], std::exp(d.a + d.b * InverseNormalCdf(u(0)))); break;
          case K::kDiscrete: {
            const double x = u(0);
            std::size_t i = 0;
            while (i + 1 < d.cumulative.size() && x >= d.cumulative[i]) ++i;
            k.params.emplace_back(d.keys[0], d.values[i]);
            break;
          }
          case K::kCorrelatedNormal: {
            const std::size_t n = d.keys.size();
            std::vector<double> z(n);
            for (std::size_t j = 0; j < n; ++j) z[j] = InverseNormalCdf(u(j));
            for (std::size_t i = 0; i < n; ++i) {
              double x = d.mean[i];
              for (std::size_t j = 0; j <= i; ++j) x += d.chol[i * n + j] * z[j];
              k.params.emplace_back(d.keys[i], x);
            }
            break;
          }
        }
      }
      break;
    }
  }
  return k;
}

}  // namespace edl::batch
