#include "edl/batch/outputs.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "edl/csv.hpp"
#include "edl/sm/expression.hpp"

namespace fs = std::filesystem;

namespace edl::batch {
namespace {

struct Event {
  double t_s;
  std::string name;
};

// events.csv: step,t_s,source,name,"detail" (detail quoted, may hold commas).
std::vector<Event> ReadEvents(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw OutputError("cannot read " + p.string());
  std::vector<Event> out;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cur;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) {
        f.push_back(cur);
        cur.clear();
      } else cur += c;
    }
    f.push_back(cur);
    if (f.size() < 4) continue;
    double t = 0;
    if (!csv::ParseDouble(f[1], t)) continue;
    out.push_back({t, f[3]});
  }
  return out;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // complete rows only
};

Table ReadTable(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw OutputError("cannot read " + p.string());
  Table t;
  std::string line;
  if (!std::getline(in, line)) throw OutputError(p.string() + " is empty");
  for (auto f : csv::SplitFields(line)) t.header.emplace_back(f);
  while (std::getline(in, line)) {
    const auto f = csv::SplitFields(line);
    if (f.size() != t.header.size()) break;  // a last row cut short
    std::vector<double> r(f.size());
    bool ok = true;
    for (std::size_t i = 0; i < f.size(); ++i) ok = ok && csv::ParseNumber(f[i], r[i]);
    if (!ok) break;
    t.rows.push_back(std::move(r));
  }
  return t;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

Extracted ExtractOutputs(const std::string& run_dir, const std::vector<OutputSpec>& specs) {
  const fs::path dir(run_dir);
  std::optional<nlohmann::json> summary;
  std::optional<std::vector<Event>> events;
  std::map<std::string, Table> tables;
  std::map<std::string, std::size_t> slot_of;
  Extracted x;
  auto first_event = [&](const std::string& name) -> std::optional<double> {
    if (!events) events = ReadEvents(dir / "events.csv");
    for (const Event& e : *events) {
      if (e.name == name) return e.t_s;
    }
    return std::nullopt;
  };
  for (const OutputSpec& o : specs) {
    std::optional<double> v;
    const std::string what = "output '" + o.name + "' (" + o.where + ")";
    switch (o.kind) {
      case OutputSpec::Kind::kSummary: {
        if (!summary) {
          std::ifstream in(dir / "summary.json");
          if (!in) throw OutputError(what + ": cannot read " + (dir / "summary.json").string());
          try {
            summary = nlohmann::json::parse(in);
          } catch (const std::exception& e) {
            throw OutputError(what + ": " + (dir / "summary.json").string() + " is not JSON: " + e.what());
          }
        }
        // A field, or a path a.b into nested objects.
        const nlohmann::json* j = &*summary;
        std::string rest = o.field;
        while (true) {
          const auto dot = rest.find('.');
          const std::string k = rest.substr(0, dot);
          if (!j->is_object() || !j->contains(k)) {
            std::vector<std::string> keys;
            if (j->is_object()) {
              for (auto it = j->begin(); it != j->end(); ++it) {
                if (it->is_number() || it->is_object() || it->is_null()) keys.push_back(it.key());
              }
            }
            throw OutputError(what + ": summary.json has no field '" + o.field + "' (numeric fields: " + Join(keys) + ")");
          }
          j = &(*j)[k];
          if (dot == std::string::npos) break;
          rest = rest.substr(dot + 1);
        }
        if (j->is_number()) v = j->get<double>();
        else if (j->is_boolean()) v = j->get<bool>() ? 1.0 : 0.0;
        else if (!j->is_null()) throw OutputError(what + ": summary field '" + o.field + "' is not a number");
        break;
      }
      case OutputSpec::Kind::kEventTime: v = first_event(o.event); break;
      case OutputSpec::Kind::kColumn: {
        const auto dot = o.field.find('.');
        const std::string body = o.field.substr(0, dot);
        const std::string col = o.field.substr(dot + 1);
        auto it = tables.find(body);
        if (it == tables.end()) {
          const fs::path p = dir / "telemetry" / (body + ".csv");
          if (!fs::exists(p)) {
            std::vector<std::string> have;
            std::error_code ec;
            for (const auto& f : fs::directory_iterator(dir / "telemetry", ec)) have.push_back(f.path().stem().string());
            std::sort(have.begin(), have.end());
            throw OutputError(what + ": the run has no telemetry/" + body + ".csv (bodies and instruments: " + Join(have) + ")");
          }
          it = tables.emplace(body, ReadTable(p)).first;
        }
        const Table& t = it->second;
        const auto c = std::find(t.header.begin(), t.header.end(), col);
        if (c == t.header.end()) {
          throw OutputError(what + ": telemetry/" + body + ".csv has no column '" + col + "' (columns: " + Join(t.header) + ")");
        }
        const std::size_t ci = static_cast<std::size_t>(c - t.header.begin());
        if (t.rows.empty()) break;
        switch (o.at) {
          case OutputSpec::At::kStart: v = t.rows.front()[ci]; break;
          case OutputSpec::At::kEnd: v = t.rows.back()[ci]; break;
          case OutputSpec::At::kMin:
          case OutputSpec::At::kMax: {
            double m = o.at == OutputSpec::At::kMin ? std::numeric_limits<double>::infinity()
                                                    : -std::numeric_limits<double>::infinity();
            bool any = false;
            for (const auto& r : t.rows) {
              if (std::isnan(r[ci])) continue;  // NaN at step 0 (loads of step k-1)
              any = true;
              m = o.at == OutputSpec::At::kMin ? std::min(m, r[ci]) : std::max(m, r[ci]);
            }
            if (any) v = m;
            break;
          }
          case OutputSpec::At::kEvent: {
            const auto te = first_event(o.event);
            if (!te) break;
            // The row of the event's step: t_s is printed %.12g, so within 1e-9 s.
            for (const auto& r : t.rows) {
              if (std::fabs(r[0] - *te) <= 1e-9 * std::max(1.0, std::fabs(*te))) {
                v = r[ci];
                break;
              }
            }
            break;
          }
        }
        break;
      }
      case OutputSpec::Kind::kExpr: {
        bool missing = false;
        const auto e = edl::sm::Expression::Parse(o.expr, [&](std::string_view n) -> std::optional<std::size_t> {
          const auto s = slot_of.find(std::string(n));
          if (s == slot_of.end()) return std::nullopt;
          if (!x.values[s->second]) missing = true;
          return s->second;
        });
        if (!missing) {
          edl::sm::Variables vars(x.values.size());
          for (std::size_t i = 0; i < vars.size(); ++i) vars[i] = x.values[i].value_or(0.0);
          v = e.Evaluate(vars);
        }
        break;
      }
    }
    if (v && !std::isfinite(*v)) v.reset();
    slot_of[o.name] = x.values.size();
    x.values.push_back(v);
  }
  return x;
}

}  // namespace edl::batch
