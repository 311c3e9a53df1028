// The ledger: created from a campaign, attempts recorded, reopened, read by
// plain SQL (as the report and an analyst read it), WAL and synchronous FULL.
#include "edl/batch/ledger.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace edl::batch {
namespace {

std::string Query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(s); ++c) {
      const auto* t = sqlite3_column_text(s, c);
      if (c > 0) out.push_back('|');
      out.append(t ? reinterpret_cast<const char*>(t) : "NULL");
    }
    out += "\n";
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

TEST(Ledger, RecordsCasesAttemptsAndHosts) {
  const fs::path dir = fs::temp_directory_path() / ("edl_ledger_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scen = std::string(EDL_SOURCE_DIR) + "/scenarios/pathfinder.yaml";
  std::ofstream(dir / "c.yaml") << "scenario: " << scen
                                << "\nseed: 3\nvary:\n  grid:\n    - {key: \"vehicle.bodies[0].mass_kg\", values: [140, 150]}\n"
                                   "outputs:\n  - {name: g, summary: peak_deceleration_g}\n";
  const Campaign c = LoadCampaign((dir / "c.yaml").string(), 2);
  const std::string db = (dir / "ledger.sqlite").string();
  {
    Ledger l = Ledger::Create(db, c);
    EXPECT_THROW(Ledger::Create(db, c), LedgerError);
    l.StartAttempt(0, 1, "local", 123, "/x/attempt-1");
    AttemptEnd e;
    e.status = "failed";
    e.exit_code = 1;
    e.error = "boom";
    e.case_status = CaseStatus::kPending;
    l.EndAttempt(0, 1, e);
    l.StartAttempt(0, 2, "local", 124, "/x/attempt-2");
    AttemptEnd d;
    d.status = "done";
    d.exit_code = 0;
    d.outputs_json = R"({"g":17.5})";
    d.case_status = CaseStatus::kDone;
    l.EndAttempt(0, 2, d);
    l.StartAttempt(1, 1, "ns2", 125, "/x/b");
    l.SetHost("ns2", "ip netns exec ns2", 2, "lost", "probe failed");
  }
  Ledger l = Ledger::Open(db);
  const auto rows = l.Cases();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].status, CaseStatus::kDone);
  EXPECT_EQ(rows[0].attempts, 2);
  EXPECT_EQ(rows[0].attempt_rows, 2);
  EXPECT_EQ(rows[1].status, CaseStatus::kRunning);
  ASSERT_EQ(l.RunningAttempts().size(), 1u);
  EXPECT_EQ(l.RunningAttempts()[0].host, "ns2");
  ASSERT_EQ(l.LostHosts().size(), 1u);
  EXPECT_EQ(l.LostHosts()[0].second, "probe failed");
  EXPECT_EQ(l.CampaignText(), c.file_text);
  EXPECT_EQ(Query(db, "SELECT status, attempts, outputs_json FROM cases WHERE idx=0"), "done|2|{\"g\":17.5}\n");
  EXPECT_EQ(Query(db, "SELECT attempt, status, error FROM attempts WHERE case_idx=0 ORDER BY attempt"), "1|failed|boom\n2|done|\n");
  EXPECT_EQ(Query(db, "SELECT params_json FROM cases ORDER BY idx"),
            "{\"vehicle.bodies[0].mass_kg\":140.0}\n{\"vehicle.bodies[0].mass_kg\":150.0}\n");
  EXPECT_EQ(Query(db, "SELECT mode, n_cases, seed FROM campaign"), "grid|2|3\n");
  EXPECT_EQ(Query(db, "PRAGMA journal_mode"), "wal\n");
  EXPECT_THROW(Ledger::Open((dir / "none.sqlite").string()), LedgerError);
  std::ofstream(dir / "junk.sqlite") << "not a database";
  EXPECT_THROW(Ledger::Open((dir / "junk.sqlite").string()), LedgerError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace edl::batch
