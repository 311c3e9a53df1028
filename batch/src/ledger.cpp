#include "edl/batch/ledger.hpp"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <chrono>
#include <ctime>
#include <filesystem>

namespace fs = std::filesystem;

namespace edl::batch {

const char* CaseStatusName(CaseStatus s) {
  switch (s) {
    case CaseStatus::kPending: return "pending";
    case CaseStatus::kRunning: return "running";
    case CaseStatus::kDone: return "done";
    case CaseStatus::kFailed: return "failed";
  }
  return "?";
}

namespace {

CaseStatus ParseStatus(const std::string& s) {
  if (s == "running") return CaseStatus::kRunning;
  if (s == "done") return CaseStatus::kDone;
  if (s == "failed") return CaseStatus::kFailed;
  return CaseStatus::kPending;
}

constexpr const char* kSchema = R"sql(
CREATE TABLE campaign(id INTEGER PRIMARY KEY CHECK (id = 1),
  name TEXT NOT NULL, file_path TEXT NOT NULL, file_text TEXT NOT NULL,
  scenario_path TEXT NOT NULL, seed INTEGER NOT NULL, mode TEXT NOT NULL,
  n_cases INTEGER NOT NULL, created_utc TEXT NOT NULL,
  max_attempts INTEGER NOT NULL, case_timeout_s REAL NOT NULL);
CREATE TABLE inputs(idx INTEGER PRIMARY KEY, key TEXT NOT NULL, kind TEXT NOT NULL, spec_json TEXT NOT NULL);
CREATE TABLE outputs(idx INTEGER PRIMARY KEY, name TEXT NOT NULL, spec_json TEXT NOT NULL);
CREATE TABLE cases(idx INTEGER PRIMARY KEY, seed INTEGER NOT NULL, params_json TEXT NOT NULL, grid_json TEXT,
  status TEXT NOT NULL, attempts INTEGER NOT NULL DEFAULT 0, host TEXT, started_utc TEXT, ended_utc TEXT,
  wall_s REAL, exit_code INTEGER, error TEXT, run_status TEXT, outputs_json TEXT, run_dir TEXT);
CREATE TABLE attempts(case_idx INTEGER NOT NULL, attempt INTEGER NOT NULL, host TEXT NOT NULL, pid INTEGER,
  started_utc TEXT NOT NULL, ended_utc TEXT, status TEXT NOT NULL, exit_code INTEGER, error TEXT,
  counts INTEGER NOT NULL DEFAULT 1, run_dir TEXT, PRIMARY KEY(case_idx, attempt));
CREATE TABLE hosts(name TEXT PRIMARY KEY, prefix TEXT NOT NULL, slots INTEGER NOT NULL, status TEXT NOT NULL,
  lost_utc TEXT, lost_reason TEXT);
)sql";

// One prepared statement.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) {
      throw LedgerError(std::string("ledger: ") + sqlite3_errmsg(db) + " in: " + sql);
    }
  }
  ~Stmt() { sqlite3_finalize(s_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  Stmt& Bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& Bind(int i, const char* v) { return Bind(i, std::string(v)); }
  Stmt& Bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Stmt& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Stmt& Bind(int i, std::size_t v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Stmt& Bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Stmt& BindNull(int i) {
    sqlite3_bind_null(s_, i);
    return *this;
  }
  // true while there is a row.
  bool Step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw LedgerError(std::string("ledger: ") + sqlite3_errmsg(db_));
  }
  void Run() {
    while (Step()) {
    }
  }
  std::string Text(int c) const {
    const auto* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::int64_t Int(int c) const { return sqlite3_column_int64(s_, c); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_{nullptr};
};

sqlite3* OpenDb(const std::string& path, bool create) {
  sqlite3* db = nullptr;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_FULLMUTEX;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw LedgerError("cannot open the ledger " + path + ": " + msg);
  }
  sqlite3_busy_timeout(db, 10000);
  char* err = nullptr;
  // WAL: readers (edl batch --status, edl report) never block the writer;
  // synchronous FULL: every commit is on disk before it returns.
  if (sqlite3_exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;", nullptr, nullptr,
                   &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    sqlite3_close(db);
    throw LedgerError("cannot set up the ledger " + path + ": " + msg);
  }
  return db;
}

nlohmann::json ValueJson(const Value& v) {
  if (const double* d = std::get_if<double>(&v)) return *d;
  return std::get<std::string>(v);
}

}  // namespace

std::string UtcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

void Ledger::Exec(const std::string& sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "?";
    sqlite3_free(err);
    throw LedgerError("ledger: " + msg);
  }
}

Ledger::Ledger(Ledger&& o) noexcept : db_(o.db_) { o.db_ = nullptr; }
Ledger::~Ledger() {
  if (db_) sqlite3_close(db_);
}

Ledger Ledger::Create(const std::string& path, const Campaign& c) {
  if (fs::exists(path)) throw LedgerError("the ledger " + path + " exists already (use --resume)");
  Ledger l(OpenDb(path, true));
  l.Exec("BEGIN IMMEDIATE");
  try {
    l.Exec(kSchema);
    Stmt(l.db_,
         "INSERT INTO campaign(id,name,file_path,file_text,scenario_path,seed,mode,n_cases,created_utc,max_attempts,"
         "case_timeout_s) VALUES(1,?,?,?,?,?,?,?,?,?,?)")
        .Bind(1, c.name)
        .Bind(2, c.file)
        .Bind(3, c.file_text)
        .Bind(4, c.scenario)
        .Bind(5, static_cast<std::int64_t>(c.seed))
        .Bind(6, ModeName(c.mode))
        .Bind(7, c.cases)
        .Bind(8, UtcNow())
        .Bind(9, c.max_attempts)
        .Bind(10, c.timeout_s)
        .Run();
    std::size_t i = 0;
    for (const Axis& a : c.grid) {
      nlohmann::json v = nlohmann::json::array();
      for (const auto& x : a.values) v.push_back(ValueJson(x));
      Stmt(l.db_, "INSERT INTO inputs VALUES(?,?,?,?)").Bind(1, i++).Bind(2, a.key).Bind(3, "grid").Bind(4, nlohmann::json{{"values", v}}.dump()).Run();
    }
    if (c.mode == Mode::kList) {
      for (const auto& k : c.InputKeys()) Stmt(l.db_, "INSERT INTO inputs VALUES(?,?,?,?)").Bind(1, i++).Bind(2, k).Bind(3, "list").Bind(4, "{}").Run();
    }
    for (const Distribution& d : c.montecarlo) {
      for (const auto& k : d.keys) {
        Stmt(l.db_, "INSERT INTO inputs VALUES(?,?,?,?)").Bind(1, i++).Bind(2, k).Bind(3, KindName(d.kind)).Bind(4, d.spec_json).Run();
      }
    }
    i = 0;
    for (const OutputSpec& o : c.outputs) {
      Stmt(l.db_, "INSERT INTO outputs VALUES(?,?,?)").Bind(1, i++).Bind(2, o.name).Bind(3, o.spec_json).Run();
    }
    for (std::size_t k = 0; k < c.cases; ++k) {
      const Case cs = MakeCase(c, k);
      nlohmann::json p = nlohmann::json::object();
      for (const auto& [key, v] : cs.params) p[key] = ValueJson(v);
      Stmt s(l.db_, "INSERT INTO cases(idx,seed,params_json,grid_json,status) VALUES(?,?,?,?,'pending')");
      s.Bind(1, k).Bind(2, static_cast<std::int64_t>(cs.seed)).Bind(3, p.dump());
      if (c.mode == Mode::kGrid) {
        nlohmann::json g = nlohmann::json::object();
        for (std::size_t a = 0; a < c.grid.size(); ++a) g[c.grid[a].key] = cs.grid_index[a];
        s.Bind(4, g.dump());
      } else {
        s.BindNull(4);
      }
      s.Run();
    }
    for (const Host& h : c.hosts) {
      Stmt(l.db_, "INSERT INTO hosts VALUES(?,?,?,'up',NULL,NULL)").Bind(1, h.name).Bind(2, h.prefix_text).Bind(3, h.slots).Run();
    }
    l.Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(l.db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return l;
}

Ledger Ledger::Open(const std::string& path) {
  if (!fs::exists(path)) throw LedgerError("no ledger at " + path);
  Ledger l(OpenDb(path, false));
  Stmt s(l.db_, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name IN ('campaign','cases','attempts','hosts')");
  if (!s.Step() || s.Int(0) != 4) throw LedgerError(path + " is not a campaign ledger (tables missing)");
  return l;
}

std::string Ledger::CampaignText() const {
  Stmt s(db_, "SELECT file_text FROM campaign WHERE id=1");
  if (!s.Step()) throw LedgerError("the ledger has no campaign row");
  return s.Text(0);
}

std::string Ledger::CampaignPath() const {
  Stmt s(db_, "SELECT file_path FROM campaign WHERE id=1");
  if (!s.Step()) throw LedgerError("the ledger has no campaign row");
  return s.Text(0);
}

std::vector<CaseRow> Ledger::Cases() const {
  std::vector<CaseRow> out;
  Stmt s(db_,
         "SELECT c.idx, c.status, c.attempts, ifnull(c.host,''), ifnull(c.outputs_json,''), c.params_json, c.seed, "
         "ifnull(c.error,''), (SELECT count(*) FROM attempts a WHERE a.case_idx=c.idx) FROM cases c ORDER BY c.idx");
  while (s.Step()) {
    CaseRow r;
    r.index = static_cast<std::size_t>(s.Int(0));
    r.status = ParseStatus(s.Text(1));
    r.attempts = static_cast<int>(s.Int(2));
    r.host = s.Text(3);
    r.outputs_json = s.Text(4);
    r.params_json = s.Text(5);
    r.seed = static_cast<std::uint64_t>(s.Int(6));
    r.error = s.Text(7);
    r.attempt_rows = static_cast<int>(s.Int(8));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<Ledger::Running> Ledger::RunningAttempts() const {
  std::vector<Running> out;
  Stmt s(db_, "SELECT case_idx, attempt, host, ifnull(run_dir,'') FROM attempts WHERE status='running' ORDER BY case_idx");
  while (s.Step()) out.push_back({static_cast<std::size_t>(s.Int(0)), static_cast<int>(s.Int(1)), s.Text(2), s.Text(3)});
  return out;
}

void Ledger::StartAttempt(std::size_t index, int attempt, const std::string& host, long pid, const std::string& run_dir) {
  const std::string now = UtcNow();
  Exec("BEGIN IMMEDIATE");
  try {
    Stmt(db_, "INSERT INTO attempts(case_idx,attempt,host,pid,started_utc,status,run_dir) VALUES(?,?,?,?,?,'running',?)")
        .Bind(1, index).Bind(2, attempt).Bind(3, host).Bind(4, static_cast<std::int64_t>(pid)).Bind(5, now).Bind(6, run_dir)
        .Run();
    Stmt(db_, "UPDATE cases SET status='running', host=?, started_utc=?, run_dir=? WHERE idx=?")
        .Bind(1, host).Bind(2, now).Bind(3, run_dir).Bind(4, index).Run();
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void Ledger::EndAttempt(std::size_t index, int attempt, const AttemptEnd& e) {
  const std::string now = UtcNow();
  Exec("BEGIN IMMEDIATE");
  try {
    Stmt a(db_, "UPDATE attempts SET ended_utc=?, status=?, exit_code=?, error=?, counts=? WHERE case_idx=? AND attempt=?");
    a.Bind(1, now).Bind(2, e.status);
    if (e.exit_code) a.Bind(3, *e.exit_code);
    else a.BindNull(3);
    a.Bind(4, e.error).Bind(5, e.counts ? 1 : 0).Bind(6, index).Bind(7, attempt).Run();
    Stmt c(db_,
           "UPDATE cases SET status=?, attempts=attempts+?, ended_utc=?, wall_s=?, exit_code=?, error=?, run_status=?, "
           "outputs_json=? WHERE idx=?");
    c.Bind(1, CaseStatusName(e.case_status)).Bind(2, e.counts ? 1 : 0).Bind(3, now).Bind(4, e.wall_s);
    if (e.exit_code) c.Bind(5, *e.exit_code);
    else c.BindNull(5);
    c.Bind(6, e.error).Bind(7, e.run_status);
    if (e.outputs_json.empty()) c.BindNull(8);
    else c.Bind(8, e.outputs_json);
    c.Bind(9, index).Run();
    Exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void Ledger::SetHost(const std::string& name, const std::string& prefix, int slots, const std::string& status,
                     const std::string& reason) {
  Stmt s(db_,
         "INSERT INTO hosts(name,prefix,slots,status,lost_utc,lost_reason) VALUES(?,?,?,?,?,?) "
         "ON CONFLICT(name) DO UPDATE SET prefix=excluded.prefix, slots=excluded.slots, status=excluded.status, "
         "lost_utc=CASE WHEN excluded.status='lost' THEN excluded.lost_utc ELSE hosts.lost_utc END, "
         "lost_reason=CASE WHEN excluded.status='lost' THEN excluded.lost_reason ELSE hosts.lost_reason END");
  s.Bind(1, name).Bind(2, prefix).Bind(3, slots).Bind(4, status);
  if (status == "lost") s.Bind(5, UtcNow()).Bind(6, reason);
  else s.BindNull(5).BindNull(6);
  s.Run();
}

std::vector<std::pair<std::string, std::string>> Ledger::LostHosts() const {
  std::vector<std::pair<std::string, std::string>> out;
  Stmt s(db_, "SELECT name, ifnull(lost_reason,'') FROM hosts WHERE status='lost' ORDER BY name");
  while (s.Step()) out.emplace_back(s.Text(0), s.Text(1));
  return out;
}

}  // namespace edl::batch
