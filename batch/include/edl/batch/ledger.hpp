// The campaign ledger: an SQLite database in the campaign folder (WAL,
// synchronous FULL: a row committed is on disk), holding the campaign and
// its file, each case (parameters, seed, status, attempts, host, times,
// exit, error, outputs) and each attempt, and the hosts. Every change is one
// transaction, so a kill -9 of `edl batch` at any instant leaves a ledger
// that --resume can reconcile. Schema: docs/batch.md.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "edl/batch/campaign.hpp"

struct sqlite3;

namespace edl::batch {

class LedgerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CaseStatus { kPending, kRunning, kDone, kFailed };
const char* CaseStatusName(CaseStatus s);

struct CaseRow {
  std::size_t index{0};
  CaseStatus status{CaseStatus::kPending};
  int attempts{0};       // attempts that count toward the cap (lost ones do not)
  int attempt_rows{0};   // every attempt, counted or not
  std::string host;
  std::string outputs_json;
  std::string params_json;
  std::uint64_t seed{0};
  std::string error;
};

struct AttemptEnd {
  std::string status;    // done | failed | timeout | lost
  std::optional<int> exit_code;
  std::string error;
  double wall_s{0};
  std::string run_status;         // summary.json status, if read
  std::string outputs_json;       // done: {"name": value|null}
  bool counts{true};              // toward max_attempts (a lost host's attempt does not)
  CaseStatus case_status{CaseStatus::kPending};  // the case afterwards
};

class Ledger {
 public:
  // A new ledger at `path` for the campaign and its cases (refuses an
  // existing file).
  static Ledger Create(const std::string& path, const Campaign& c);
  // An existing ledger.
  static Ledger Open(const std::string& path);
  Ledger(Ledger&& o) noexcept;
  Ledger& operator=(Ledger&&) = delete;
  Ledger(const Ledger&) = delete;
  ~Ledger();

  std::string CampaignText() const;
  std::string CampaignPath() const;
  std::vector<CaseRow> Cases() const;

  // Attempts left 'running' by an earlier `edl batch` (killed). --resume
  // ends the local ones as 'lost' (not counted) and follows the Slurm ones
  // again (launcher.cpp).
  struct Running {
    std::size_t index;
    int attempt;
    std::string host;
    std::string run_dir;
  };
  std::vector<Running> RunningAttempts() const;

  void StartAttempt(std::size_t index, int attempt, const std::string& host, long pid, const std::string& run_dir);
  void EndAttempt(std::size_t index, int attempt, const AttemptEnd& end);
  void SetHost(const std::string& name, const std::string& prefix, int slots, const std::string& status,
               const std::string& reason);
  std::vector<std::pair<std::string, std::string>> LostHosts() const;  // name, reason

 private:
  explicit Ledger(sqlite3* db) : db_(db) {}
  void Exec(const std::string& sql) const;
  sqlite3* db_{nullptr};
};

// UTC now as ISO 8601 with milliseconds.
std::string UtcNow();

}  // namespace edl::batch
