// `edl batch`: runs a campaign's cases over the slots of its hosts (this
// host, hosts reached through a launch prefix such as `ssh lab2` or
// `ip netns exec ns2`) or a Slurm job array, one case per free slot, each as
// `edl run` with its own output folder and DDS domain; records every attempt
// in the ledger the moment it starts and ends; resumes an interrupted
// campaign. docs/batch.md.
#pragma once

#include <optional>
#include <string>

namespace edl::batch {

struct BatchOptions {
  std::string campaign_file;   // new campaign (empty with resume)
  std::string out_dir;         // the campaign folder
  bool resume{false};
  std::string edl_exe;         // the `edl` that runs each case
  int local_cores{1};
  std::optional<int> local_slots;  // --slots: overrides resources.local.slots
  bool tty{false};             // a progress bar instead of periodic lines
  double progress_period_s{10};
};

// Exit: 0 when every case is done, 1 when some failed or were left (every
// host lost, an interrupt), 2 for a bad campaign or folder.
int RunBatch(const BatchOptions& o);

// `edl batch --check CAMPAIGN.yaml`: loads and checks the campaign (every
// value against the scenario, as a run would) and prints its cases without
// running any. 0, or 2 for a bad campaign.
int CheckCampaign(const std::string& file, int local_cores);

// `edl batch --slurm-task FILE`: one Slurm array task of a campaign: runs
// the cases FILE lists one after the other (each with its timeout) and
// writes each case's exit file. Started by the job script edl batch submits.
int RunSlurmTask(const std::string& task_file);

// `edl batch --status DIR`: counts, hosts, failures. 0, or 2 if no ledger.
int PrintStatus(const std::string& dir);

}  // namespace edl::batch
