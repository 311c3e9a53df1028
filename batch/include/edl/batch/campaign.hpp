// A batch campaign: the file an analyst writes (what varies, what to take
// from each run, where to run), and the cases it makes.
//
//   name: pathfinder_montecarlo          # optional; default: the file's stem
//   scenario: ../pathfinder.yaml         # the base scenario (relative to this file)
//   seed: 2026                           # the campaign seed
//   set: {run.publish: none}             # fixed overrides for every case (optional)
//   vary:                                # exactly one of grid, list, montecarlo
//     grid:                              #   full factorial, first axis slowest
//       - {key: K, values: [1, 2, 3]}
//       - {key: K, from: 0, to: 1, count: 5}          # or step: 0.25
//     list:                              #   explicit cases
//       - {K1: 1.0, K2: glenn}
//     montecarlo:                        #   `cases:` draws
//       - {key: K, normal: {mean: 0, sigma: 1}}
//       - {key: K, truncated_normal: {mean: 0, sigma: 1, min: -2, max: 2}}
//       - {key: K, uniform: {min: 0, max: 1}}
//       - {key: K, lognormal: {mu: 0, sigma: 0.1}}    # ln X ~ N(mu, sigma)
//       - {key: K, discrete: {values: [a, b], weights: [3, 1]}}
//       - {keys: [K1, K2], correlated_normal: {mean: [0, 0], sigma: [1, 2], correlation: [[1, 0.5], [0.5, 1]]}}
//         # or covariance: [[1, 1], [1, 4]] instead of sigma and correlation
//   cases: 200                           # montecarlo only
//   outputs:                             # named results of each run
//     - {name: peak_g, summary: peak_deceleration_g}
//     - {name: t_chute_s, event: parachute_deploy}          # time of an event (first)
//     - {name: mach_chute, column: entry_vehicle.mach, event: parachute_deploy}
//     - {name: lat_deg, column: lander.lat_deg}             # at: end (default), start, min, max
//     - {name: miss_km, expr: "3389.5 * deg2rad(abs(lat_deg - 19.13))"}
//   execution: {timeout_s: 600, max_attempts: 3, processes: single, run_seed: per_case}
//     # processes: six for six processes; run_seed: campaign gives every case the campaign seed
//   resources:
//     local: {slots: 2}                  # default: one per core
//     hosts:                             # or a list of hosts
//       - {name: lab2, slots: 2, prefix: ssh lab2}
//     slurm: {partition: edl, cases_per_task: 10, time_limit: "01:00:00", sbatch_options: []}
//
// K is any scenario key path as `edl run --set` takes it (list indices
// included). Loaded through edl::config, so every error names
// file:line:column: key. Every case's draws and its run seed are functions of
// the campaign seed and the case index alone (draws.hpp).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace edl::batch {

// A value a case sets: a number or a string (a model name, say).
using Value = std::variant<double, std::string>;

// The text of a value as `--set` takes it: numbers in the shortest form that
// reads back as the same double.
std::string FormatValue(const Value& v);
std::string FormatNumber(double v);

enum class Mode { kGrid, kList, kMonteCarlo };
const char* ModeName(Mode m);

struct Axis {  // a grid axis
  std::string key;
  std::vector<Value> values;
};

struct Distribution {
  enum class Kind { kNormal, kTruncatedNormal, kUniform, kLogNormal, kDiscrete, kCorrelatedNormal };
  Kind kind{Kind::kNormal};
  std::vector<std::string> keys;  // one, or several for correlated_normal
  double a{0}, b{0}, lo{0}, hi{0};  // normal/truncated: mean, sigma, min, max; uniform: min, max; lognormal: mu, sigma
  std::vector<Value> values;        // discrete
  std::vector<double> cumulative;   // discrete: normalised cumulative weights
  std::vector<double> mean;         // correlated
  std::vector<double> chol;         // correlated: lower Cholesky factor of the covariance (row-major)
  double cdf_lo{0}, cdf_hi{1};      // truncated normal: Phi at the bounds
  std::string spec_json;            // the parameters as written, for the ledger
};
const char* KindName(Distribution::Kind k);

struct OutputSpec {
  enum class Kind { kSummary, kEventTime, kColumn, kExpr };
  enum class At { kEnd, kStart, kMin, kMax, kEvent };
  std::string name;
  Kind kind{Kind::kSummary};
  std::string field;   // summary field; column "BODY.COLUMN"
  std::string event;   // event name (kEventTime, or kColumn with At::kEvent)
  At at{At::kEnd};
  std::string expr;    // kExpr
  std::string spec_json;
  std::string where;   // file:line: of its entry, for errors found later
};

struct Host {
  std::string name;
  int slots{1};
  std::vector<std::string> prefix;  // words before `edl run ...`; empty = this host
  std::string prefix_text;
};

struct SlurmResources {
  std::string partition;
  int cases_per_task{1};
  std::string time_limit;  // sbatch --time
  std::vector<std::string> sbatch_options;
  int max_parallel{0};     // --array=...%N (0: no limit)
};

struct Campaign {
  std::string name;
  std::string file;           // absolute path of the campaign file
  std::string file_text;
  std::string scenario;       // absolute path of the base scenario
  std::uint64_t seed{0};
  Mode mode{Mode::kGrid};
  std::vector<std::pair<std::string, Value>> set;  // fixed overrides
  std::vector<Axis> grid;
  std::vector<std::vector<std::pair<std::string, Value>>> list;
  std::vector<Distribution> montecarlo;
  std::size_t cases{0};       // the number of cases (all modes)
  std::vector<OutputSpec> outputs;
  double timeout_s{600};
  int max_attempts{3};
  bool single_process{true};
  // The run seed of each case: its own (CaseSeed; the default for Monte
  // Carlo), or the campaign seed for every case (the default for grid and
  // list studies: a trade study changes only what it varies, so every case
  // flies over the same synthetic terrain with the same sensor noise).
  bool seed_per_case{true};
  std::vector<Host> hosts;    // local first when given; never empty after loading
  std::optional<SlurmResources> slurm;
  std::map<std::string, std::string> where_of_key;  // a set/varied key -> "file:line:col" of its entry

  // The varied keys in order (grid axes, list keys in first appearance,
  // montecarlo keys).
  std::vector<std::string> InputKeys() const;
};

struct Case {
  std::size_t index{0};
  std::uint64_t seed{0};
  std::vector<std::pair<std::string, Value>> params;  // varied keys and their values
  std::vector<std::size_t> grid_index;                // grid studies: the index on each axis
  // The overrides of `edl run` for this case: the campaign's `set`, the
  // varied values, and seed=<the case seed>.
  std::vector<std::string> Overrides(const Campaign& c) const;
};

// Thrown for a bad campaign file (what() names file:line:col: key).
class CampaignError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads and checks a campaign file (`local_cores` is the default slot
// count). Also checks the base scenario loads and that every varied key
// exists in it (so a misspelt key is refused before any case runs).
Campaign LoadCampaign(const std::string& path, int local_cores);
// The same from text (resume: the copy kept in the ledger); `path` locates
// relative files.
Campaign LoadCampaignText(const std::string& text, const std::string& path, int local_cores);

// Case `index` (< c.cases).
Case MakeCase(const Campaign& c, std::size_t index);

}  // namespace edl::batch
