// Store: opening (with the refusal rules), session writes and reads. Schema: schema.cpp.
#include "trocar/metrics/store.h"

#include <sqlite3.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "sample_codec.h"
#include "sqlite_util.h"

namespace trocar::metrics {

using detail::describe;
using detail::Stmt;
namespace fs = std::filesystem;

namespace {

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

// a session whose writer has not sent a heartbeat for this long is abandoned even if a process
// with its pid exists (pids are reused)
constexpr double kHeartbeatStale_s = 30.0;

bool process_alive(std::int64_t pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // exists, owned by someone else
}

}  // namespace

std::string Store::default_path() {
  if (const char* p = std::getenv("TROCAR_DB"); p && *p) return p;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x && *x) return std::string(x) + "/trocar/sessions.db";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.local/share/trocar/sessions.db";
  return "trocar-sessions.db";
}

Store::Store(Store&& o) noexcept : db_(o.db_), path_(std::move(o.path_)), mode_(o.mode_), recovered_(o.recovered_) {
  o.db_ = nullptr;
}

Store& Store::operator=(Store&& o) noexcept {
  if (this != &o) {
    if (db_) sqlite3_close_v2(db_);
    db_ = o.db_;
    path_ = std::move(o.path_);
    mode_ = o.mode_;
    recovered_ = o.recovered_;
    o.db_ = nullptr;
  }
  return *this;
}

Store::~Store() {
  if (db_) sqlite3_close_v2(db_);
}

Result<void> Store::exec(const char* sql, const char* what) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    sqlite3_free(msg);
    return make_error(path_, describe(db_, what));
  }
  return {};
}

Result<Store> Store::open(const std::string& path, Mode mode) {
  if (path.empty()) return make_error("database", "empty path");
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
    if (mode == Mode::ReadOnly) return make_error(path, "no session database here (run a session first, or pass --db)");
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

  Store s;
  s.path_ = path;
  s.mode_ = mode;
  const int flags = mode == Mode::ReadOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &s.db_, flags, nullptr) != SQLITE_OK) {
    std::string msg = describe(s.db_, "cannot open the database");
    return make_error(path, msg);
  }
  sqlite3_extended_result_codes(s.db_, 0);
  sqlite3_busy_timeout(s.db_, 5000);

  // reading the schema catalogue touches page 1: a damaged or foreign file fails here
  int tables = 0;
  {
    Stmt st(s.db_, "SELECT count(*) FROM sqlite_master");
    if (!st.ok() || st.step() != SQLITE_ROW)
      return make_error(path, describe(s.db_, "refusing to open a damaged database (the file was left untouched)"));
    tables = static_cast<int>(st.i64(0));
  }
  std::int64_t app_id = 0;
  int version = 0;
  {
    Stmt a(s.db_, "PRAGMA application_id");
    if (a.ok() && a.step() == SQLITE_ROW) app_id = a.i64(0);
    Stmt v(s.db_, "PRAGMA user_version");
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

  if (mode == Mode::ReadOnly) {
    if (version < 1) return make_error(path, "empty database (no sessions recorded)");
    return s;
  }
  // a new file gets 16 KiB pages: five 50-sample blocks (3.1 kB each) fill a page almost exactly,
  // where 4 KiB pages would hold one block each and waste a quarter of the file
  if (tables == 0 && version == 0)
    if (auto r = s.exec("PRAGMA page_size = 16384", "cannot set the page size"); !r) return r.error();
  // WAL: readers never block the writer and a killed writer leaves a consistent file
  {
    Stmt j(s.db_, "PRAGMA journal_mode=WAL");
    if (!j.ok() || j.step() != SQLITE_ROW) return make_error(path, describe(s.db_, "cannot switch to WAL mode"));
    if (j.text(0) != "wal") return make_error(path, "cannot switch to WAL mode (journal mode is " + j.text(0) + ")");
  }
  // NORMAL in WAL mode: every commit survives a killed process; only power loss may lose the last ones
  if (auto r = s.exec("PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;", "cannot configure the connection"); !r)
    return r.error();
  if (auto r = migrate(s.db_, kSchemaVersion, path); !r) return r.error();
  if (auto r = s.recover_abandoned(); !r) return r.error();
  return s;
}

int Store::schema_version() const {
  Stmt v(db_, "PRAGMA user_version");
  return v.ok() && v.step() == SQLITE_ROW ? static_cast<int>(v.i64(0)) : -1;
}

Result<void> Store::recover_abandoned() {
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

Result<void> Store::begin_transaction() { return exec("BEGIN IMMEDIATE", "cannot start a transaction"); }
Result<void> Store::commit() { return exec("COMMIT", "cannot commit"); }
Result<void> Store::rollback() { return exec("ROLLBACK", "cannot roll back"); }

Result<void> Store::set_max_page_count(std::int64_t pages) {
  const std::string sql = "PRAGMA max_page_count = " + std::to_string(pages);
  return exec(sql.c_str(), "cannot set max_page_count");
}

Result<std::int64_t> Store::begin_session(const SessionDef& def) {
  if (mode_ == Mode::ReadOnly) return make_error(path_, "opened read-only");
  if (def.instruments.size() > static_cast<std::size_t>(kMaxInstruments))
    return make_error(path_, "at most " + std::to_string(kMaxInstruments) + " instruments per session");
  if (auto r = begin_transaction(); !r) return r.error();
  auto fail = [&](const std::string& what) -> Error {
    Error e = make_error(path_, describe(db_, what));
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    return e;
  };
  const double now = unix_now();
  {
    Stmt st(db_, "INSERT INTO trainees(name, created_unix) VALUES(?1, ?2) ON CONFLICT(name) DO NOTHING");
    st.bind(1, def.trainee).bind(2, now);
    if (st.step() != SQLITE_DONE) return fail("cannot add trainee");
  }
  {
    Stmt st(db_, "INSERT INTO scenarios(name, version, content_hash) VALUES(?1, ?2, ?3) ON CONFLICT DO NOTHING");
    st.bind(1, def.scenario).bind(2, def.scenario_version).bind(3, def.scenario_hash);
    if (st.step() != SQLITE_DONE) return fail("cannot add scenario");
  }
  std::int64_t id = 0;
  {
    Stmt st(db_,
            "INSERT INTO sessions(trainee_id, scenario_id, start_unix, device, engine_version, sample_rate_hz, "
            "scoring_rules, metric_settings, writer_pid, heartbeat_unix) VALUES("
            "(SELECT id FROM trainees WHERE name = ?1), "
            "(SELECT id FROM scenarios WHERE name = ?2 AND version = ?3 AND content_hash = ?4), "
            "?5, ?6, ?7, ?8, ?9, ?10, ?11, ?5)");
    st.bind(1, def.trainee).bind(2, def.scenario).bind(3, def.scenario_version).bind(4, def.scenario_hash);
    st.bind(5, now).bind(6, def.device).bind(7, def.engine_version.empty() ? std::string(TROCAR_VERSION) : def.engine_version);
    st.bind(8, def.sample_rate_hz).bind(9, def.scoring_rules_json).bind(10, def.metric_settings_json);
    st.bind(11, static_cast<std::int64_t>(::getpid()));
    if (st.step() != SQLITE_DONE) return fail("cannot add session");
    id = sqlite3_last_insert_rowid(db_);
  }
  for (std::size_t i = 0; i < def.instruments.size(); ++i) {
    Stmt st(db_, "INSERT INTO instruments(session_id, idx, name) VALUES(?1, ?2, ?3)");
    st.bind(1, id).bind(2, static_cast<int>(i)).bind(3, def.instruments[i]);
    if (st.step() != SQLITE_DONE) return fail("cannot add instrument");
  }
  if (auto r = commit(); !r) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    return r.error();
  }
  return id;
}

Result<void> Store::end_session(std::int64_t session, const std::string& outcome, double duration_s,
                                const std::string& abort_reason) {
  if (outcome != "completed" && outcome != "failed" && outcome != "aborted")
    return make_error(path_, "session outcome must be completed, failed or aborted, not '" + outcome + "'");
  Stmt st(db_, "UPDATE sessions SET outcome = ?2, end_unix = ?3, duration_s = ?4, abort_reason = ?5, "
               "heartbeat_unix = ?3 WHERE id = ?1");
  st.bind(1, session).bind(2, outcome).bind(3, unix_now()).bind(4, duration_s).bind(5, abort_reason);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot end session"));
  if (sqlite3_changes(db_) != 1) return make_error(path_, "no session " + std::to_string(session));
  return {};
}

Result<void> Store::append_sample_block(std::int64_t session, const ToolSample* samples, std::size_t n) {
  if (n == 0) return {};
  static thread_local std::vector<unsigned char> buf;
  detail::pack_samples(samples, n, buf);
  Stmt st(db_, "INSERT INTO sample_blocks(session_id, instrument, t0, t1, count, format, data) "
               "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  st.bind(1, session).bind(2, static_cast<int>(samples[0].instrument)).bind(3, samples[0].t).bind(4, samples[n - 1].t);
  st.bind(5, static_cast<std::int64_t>(n)).bind(6, detail::kSampleFormat).bind_blob(7, buf.data(), buf.size());
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store samples"));
  return {};
}

Result<void> Store::append_event(std::int64_t session, const StoredEvent& e) {
  Stmt st(db_, "INSERT INTO events(session_id, t, type, payload) VALUES(?1, ?2, ?3, ?4)");
  st.bind(1, session).bind(2, e.t).bind(3, e.type).bind(4, e.payload_json.empty() ? std::string("{}") : e.payload_json);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store event"));
  return {};
}

Result<void> Store::heartbeat(std::int64_t session, double last_t) {
  Stmt st(db_, "UPDATE sessions SET heartbeat_unix = ?2, duration_s = max(duration_s, ?3) WHERE id = ?1");
  st.bind(1, session).bind(2, unix_now()).bind(3, last_t);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot update session heartbeat"));
  return {};
}

Result<void> Store::put_step_results(std::int64_t session, const std::vector<StepResult>& steps) {
  for (const auto& s : steps) {
    Stmt st(db_, "INSERT OR REPLACE INTO step_results(session_id, ord, name, t_start, t_end, completed) "
                 "VALUES(?1, ?2, ?3, ?4, ?5, ?6)");
    st.bind(1, session).bind(2, s.order).bind(3, s.name).bind(4, s.t_start).bind(5, s.t_end).bind(6, s.completed ? 1 : 0);
    if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store step result"));
  }
  return {};
}

Result<void> Store::put_metrics(std::int64_t session, const std::vector<MetricValue>& values) {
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

Result<void> Store::put_score(std::int64_t session, const ScoreResult& r) {
  Stmt st(db_, "INSERT OR REPLACE INTO scores(session_id, score, passed, critical_failure, critical_reason, "
               "fls_raw, fls_normalized, details) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  st.bind(1, session).bind(2, r.score).bind(3, r.passed ? 1 : 0).bind(4, r.critical_failure ? 1 : 0).bind(5, r.critical_reason);
  if (r.fls_raw) st.bind(6, *r.fls_raw); else st.bind_null(6);
  if (r.fls_normalized) st.bind(7, *r.fls_normalized); else st.bind_null(7);
  st.bind(8, to_json(r).dump());
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store score"));
  return {};
}

Result<void> Store::put_counter(std::int64_t session, double t, const std::string& name, double value) {
  Stmt st(db_, "INSERT INTO perf_counters(session_id, t, name, value) VALUES(?1, ?2, ?3, ?4)");
  st.bind(1, session).bind(2, t).bind(3, name).bind(4, value);
  if (st.step() != SQLITE_DONE) return make_error(path_, describe(db_, "cannot store counter " + name));
  return {};
}

// ---- reading ----

namespace {
constexpr const char* kSessionSelect =
    "SELECT s.id, t.name, c.name, c.version, c.content_hash, s.start_unix, s.end_unix, s.duration_s, s.device, "
    "s.engine_version, s.outcome, s.abort_reason, s.sample_rate_hz, s.scoring_rules, s.metric_settings, "
    "sc.score, sc.passed FROM sessions s JOIN trainees t ON t.id = s.trainee_id "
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
  return s;
}
}  // namespace

Result<std::vector<SessionInfo>> Store::sessions(const SessionFilter& f) {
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

Result<SessionInfo> Store::session(std::int64_t id) {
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

Result<std::vector<ToolSample>> Store::samples(std::int64_t session) {
  Stmt st(db_, "SELECT instrument, t0, count, format, data FROM sample_blocks WHERE session_id = ?1 ORDER BY t0, instrument, id");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read samples"));
  st.bind(1, session);
  std::vector<ToolSample> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) {
    const int format = static_cast<int>(st.i64(3));
    if (format != 1 && format != detail::kSampleFormat)
      return make_error(path_, "session " + std::to_string(session) + ": unknown sample block format " + std::to_string(st.i64(3)));
    if (!detail::unpack_samples(format, st.blob(4), st.bytes(4), st.i64(2), st.f64(1), st.i64(0), out))
      return make_error(path_, "session " + std::to_string(session) + ": a sample block has the wrong size");
  }
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read samples"));
  // blocks of different instruments overlap in time: order the samples globally
  std::stable_sort(out.begin(), out.end(), [](const ToolSample& a, const ToolSample& b) {
    return a.t < b.t || (a.t == b.t && a.instrument < b.instrument);
  });
  return out;
}

Result<std::vector<StoredEvent>> Store::events(std::int64_t session) {
  Stmt st(db_, "SELECT t, type, payload FROM events WHERE session_id = ?1 ORDER BY t, id");
  if (!st.ok()) return make_error(path_, describe(db_, "cannot read events"));
  st.bind(1, session);
  std::vector<StoredEvent> out;
  int rc;
  while ((rc = st.step()) == SQLITE_ROW) out.push_back({st.f64(0), st.text(1), st.text(2)});
  if (rc != SQLITE_DONE) return make_error(path_, describe(db_, "cannot read events"));
  return out;
}

Result<std::vector<StepResult>> Store::step_results(std::int64_t session) {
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

Result<std::vector<MetricValue>> Store::metrics(std::int64_t session) {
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

Result<std::optional<StoredScore>> Store::score(std::int64_t session) {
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

Result<SessionData> Store::session_data(std::int64_t session) {
  auto info = this->session(session);
  if (!info) return info.error();
  SessionData d;
  d.duration_s = info->duration_s;
  d.instrument_count = static_cast<int>(info->instruments.size());
  auto s = samples(session);
  if (!s) return s.error();
  d.samples = std::move(*s);
  for (const auto& x : d.samples) d.instrument_count = std::max(d.instrument_count, x.instrument + 1);
  auto e = events(session);
  if (!e) return e.error();
  d.events = std::move(*e);
  auto st = step_results(session);
  if (!st) return st.error();
  d.steps = std::move(*st);
  return d;
}

Result<std::string> Store::integrity_check() {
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

}  // namespace trocar::metrics
