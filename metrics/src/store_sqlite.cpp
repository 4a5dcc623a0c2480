// The SQLite backend: opening a file (with the refusal rules), session writes and reads.
// Schema: schema.cpp. A killed writer is found by its pid (writer_pid) on the next open.

#include <sqlite3.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <memory>
#include <optional>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sqlite_util.h"
#include "store_backend.h"

namespace trocar::metrics::detail {

namespace fs = std::filesystem;

namespace {

bool process_alive(std::int64_t pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // exists, owned by someone else
}

class SqliteBackend final : public StoreBackend {
 public:
  SqliteBackend(std::string path, Store::Mode mode) : path_(std::move(path)), mode_(mode) {}
  ~SqliteBackend() override {
    if (db_) sqlite3_close_v2(db_);
  }
  SqliteBackend(const SqliteBackend&) = delete;
  SqliteBackend& operator=(const SqliteBackend&) = delete;

  Result<void> open();

  const char* name() const override { return "sqlite"; }
  int schema_version() override;
  int recovered_sessions() const override { return recovered_; }
  Result<std::int64_t> begin_session(const SessionDef& def, const std::string& station,
                                     const std::string& uuid) override;
  Result<void> end_session(std::int64_t session, const std::string& outcome, double duration_s,
                           const std::string& abort_reason) override;
  Result<void> begin_transaction() override { return exec("BEGIN IMMEDIATE", "cannot start a transaction"); }
  Result<void> commit() override { return exec("COMMIT", "cannot commit"); }
  Result<void> rollback() override { return exec("ROLLBACK", "cannot roll back"); }
  Result<void> begin_snapshot() override;
  void end_snapshot() override;
  Result<void> append_block(std::int64_t session, const RawSampleBlock& b) override;
  Result<void> append_event(std::int64_t session, const StoredEvent& e) override;
  Result<void> heartbeat(std::int64_t session, double last_t) override;
  Result<void> put_step_results(std::int64_t session, const std::vector<StepResult>& steps) override;
  Result<void> put_metrics(std::int64_t session, const std::vector<MetricValue>& values) override;
  Result<void> put_score(std::int64_t session, const StoredScore& score) override;
  Result<void> put_counter(std::int64_t session, const StoredCounter& c) override;
  Result<void> set_max_page_count(std::int64_t pages) override;
  Result<std::optional<std::int64_t>> insert_imported(const SessionInfo& info) override;
  Result<std::vector<SessionInfo>> sessions(const SessionFilter& filter) override;
  Result<SessionInfo> session(std::int64_t id) override;
  Result<std::optional<std::int64_t>> find_session(const std::string& station, const std::string& uuid) override;
  Result<std::vector<RawSampleBlock>> blocks(std::int64_t session) override;
  Result<std::vector<StoredEvent>> events(std::int64_t session) override;
  Result<std::vector<StepResult>> step_results(std::int64_t session) override;
  Result<std::vector<MetricValue>> metrics(std::int64_t session) override;
  Result<std::optional<StoredScore>> score(std::int64_t session) override;
  Result<std::vector<StoredCounter>> counters(std::int64_t session) override;
  Result<std::string> integrity_check() override;
  sqlite3* sqlite_handle() const override { return db_; }

 private:
  Result<void> exec(const char* sql, const char* what);
  Result<void> recover_abandoned();
  Result<std::int64_t> add_trainee_and_scenario(const std::string& trainee, const std::string& scenario,
                                                const std::string& version, const std::string& hash);
  Result<void> add_instruments(std::int64_t id, const std::vector<std::string>& names);

  sqlite3* db_ = nullptr;
  std::string path_;
  Store::Mode mode_;
  int recovered_ = 0;
  bool snapshot_ = false;  // begin_snapshot opened a read transaction
};

Result<void> SqliteBackend::exec(const char* sql, const char* what) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    sqlite3_free(msg);
    return make_error(path_, describe(db_, what));
  }
  return {};
}

Result<void> SqliteBackend::open() {
  const std::string& path = path_;
  const bool read_only = mode_ == Store::Mode::ReadOnly;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (exists) {
    if (fs::is_directory(path, ec)) return make_error(path, "is a folder, not a database file");
    if (!fs::is_regular_file(path, ec)) return make_error(path, "is not a regular file");
    // a non-empty file must start with SQLite's magic string; anything else is someone's data
    const auto size = fs::file_size(path, ec);
    if (!ec && size > 0) {
      char magic[16] = {};
      std::ifstream in(path, std::ios::binary);
      in.read(magic, sizeof magic);
      if (!in || std::memcmp(magic, "SQLite format 3", 16) != 0)
        return make_error(path, "not a SQLite database; refusing to open it (the file was left untouched)");
    }
  } else {
    if (read_only) return make_error(path, "no session database here (run a session first, or pass --db)");
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty() && !fs::exists(parent, ec)) {
      fs::create_directories(parent, ec);
      if (ec) return make_error(path, "cannot create the folder " + parent.string() + ": " + ec.message());
    }
    if (!parent.empty() && !fs::is_directory(parent, ec))
      return make_error(path, parent.string() + " is not a folder");
    if (::access(parent.empty() ? "." : parent.c_str(), W_OK) != 0)
      return make_error(path, "cannot write in the folder " + (parent.empty() ? std::string(".") : parent.string()) +
                                  ": " + std::strerror(errno));
  }

  const int flags = read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK)
    return make_error(path, describe(db_, "cannot open the database"));
  sqlite3_extended_result_codes(db_, 0);
  sqlite3_busy_timeout(db_, 5000);

  // reading the schema catalogue touches page 1: a damaged or foreign file fails here
  int tables = 0;
  {
    Stmt st(db_, "SELECT count(*) FROM sqlite_master");
    if (!st.ok() || st.step() != SQLITE_ROW)
      return make_error(path, describe(db_, "refusing to open a damaged database (the file was left untouched)"));
    tables = static_cast<int>(st.i64(0));
  }
  std::int64_t app_id = 0;
  int version = 0;
  {
    Stmt a(db_, "PRAGMA application_id");
    if (a.ok() && a.step() == SQLITE_ROW) app_id = a.i64(0);
    Stmt v(db_, "PRAGMA user_version");
    if (v.ok() && v.step() == SQLITE_ROW) version = static_cast<int>(v.i64(0));
  }
  if (app_id != 0 && app_id != kApplicationId)
    return make_error(path, "a SQLite database of another application (application_id " + std::to_string(app_id) +
                                "); refusing to use it");
  if (app_id == 0 && tables > 0)
    return make_error(path, "a SQLite database that is not a Trocar session database (it has " +
                                std::to_string(tables) + " schema objects and no Trocar application id); refusing to use it");
  if (version > kSchemaVersion)
    return make_error(path, "database schema version " + std::to_string(version) +
                                " is newer than this trocar supports (" + std::to_string(kSchemaVersion) +
                                "); use a newer trocar or another --db");

  if (read_only) {
    if (version < 1) return make_error(path, "empty database (no sessions recorded)");
    return {};
  }
  // a new file gets 16 KiB pages: five 50-sample blocks (3.1 kB each) fill a page almost exactly,
  // where 4 KiB pages would hold one block each and waste a quarter of the file
  if (tables == 0 && version == 0)
    if (auto r = exec("PRAGMA page_size = 16384", "cannot set the page size"); !r) return r;
  // WAL: readers never block the writer and a killed writer leaves a consistent file
  {
    Stmt j(db_, "PRAGMA journal_mode=WAL");
    if (!j.ok() || j.step() != SQLITE_ROW) return make_error(path, describe(db_, "cannot switch to WAL mode"));
    if (j.text(0) != "wal") return make_error(path, "cannot switch to WAL mode (journal mode is " + j.text(0) + ")");
  }
  // NORMAL in WAL mode: every commit survives a killed process; only power loss may lose the last ones
  if (auto r = exec("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;", "cannot configure the connection"); !r)
    return r;
  if (auto r = migrate(db_, kSchemaVersion, path); !r) return r;
  return recover_abandoned();
}

int SqliteBackend::schema_version() {
  Stmt v(db_, "PRAGMA user_version");
  return v.ok() && v.step() == SQLITE_ROW ? static_cast<int>(v.i64(0)) : -1;
}

Result<void> SqliteBackend::recover_abandoned() {
  struct Open {
    std::int64_t id, pid;
    double heartbeat;
  };
  std::vector<Open> open;
  {
    Stmt st(db_, "SELECT id, coalesce(writer_pid, 0), coalesce(heartbeat_unix, start_unix) FROM sessions "
                 "WHERE outcome = 'running'");
    while (st.ok() && st.step() == SQLITE_ROW) open.push_back({st.i64(0), st.i64(1), st.f64(2)});
  }
  const double now = unix_now();
  for (const auto& o : open) {
    const bool alive = process_alive(o.pid);
    const bool stale = now - o.heartbeat > kHeartbeatStale_s;
    if (alive && !stale) continue;  // still being written (perhaps by this very process)
    const std::string reason =
        alive ? "no heartbeat from writer process " + std::to_string(o.pid) + " for " +
                    std::to_string(static_cast<long>(now - o.heartbeat)) + " s; recovered on next open"
              : "writer process " + std::to_string(o.pid) +
                    " ended without closing the session (crash or kill); recovered on next open";
    Stmt up(db_,
            "UPDATE sessions SET outcome = 'aborted', abort_reason = ?2, end_unix = coalesce(heartbeat_unix, start_unix), "
            "duration_s = max(duration_s, coalesce((SELECT max(t1) FROM sample_blocks WHERE session_id = ?1), 0), "
            "coalesce((SELECT max(t) FROM events WHERE session_id = ?1), 0)) "
            "WHERE id = ?1 AND outcome = 'running'");
    up.bind(1, o.id).bind(2, reason);
    if (up.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot mark session " + std::to_string(o.id) + " aborted"));
    ++recovered_;
  }
  return {};
}

// ---- writing ----

Result<void> SqliteBackend::begin_snapshot() {
  snapshot_ = false;
  if (sqlite3_get_autocommit(db_) == 0) return {};  // already inside the caller's transaction
  if (auto r = exec("BEGIN", "cannot start a read transaction"); !r) return r;
  snapshot_ = true;
  return {};
}

void SqliteBackend::end_snapshot() {
  if (snapshot_) sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr);
  snapshot_ = false;
}

Result<void> SqliteBackend::set_max_page_count(std::int64_t pages) {
  const std::string sql = "PRAGMA max_page_count = " + std::to_string(pages);
  return exec(sql.c_str(), "cannot set max_page_count");
}

Result<std::int64_t> SqliteBackend::add_trainee_and_scenario(const std::string& trainee, const std::string& scenario,
                                                             const std::string& version, const std::string& hash) {
  {
    Stmt st(db_, "INSERT INTO trainees(name, created_unix) VALUES(?1, ?2) ON CONFLICT(name) DO NOTHING");
    st.bind(1, trainee).bind(2, unix_now());
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot add trainee"));
  }
  {
    Stmt st(db_, "INSERT INTO scenarios(name, version, content_hash) VALUES(?1, ?2, ?3) ON CONFLICT DO NOTHING");
    st.bind(1, scenario).bind(2, version).bind(3, hash);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot add scenario"));
  }
  return std::int64_t{0};
}

Result<void> SqliteBackend::add_instruments(std::int64_t id, const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    Stmt st(db_, "INSERT INTO instruments(session_id, idx, name) VALUES(?1, ?2, ?3)");
    st.bind(1, id).bind(2, static_cast<int>(i)).bind(3, names[i]);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot add instrument"));
  }
  return {};
}

Result<std::int64_t> SqliteBackend::begin_session(const SessionDef& def, const std::string& station,
                                                  const std::string& uuid) {
  if (mode_ == Store::Mode::ReadOnly) return make_error(path_, "opened read-only");
  if (auto r = begin_transaction(); !r) return r.error();
  auto body = [&]() -> Result<std::int64_t> {
    if (auto r = add_trainee_and_scenario(def.trainee, def.scenario, def.scenario_version, def.scenario_hash); !r)
      return r;
    Stmt st(db_,
            "INSERT INTO sessions(trainee_id, scenario_id, start_unix, device, engine_version, sample_rate_hz, "
            "scoring_rules, metric_settings, writer_pid, heartbeat_unix, station_id, session_uuid) VALUES("
            "(SELECT id FROM trainees WHERE name = ?1), "
            "(SELECT id FROM scenarios WHERE name = ?2 AND version = ?3 AND content_hash = ?4), "
            "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?5, ?12, ?13)");
    st.bind(1, def.trainee).bind(2, def.scenario).bind(3, def.scenario_version).bind(4, def.scenario_hash);
    st.bind(5, unix_now()).bind(6, def.device).bind(7, def.engine_version.empty() ? std::string(TROCAR_VERSION) : def.engine_version);
    st.bind(8, def.sample_rate_hz).bind(9, def.scoring_rules_json).bind(10, def.metric_settings_json);
    st.bind(11, static_cast<std::int64_t>(::getpid())).bind(12, station).bind(13, uuid);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot add session"));
    const std::int64_t id = sqlite3_last_insert_rowid(db_);
    if (auto r = add_instruments(id, def.instruments); !r) return r.error();
    if (auto r = commit(); !r) return r.error();
    return id;
  };
  auto r = body();
  if (!r) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  return r;
}

Result<std::optional<std::int64_t>> SqliteBackend::find_session(const std::string& station, const std::string& uuid) {
  Stmt st(db_, "SELECT id FROM sessions WHERE station_id = ?1 AND session_uuid = ?2");
  st.bind(1, station).bind(2, uuid);
  const int rc = st.step();
  if (rc == SQLITE_ROW) return std::optional<std::int64_t>{st.i64(0)};
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot look up session " + uuid));
  return std::optional<std::int64_t>{};
}

Result<std::optional<std::int64_t>> SqliteBackend::insert_imported(const SessionInfo& in) {
  // inside the caller's BEGIN IMMEDIATE: no other writer can add the same session in between
  auto found = find_session(in.station, in.uuid);
  if (!found) return found.error();
  if (*found) return std::optional<std::int64_t>{};
  if (auto r = add_trainee_and_scenario(in.trainee, in.scenario, in.scenario_version, in.scenario_hash); !r)
    return r.error();
  Stmt st(db_,
          "INSERT INTO sessions(trainee_id, scenario_id, start_unix, end_unix, duration_s, device, engine_version, "
          "outcome, abort_reason, sample_rate_hz, scoring_rules, metric_settings, heartbeat_unix, station_id, "
          "session_uuid) VALUES("
          "(SELECT id FROM trainees WHERE name = ?1), "
          "(SELECT id FROM scenarios WHERE name = ?2 AND version = ?3 AND content_hash = ?4), "
          "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?6, ?15, ?16)");
  st.bind(1, in.trainee).bind(2, in.scenario).bind(3, in.scenario_version).bind(4, in.scenario_hash);
  st.bind(5, in.start_unix);
  if (in.end_unix) st.bind(6, *in.end_unix); else st.bind_null(6);
  st.bind(7, in.duration_s).bind(8, in.device).bind(9, in.engine_version).bind(10, in.outcome);
  st.bind(11, in.abort_reason).bind(12, in.sample_rate_hz).bind(13, in.scoring_rules_json);
  st.bind(14, in.metric_settings_json).bind(15, in.station).bind(16, in.uuid);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot add session " + in.uuid));
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  if (auto r = add_instruments(id, in.instruments); !r) return r.error();
  return std::optional<std::int64_t>{id};
}

Result<void> SqliteBackend::end_session(std::int64_t session, const std::string& outcome, double duration_s,
                                        const std::string& abort_reason) {
  Stmt st(db_, "UPDATE sessions SET outcome = ?2, end_unix = ?3, duration_s = ?4, abort_reason = ?5, "
               "heartbeat_unix = ?3 WHERE id = ?1");
  st.bind(1, session).bind(2, outcome).bind(3, unix_now()).bind(4, duration_s).bind(5, abort_reason);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot end session"));
  if (sqlite3_changes(db_) != 1) return make_error(path_, "no session " + std::to_string(session));
  return {};
}

Result<void> SqliteBackend::append_block(std::int64_t session, const RawSampleBlock& b) {
  Stmt st(db_, "INSERT INTO sample_blocks(session_id, instrument, t0, t1, count, format, data) "
               "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  st.bind(1, session).bind(2, b.instrument).bind(3, b.t0).bind(4, b.t1);
  st.bind(5, b.count).bind(6, b.format).bind_blob(7, b.data.data(), b.data.size());
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store samples"));
  return {};
}

Result<void> SqliteBackend::append_event(std::int64_t session, const StoredEvent& e) {
  Stmt st(db_, "INSERT INTO events(session_id, t, type, payload) VALUES(?1, ?2, ?3, ?4)");
  st.bind(1, session).bind(2, e.t).bind(3, e.type).bind(4, e.payload_json);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store event"));
  return {};
}

Result<void> SqliteBackend::heartbeat(std::int64_t session, double last_t) {
  Stmt st(db_, "UPDATE sessions SET heartbeat_unix = ?2, duration_s = max(duration_s, ?3) WHERE id = ?1");
  st.bind(1, session).bind(2, unix_now()).bind(3, last_t);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot update session heartbeat"));
  return {};
}

Result<void> SqliteBackend::put_step_results(std::int64_t session, const std::vector<StepResult>& steps) {
  for (const auto& s : steps) {
    Stmt st(db_, "INSERT OR REPLACE INTO step_results(session_id, ord, name, t_start, t_end, completed) "
                 "VALUES(?1, ?2, ?3, ?4, ?5, ?6)");
    st.bind(1, session).bind(2, s.order).bind(3, s.name).bind(4, s.t_start).bind(5, s.t_end).bind(6, s.completed ? 1 : 0);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store step result"));
  }
  return {};
}

Result<void> SqliteBackend::put_metrics(std::int64_t session, const std::vector<MetricValue>& values) {
  for (const auto& m : values) {
    Stmt st(db_, "INSERT OR REPLACE INTO metric_values(session_id, name, instrument, value, unit, source) "
                 "VALUES(?1, ?2, ?3, ?4, ?5, ?6)");
    st.bind(1, session).bind(2, m.name).bind(3, m.instrument);
    if (std::isfinite(m.value)) st.bind(4, m.value); else st.bind_null(4);
    st.bind(5, m.unit).bind(6, m.source);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store metric " + m.name));
  }
  return {};
}

Result<void> SqliteBackend::put_score(std::int64_t session, const StoredScore& r) {
  Stmt st(db_, "INSERT OR REPLACE INTO scores(session_id, score, passed, critical_failure, critical_reason, "
               "fls_raw, fls_normalized, details) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  st.bind(1, session).bind(2, r.score).bind(3, r.passed ? 1 : 0).bind(4, r.critical_failure ? 1 : 0).bind(5, r.critical_reason);
  if (r.fls_raw) st.bind(6, *r.fls_raw); else st.bind_null(6);
  if (r.fls_normalized) st.bind(7, *r.fls_normalized); else st.bind_null(7);
  st.bind(8, r.details_json);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store score"));
  return {};
}

Result<void> SqliteBackend::put_counter(std::int64_t session, const StoredCounter& c) {
  Stmt st(db_, "INSERT INTO perf_counters(session_id, t, name, value) VALUES(?1, ?2, ?3, ?4)");
  st.bind(1, session).bind(2, c.t).bind(3, c.name).bind(4, c.value);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store counter " + c.name));
  return {};
}

// ---- reading ----

namespace {
constexpr const char* kSessionSelect =
    "SELECT s.id, t.name, c.name, c.version, c.content_hash, s.start_unix, s.end_unix, s.duration_s, s.device, "
    "s.engine_version, s.outcome, s.abort_reason, s.sample_rate_hz, s.scoring_rules, s.metric_settings, "
    "sc.score, sc.passed, s.station_id, coalesce(s.session_uuid, '') FROM sessions s "
    "JOIN trainees t ON t.id = s.trainee_id "
    "JOIN scenarios c ON c.id = s.scenario_id LEFT JOIN scores sc ON sc.session_id = s.id ";

SessionInfo read_session_row(const Stmt& st) {
  SessionInfo s;
  s.id = st.i64(0);
  s.trainee = st.text(1);
  s.scenario = st.text(2);
  s.scenario_version = st.text(3);
  s.scenario_hash = st.text(4);
  s.start_unix = st.f64(5);
  if (!st.is_null(6)) s.end_unix = st.f64(6);
  s.duration_s = st.f64(7);
  s.device = st.text(8);
  s.engine_version = st.text(9);
  s.outcome = st.text(10);
  s.abort_reason = st.text(11);
  s.sample_rate_hz = st.f64(12);
  s.scoring_rules_json = st.text(13);
  s.metric_settings_json = st.text(14);
  if (!st.is_null(15)) s.score = st.f64(15);
  if (!st.is_null(16)) s.passed = st.i64(16) != 0;
  s.station = st.text(17);
  s.uuid = st.text(18);
  return s;
}
}  // namespace

Result<std::vector<SessionInfo>> SqliteBackend::sessions(const SessionFilter& f) {
  std::string sql = std::string(kSessionSelect) + "WHERE (?1 IS NULL OR t.name = ?1) AND (?2 IS NULL OR c.name = ?2) "
                                                  "ORDER BY s.start_unix, s.id";
  Stmt st(db_, sql.c_str());
  if (!st.ok()) return make_error(path_, describe(db_, "cannot list sessions"));
  if (f.trainee) st.bind(1, *f.trainee);
  if (f.scenario) st.bind(2, *f.scenario);
  std::vector<SessionInfo> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) out.push_back(read_session_row(st));
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot list sessions"));
  for (auto& s : out) {
    Stmt in(db_, "SELECT name FROM instruments WHERE session_id = ?1 ORDER BY idx");
    in.bind(1, s.id);
    while (in.step() == SQLITE_ROW) s.instruments.push_back(in.text(0));
  }
  return out;
}

Result<SessionInfo> SqliteBackend::session(std::int64_t id) {
  std::string sql = std::string(kSessionSelect) + "WHERE s.id = ?1";
  Stmt st(db_, sql.c_str());
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read session"));
  st.bind(1, id);
  const int rc = st.step();
  if (rc == SQLITE_DONE) return make_error(path_, "no session " + std::to_string(id));
  if (rc != SQLITE_ROW) return make_error(path_, describe(db_, "cannot read session"));
  SessionInfo s = read_session_row(st);
  Stmt in(db_, "SELECT name FROM instruments WHERE session_id = ?1 ORDER BY idx");
  in.bind(1, s.id);
  while (in.step() == SQLITE_ROW) s.instruments.push_back(in.text(0));
  return s;
}

Result<std::vector<RawSampleBlock>> SqliteBackend::blocks(std::int64_t session) {
  Stmt st(db_, "SELECT instrument, t0, t1, count, format, data FROM sample_blocks WHERE session_id = ?1 "
               "ORDER BY t0, instrument, id");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read samples"));
  st.bind(1, session);
  std::vector<RawSampleBlock> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) {
    RawSampleBlock b;
    // range-checked before narrowing: an altered row must not wrap into a valid-looking value
    const std::int64_t instrument = st.i64(0), format = st.i64(4);
    b.instrument = static_cast<int>(std::clamp<std::int64_t>(instrument, -1, 256));
    b.t0 = st.f64(1);
    b.t1 = st.f64(2);
    b.count = st.i64(3);
    b.format = static_cast<int>(std::clamp<std::int64_t>(format, -1, 1 << 16));
    const auto* p = static_cast<const unsigned char*>(st.blob(5));
    b.data.assign(p, p + (p ? st.bytes(5) : 0));
    out.push_back(std::move(b));
  }
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read samples"));
  return out;
}

Result<std::vector<StoredEvent>> SqliteBackend::events(std::int64_t session) {
  Stmt st(db_, "SELECT t, type, payload FROM events WHERE session_id = ?1 ORDER BY t, id");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read events"));
  st.bind(1, session);
  std::vector<StoredEvent> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) out.push_back({st.f64(0), st.text(1), st.text(2)});
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read events"));
  return out;
}

Result<std::vector<StepResult>> SqliteBackend::step_results(std::int64_t session) {
  Stmt st(db_, "SELECT name, t_start, t_end, completed, ord FROM step_results WHERE session_id = ?1 ORDER BY ord, t_start");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read step results"));
  st.bind(1, session);
  std::vector<StepResult> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW)
    out.push_back({st.text(0), st.f64(1), st.f64(2), st.i64(3) != 0,
                   static_cast<int>(std::clamp<std::int64_t>(st.i64(4), -1, 1 << 20))});
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read step results"));
  return out;
}

Result<std::vector<MetricValue>> SqliteBackend::metrics(std::int64_t session) {
  Stmt st(db_, "SELECT name, instrument, value, unit, source FROM metric_values WHERE session_id = ?1 "
               "ORDER BY source, rowid");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read metrics"));
  st.bind(1, session);
  std::vector<MetricValue> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) {
    MetricValue m;
    m.name = st.text(0);
    m.instrument = static_cast<int>(std::clamp<std::int64_t>(st.i64(1), -1, 1 << 16));  // no narrowing wrap
    m.value = st.is_null(2) ? std::nan("") : st.f64(2);
    m.unit = st.text(3);
    m.source = st.text(4);
    out.push_back(std::move(m));
  }
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read metrics"));
  return out;
}

Result<std::optional<StoredScore>> SqliteBackend::score(std::int64_t session) {
  Stmt st(db_, "SELECT score, passed, critical_failure, critical_reason, fls_raw, fls_normalized, details "
               "FROM scores WHERE session_id = ?1");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read score"));
  st.bind(1, session);
  const int rc = st.step();
  if (rc == SQLITE_DONE) return std::optional<StoredScore>{};
  if (rc != SQLITE_ROW) return make_error(path_, describe(db_, "cannot read score"));
  StoredScore s;
  s.score = st.f64(0);
  s.passed = st.i64(1) != 0;
  s.critical_failure = st.i64(2) != 0;
  s.critical_reason = st.text(3);
  if (!st.is_null(4)) s.fls_raw = st.f64(4);
  if (!st.is_null(5)) s.fls_normalized = st.f64(5);
  s.details_json = st.text(6);
  return std::optional<StoredScore>{s};
}

Result<std::vector<StoredCounter>> SqliteBackend::counters(std::int64_t session) {
  Stmt st(db_, "SELECT t, name, value FROM perf_counters WHERE session_id = ?1 ORDER BY rowid");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read counters"));
  st.bind(1, session);
  std::vector<StoredCounter> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) out.push_back({st.f64(0), st.text(1), st.f64(2)});
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read counters"));
  return out;
}

Result<std::string> SqliteBackend::integrity_check() {
  Stmt st(db_, "PRAGMA integrity_check");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot run integrity_check"));
  std::string out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) {
    if (!out.empty()) out += "; ";
    out += st.text(0);
  }
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "integrity_check failed"));
  return out;
}

}  // namespace

Result<std::unique_ptr<StoreBackend>> open_sqlite(const std::string& path, Store::Mode mode) {
  auto b = std::make_unique<SqliteBackend>(path, mode);
  if (auto r = b->open(); !r) return r.error();
  return std::unique_ptr<StoreBackend>(std::move(b));
}

}  // namespace trocar::metrics::detail
