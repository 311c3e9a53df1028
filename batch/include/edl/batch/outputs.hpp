// The named results of one run, taken from its output folder (summary.json,
// events.csv, telemetry/<body>.csv; orchestrator/README.md, "Outputs").
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/batch/campaign.hpp"

namespace edl::batch {

struct Extracted {
  // One per OutputSpec, in order; nullopt when the run does not have it
  // (an event that did not happen; a summary field that is null).
  std::vector<std::optional<double>> values;
};

// Thrown when an output cannot be taken at all (a column or summary field
// that does not exist, an unreadable file): what() names the output, the
// file and what is there.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads the outputs of the run in `run_dir`. An event output is the time of
// the first event with that name (events.csv `name`); a column output reads
// telemetry/BODY.csv, at its first or last row, its min or max over the run,
// or at the row of the event's step (the row whose t_s is the event's).
// Expressions (the state machine's grammar, with functions) see the outputs
// above them; one that names a missing output is missing too.
Extracted ExtractOutputs(const std::string& run_dir, const std::vector<OutputSpec>& specs);

}  // namespace edl::batch
