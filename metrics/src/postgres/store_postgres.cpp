// The PostgreSQL backend: a libpq connection per Store (docs/institution.md).
//
// Crash rule: the writer of a running session holds a session-level advisory lock on it (taken in
// the transaction that creates the session, so nobody ever sees it running and unlocked). The
// server drops the lock when the writer's connection ends, however it ends (a killed process's
// socket is closed by the kernel), so the next ReadWrite open anywhere finds the lock free and
// marks the session aborted; a lock still held without a heartbeat for 30 s counts as abandoned
// too (the SQLite backend's rule for a hung writer). Recorder batches commit every 50 ms, as on
// SQLite, so a killed station loses at most the uncommitted batch.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <unordered_set>

#include "postgres/pg_util.h"
#include "postgres/schema_postgres.h"
#include "store_backend.h"

namespace trocar::metrics::detail {

namespace {

// the advisory lock of session `id`: (application id, low 31 bits of the id)
constexpr const char* kLockArgs = "1414677330, ($1::bigint % 2147483647)::integer";

void ignore_notice(void*, const char*) {}  // IF NOT EXISTS and friends: nothing for the user

class PgBackend final : public StoreBackend {
 public:
  PgBackend(std::string conninfo, std::string shown, Store::Mode mode)
      : conninfo_(std::move(conninfo)), where_(std::move(shown)), mode_(mode) {}
  ~PgBackend() override {
    if (conn_) PQfinish(conn_);
  }
  PgBackend(const PgBackend&) = delete;
  PgBackend& operator=(const PgBackend&) = delete;

  Result<void> open();

  const char* name() const override { return "postgresql"; }
  int schema_version() override;
  int recovered_sessions() const override { return recovered_; }
  Result<std::int64_t> begin_session(const SessionDef& def, const std::string& station,
                                     const std::string& uuid) override;
  Result<void> end_session(std::int64_t session, const std::string& outcome, double duration_s,
                           const std::string& abort_reason) override;
  Result<void> begin_transaction() override {
    return simple("BEGIN", "cannot start a transaction");
  }
  Result<void> commit() override;
  Result<void> rollback() override;
  Result<void> begin_snapshot() override;
  void end_snapshot() override;
  Result<void> append_block(std::int64_t session, const RawSampleBlock& b) override;
  Result<void> append_event(std::int64_t session, const StoredEvent& e) override;
  Result<void> heartbeat(std::int64_t session, double last_t) override;
  Result<void> put_step_results(std::int64_t session,
                                const std::vector<StepResult>& steps) override;
  Result<void> put_metrics(std::int64_t session, const std::vector<MetricValue>& values) override;
  Result<void> put_score(std::int64_t session, const StoredScore& score) override;
  Result<void> put_counter(std::int64_t session, const StoredCounter& c) override;
  Result<void> set_max_page_count(std::int64_t) override {
    return make_error(
        where_, "a size limit in pages exists only for SQLite files (use the server's quotas)");
  }
  Result<std::optional<std::int64_t>> insert_imported(const SessionInfo& info) override;
  Result<std::vector<SessionInfo>> sessions(const SessionFilter& filter) override;
  Result<SessionInfo> session(std::int64_t id) override;
  Result<std::optional<std::int64_t>> find_session(const std::string& station,
                                                   const std::string& uuid) override;
  Result<std::vector<RawSampleBlock>> blocks(std::int64_t session) override;
  Result<std::vector<StoredEvent>> events(std::int64_t session) override;
  Result<std::vector<StepResult>> step_results(std::int64_t session) override;
  Result<std::vector<MetricValue>> metrics(std::int64_t session) override;
  Result<std::optional<StoredScore>> score(std::int64_t session) override;
  Result<std::vector<StoredCounter>> counters(std::int64_t session) override;
  Result<std::string> integrity_check() override;

 private:
  /// Runs a prepared statement (prepared on first use under `name`).
  PgResult run(const char* name, const char* sql, const PgParams& p, int result_format = 0);
  Result<void> simple(const char* sql, const char* what);
  Error fail(const PgResult& r, const std::string& what) const {
    return make_error(where_, redact_message(pg_describe(conn_, r, what), conninfo_));
  }
  Result<void> recover_abandoned();
  /// Releases this connection's lock on a session (false from the server if it held none).
  void unlock(std::int64_t session) {
    PgResult u(run("unlock", (std::string("SELECT pg_advisory_unlock(") + kLockArgs + ")").c_str(),
                   PgParams().add(session)));
  }
  Result<void> add_trainee_and_scenario(const std::string& trainee, const std::string& scenario,
                                        const std::string& version, const std::string& hash);
  Result<void> add_instruments(std::int64_t id, const std::vector<std::string>& names);
  Result<void> load_instruments(std::vector<SessionInfo>& sessions);

  std::string conninfo_;  // as given (with any password), only to redact libpq's messages
  std::string where_;     // redacted, for messages
  Store::Mode mode_;
  PGconn* conn_ = nullptr;
  std::unordered_set<std::string> prepared_;
  std::vector<const char*> pv_;
  std::vector<int> pl_, pf_;
  int recovered_ = 0;
  bool snapshot_ = false;
  std::optional<std::int64_t> unlock_after_commit_;  // a session ended inside a transaction
};

PgResult PgBackend::run(const char* name, const char* sql, const PgParams& p, int result_format) {
  if (!prepared_.count(name)) {
    PgResult prep(PQprepare(conn_, name, sql, 0, nullptr));
    if (!prep.ok()) return prep;
    prepared_.insert(name);
  }
  p.pointers(pv_, pl_, pf_);
  return PgResult(
      PQexecPrepared(conn_, name, p.size(), pv_.data(), pl_.data(), pf_.data(), result_format));
}

Result<void> PgBackend::simple(const char* sql, const char* what) {
  PgResult r(PQexec(conn_, sql));
  if (!r.ok()) return fail(r, what);
  return {};
}

Result<void> PgBackend::open() {
  // libpq checks the string first: a typo gets its own message, not "cannot connect"
  char* parse_error = nullptr;
  PQconninfoOption* parsed = PQconninfoParse(conninfo_.c_str(), &parse_error);
  if (!parsed) {
    std::string why = parse_error ? parse_error : "out of memory";
    PQfreemem(parse_error);
    while (!why.empty() && why.back() == '\n') why.pop_back();
    return make_error(where_,
                      "invalid PostgreSQL connection string: " + redact_message(why, conninfo_));
  }
  PQconninfoFree(parsed);
  // defaults first: anything the string itself says overrides them (expand_dbname)
  const char* keys[] = {"connect_timeout", "application_name", "client_encoding", "dbname",
                        nullptr};
  const char* values[] = {"10", "trocar", "UTF8", conninfo_.c_str(), nullptr};
  conn_ = PQconnectdbParams(keys, values, 1);
  if (!conn_) return make_error(where_, "cannot connect to the PostgreSQL server: out of memory");
  if (PQstatus(conn_) != CONNECTION_OK) {
    std::string why = PQerrorMessage(conn_);
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    return make_error(where_,
                      "cannot connect to the PostgreSQL server: " + redact_message(why, conninfo_));
  }
  PQsetNoticeProcessor(conn_, ignore_notice, nullptr);
  // exact doubles in text results (PostgreSQL 12+: any value > 0 prints the shortest exact form)
  if (auto r = simple("SET extra_float_digits = 3", "cannot configure the connection"); !r)
    return r;

  auto state = pg_schema_state(conn_, where_);
  if (!state) return state.error();
  if (state->has_schema_table && state->application_id != kApplicationId)
    return make_error(where_, "a trocar_schema table of another application (application_id " +
                                  std::to_string(state->application_id) + "); refusing to use it");
  if (!state->has_schema_table && state->tables > 0)
    return make_error(where_, "this database schema is not a Trocar session database (it has " +
                                  std::to_string(state->tables) +
                                  " tables and no trocar_schema table); refusing to use it");
  const int version = state->has_schema_table ? state->version : 0;
  if (version > kSchemaVersion)
    return make_error(where_, "database schema version " + std::to_string(version) +
                                  " is newer than this trocar supports (" +
                                  std::to_string(kSchemaVersion) +
                                  "); use a newer trocar or another --db");
  if (mode_ == Store::Mode::ReadOnly) {
    if (version < 1) return make_error(where_, "empty database (no sessions recorded)");
    return simple("SET default_transaction_read_only = on", "cannot configure the connection");
  }
  if (auto r = pg_migrate(conn_, kSchemaVersion, where_); !r)
    return make_error(where_, redact_message(r.error().what, conninfo_));
  return recover_abandoned();
}

int PgBackend::schema_version() {
  PgResult r(PQexec(conn_, "SELECT version FROM trocar_schema"));
  return r.ok() && r.rows() == 1 ? static_cast<int>(r.i64(0, 0)) : -1;
}

Result<void> PgBackend::recover_abandoned() {
  PgResult open(
      PQexec(conn_,
             "SELECT id, coalesce(heartbeat_unix, start_unix), station_id, coalesce(writer_pid, 0) "
             "FROM sessions WHERE outcome = 'running' ORDER BY id"));
  if (!open.ok()) {
    // a role that may read but not write (a trainee, an educator): recovery is the stations' job
    if (open.sqlstate() == "42501") return {};
    return fail(open, "cannot look for abandoned sessions");
  }
  const double now = unix_now();
  for (int i = 0; i < open.rows(); ++i) {
    const std::int64_t id = open.i64(i, 0);
    const double beat = open.f64(i, 1);
    const std::string station = open.text(i, 2);
    const std::string pid = std::to_string(open.i64(i, 3));
    PgResult lock(run("try_lock",
                      (std::string("SELECT pg_try_advisory_lock(") + kLockArgs + ")").c_str(),
                      PgParams().add(id)));
    if (!lock.ok()) return fail(lock, "cannot check session " + std::to_string(id));
    const bool writer_gone = lock.text(0, 0) == "t";
    const bool stale = now - beat > kHeartbeatStale_s;
    if (!writer_gone && !stale) continue;  // still being written
    const std::string reason =
        writer_gone
            ? "writer process " + pid + " on station '" + station +
                  "' ended without closing the session (crash, kill or lost connection); recovered "
                  "on next open"
            : "no heartbeat from writer process " + pid + " on station '" + station + "' for " +
                  std::to_string(static_cast<long>(now - beat)) + " s; recovered on next open";
    PgResult up(
        run("recover",
            "UPDATE sessions SET outcome = 'aborted', abort_reason = $2, "
            "end_unix = coalesce(heartbeat_unix, start_unix), duration_s = greatest(duration_s, "
            "coalesce((SELECT max(t1) FROM sample_blocks WHERE session_id = $1), 0), "
            "coalesce((SELECT max(t) FROM events WHERE session_id = $1), 0)) "
            "WHERE id = $1 AND outcome = 'running'",
            PgParams().add(id).add(reason)));
    if (writer_gone) unlock(id);
    if (!up.ok()) {
      if (up.sqlstate() == "42501") return {};
      return fail(up, "cannot mark session " + std::to_string(id) + " aborted");
    }
    recovered_ += static_cast<int>(up.changed());
  }
  return {};
}

// ---- writing ----

Result<void> PgBackend::commit() {
  PgResult r(PQexec(conn_, "COMMIT"));
  // COMMIT of a failed transaction reports success but rolls back: treat it as the failure it is
  if (!r.ok() || r.command() == "ROLLBACK") {
    unlock_after_commit_.reset();
    if (!r.ok()) return fail(r, "cannot commit");
    return make_error(where_, "cannot commit: the transaction had failed and was rolled back");
  }
  if (unlock_after_commit_) {
    unlock(*unlock_after_commit_);
    unlock_after_commit_.reset();
  }
  return {};
}

Result<void> PgBackend::rollback() {
  unlock_after_commit_.reset();
  return simple("ROLLBACK", "cannot roll back");
}

Result<void> PgBackend::begin_snapshot() {
  snapshot_ = false;
  if (PQtransactionStatus(conn_) != PQTRANS_IDLE) return {};  // inside the caller's transaction
  if (auto r = simple("BEGIN ISOLATION LEVEL REPEATABLE READ READ ONLY",
                      "cannot start a read transaction");
      !r)
    return r;
  snapshot_ = true;
  return {};
}

void PgBackend::end_snapshot() {
  if (snapshot_) PQclear(PQexec(conn_, "COMMIT"));
  snapshot_ = false;
}

Result<void> PgBackend::add_trainee_and_scenario(const std::string& trainee,
                                                 const std::string& scenario,
                                                 const std::string& version,
                                                 const std::string& hash) {
  PgResult t(
      run("add_trainee",
          "INSERT INTO trainees(name, created_unix) VALUES($1, $2) ON CONFLICT(name) DO NOTHING",
          PgParams().add(trainee).add(unix_now())));
  if (!t.ok()) return fail(t, "cannot add trainee");
  PgResult s(run("add_scenario",
                 "INSERT INTO scenarios(name, version, content_hash) VALUES($1, $2, $3) ON "
                 "CONFLICT DO NOTHING",
                 PgParams().add(scenario).add(version).add(hash)));
  if (!s.ok()) return fail(s, "cannot add scenario");
  return {};
}

Result<void> PgBackend::add_instruments(std::int64_t id, const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    PgResult r(run("add_instrument",
                   "INSERT INTO instruments(session_id, idx, name) VALUES($1, $2, $3)",
                   PgParams().add(id).add(static_cast<int>(i)).add(names[i])));
    if (!r.ok()) return fail(r, "cannot add instrument");
  }
  return {};
}

Result<std::int64_t> PgBackend::begin_session(const SessionDef& def, const std::string& station,
                                              const std::string& uuid) {
  if (auto r = begin_transaction(); !r) return r.error();
  auto body = [&]() -> Result<std::int64_t> {
    if (auto r = add_trainee_and_scenario(def.trainee, def.scenario, def.scenario_version,
                                          def.scenario_hash);
        !r)
      return r.error();
    const double now = unix_now();
    PgResult ins(
        run("add_session",
            "INSERT INTO sessions(trainee_id, scenario_id, start_unix, device, engine_version, "
            "sample_rate_hz, "
            "scoring_rules, metric_settings, writer_pid, heartbeat_unix, station_id, session_uuid) "
            "VALUES("
            "(SELECT id FROM trainees WHERE name = $1), "
            "(SELECT id FROM scenarios WHERE name = $2 AND version = $3 AND content_hash = $4), "
            "$5, $6, $7, $8, $9, $10, $11, $5, $12, $13) RETURNING id",
            PgParams()
                .add(def.trainee)
                .add(def.scenario)
                .add(def.scenario_version)
                .add(def.scenario_hash)
                .add(now)
                .add(def.device)
                .add(def.engine_version.empty() ? std::string(TROCAR_VERSION) : def.engine_version)
                .add(def.sample_rate_hz)
                .add(def.scoring_rules_json)
                .add(def.metric_settings_json)
                .add(static_cast<std::int64_t>(::getpid()))
                .add(station)
                .add(uuid)));
    if (!ins.ok() || ins.rows() != 1) return fail(ins, "cannot add session");
    const std::int64_t id = ins.i64(0, 0);
    if (auto r = add_instruments(id, def.instruments); !r) return r.error();
    // the writer's lock, before anyone can see the session (see the crash rule at the top)
    PgResult lock(run("lock", (std::string("SELECT pg_advisory_lock(") + kLockArgs + ")").c_str(),
                      PgParams().add(id)));
    if (!lock.ok()) return fail(lock, "cannot lock the new session");
    if (auto r = commit(); !r) return r.error();
    return id;
  };
  auto r = body();
  if (!r) PQclear(PQexec(conn_, "ROLLBACK"));
  return r;
}

Result<std::optional<std::int64_t>> PgBackend::insert_imported(const SessionInfo& in) {
  if (auto r =
          add_trainee_and_scenario(in.trainee, in.scenario, in.scenario_version, in.scenario_hash);
      !r)
    return r.error();
  PgParams p;
  p.add(in.trainee)
      .add(in.scenario)
      .add(in.scenario_version)
      .add(in.scenario_hash)
      .add(in.start_unix);
  if (in.end_unix)
    p.add(*in.end_unix);
  else
    p.add_null();
  p.add(in.duration_s).add(in.device).add(in.engine_version).add(in.outcome).add(in.abort_reason);
  p.add(in.sample_rate_hz)
      .add(in.scoring_rules_json)
      .add(in.metric_settings_json)
      .add(in.station)
      .add(in.uuid);
  // the unique (station, uuid) index decides: a second copy, even from a concurrent sync, is no row
  PgResult ins(
      run("import_session",
          "INSERT INTO sessions(trainee_id, scenario_id, start_unix, end_unix, duration_s, device, "
          "engine_version, outcome, abort_reason, sample_rate_hz, scoring_rules, metric_settings, "
          "heartbeat_unix, station_id, session_uuid) VALUES("
          "(SELECT id FROM trainees WHERE name = $1), "
          "(SELECT id FROM scenarios WHERE name = $2 AND version = $3 AND content_hash = $4), "
          "$5, $6, $7, $8, $9, $10, $11, $12, $13, $14, $6, $15, $16) "
          "ON CONFLICT (station_id, session_uuid) DO NOTHING RETURNING id",
          p));
  if (!ins.ok()) return fail(ins, "cannot add session " + in.uuid);
  if (ins.rows() == 0) return std::optional<std::int64_t>{};
  const std::int64_t id = ins.i64(0, 0);
  if (auto r = add_instruments(id, in.instruments); !r) return r.error();
  return std::optional<std::int64_t>{id};
}

Result<void> PgBackend::end_session(std::int64_t session, const std::string& outcome,
                                    double duration_s, const std::string& abort_reason) {
  const double now = unix_now();
  PgResult r(
      run("end_session",
          "UPDATE sessions SET outcome = $2, end_unix = $3, duration_s = $4, abort_reason = $5, "
          "heartbeat_unix = $3 WHERE id = $1",
          PgParams().add(session).add(outcome).add(now).add(duration_s).add(abort_reason)));
  if (!r.ok()) return fail(r, "cannot end session");
  if (r.changed() != 1) return make_error(where_, "no session " + std::to_string(session));
  // the lock goes once the end is committed (a no-op if this connection never held it)
  if (PQtransactionStatus(conn_) == PQTRANS_INTRANS) {
    unlock_after_commit_ = session;
  } else {
    unlock(session);
  }
  return {};
}

Result<void> PgBackend::append_block(std::int64_t session, const RawSampleBlock& b) {
  PgResult r(run("append_block",
                 "INSERT INTO sample_blocks(session_id, instrument, t0, t1, count, format, data) "
                 "VALUES($1, $2, $3, $4, $5, $6, $7)",
                 PgParams()
                     .add(session)
                     .add(b.instrument)
                     .add(b.t0)
                     .add(b.t1)
                     .add(b.count)
                     .add(b.format)
                     .add_bytes(b.data.data(), b.data.size())));
  if (!r.ok()) return fail(r, "cannot store samples");
  return {};
}

Result<void> PgBackend::append_event(std::int64_t session, const StoredEvent& e) {
  PgResult r(run("append_event",
                 "INSERT INTO events(session_id, t, type, payload) VALUES($1, $2, $3, $4)",
                 PgParams().add(session).add(e.t).add(e.type).add(e.payload_json)));
  if (!r.ok()) return fail(r, "cannot store event");
  return {};
}

Result<void> PgBackend::heartbeat(std::int64_t session, double last_t) {
  PgResult r(run("heartbeat",
                 "UPDATE sessions SET heartbeat_unix = $2, duration_s = greatest(duration_s, $3) "
                 "WHERE id = $1",
                 PgParams().add(session).add(unix_now()).add(last_t)));
  if (!r.ok()) return fail(r, "cannot update session heartbeat");
  return {};
}

// "insert or replace" as SQLite does it (delete, then insert): a replaced row moves to the end of
// the insertion order, so both backends list metrics alike
Result<void> PgBackend::put_step_results(std::int64_t session,
                                         const std::vector<StepResult>& steps) {
  for (const auto& s : steps) {
    PgResult d(run("del_step",
                   "DELETE FROM step_results WHERE session_id = $1 AND ord = $2 AND name = $3",
                   PgParams().add(session).add(s.order).add(s.name)));
    if (!d.ok()) return fail(d, "cannot store step result");
    PgResult r(run("put_step",
                   "INSERT INTO step_results(session_id, ord, name, t_start, t_end, completed) "
                   "VALUES($1, $2, $3, $4, $5, $6)",
                   PgParams().add(session).add(s.order).add(s.name).add(s.t_start).add(s.t_end).add(
                       s.completed ? 1 : 0)));
    if (!r.ok()) return fail(r, "cannot store step result");
  }
  return {};
}

Result<void> PgBackend::put_metrics(std::int64_t session, const std::vector<MetricValue>& values) {
  for (const auto& m : values) {
    PgResult d(
        run("del_metric",
            "DELETE FROM metric_values WHERE session_id = $1 AND name = $2 AND instrument = $3",
            PgParams().add(session).add(m.name).add(m.instrument)));
    if (!d.ok()) return fail(d, "cannot store metric " + m.name);
    PgParams p;
    p.add(session).add(m.name).add(m.instrument);
    if (std::isfinite(m.value))
      p.add(m.value);
    else
      p.add_null();
    p.add(m.unit).add(m.source);
    PgResult r(run("put_metric",
                   "INSERT INTO metric_values(session_id, name, instrument, value, unit, source) "
                   "VALUES($1, $2, $3, $4, $5, $6)",
                   p));
    if (!r.ok()) return fail(r, "cannot store metric " + m.name);
  }
  return {};
}

Result<void> PgBackend::put_score(std::int64_t session, const StoredScore& s) {
  PgResult d(run("del_score", "DELETE FROM scores WHERE session_id = $1", PgParams().add(session)));
  if (!d.ok()) return fail(d, "cannot store score");
  PgParams p;
  p.add(session)
      .add(s.score)
      .add(s.passed ? 1 : 0)
      .add(s.critical_failure ? 1 : 0)
      .add(s.critical_reason);
  if (s.fls_raw)
    p.add(*s.fls_raw);
  else
    p.add_null();
  if (s.fls_normalized)
    p.add(*s.fls_normalized);
  else
    p.add_null();
  p.add(s.details_json);
  PgResult r(run(
      "put_score",
      "INSERT INTO scores(session_id, score, passed, critical_failure, critical_reason, fls_raw, "
      "fls_normalized, details) VALUES($1, $2, $3, $4, $5, $6, $7, $8)",
      p));
  if (!r.ok()) return fail(r, "cannot store score");
  return {};
}

Result<void> PgBackend::put_counter(std::int64_t session, const StoredCounter& c) {
  PgResult r(run("put_counter",
                 "INSERT INTO perf_counters(session_id, t, name, value) VALUES($1, $2, $3, $4)",
                 PgParams().add(session).add(c.t).add(c.name).add(c.value)));
  if (!r.ok()) return fail(r, "cannot store counter " + c.name);
  return {};
}

// ---- reading ----

constexpr const char* kSessionSelect =
    "SELECT s.id, t.name, c.name, c.version, c.content_hash, s.start_unix, s.end_unix, "
    "s.duration_s, s.device, "
    "s.engine_version, s.outcome, s.abort_reason, s.sample_rate_hz, s.scoring_rules, "
    "s.metric_settings, "
    "sc.score, sc.passed, s.station_id, coalesce(s.session_uuid, '') FROM sessions s "
    "JOIN trainees t ON t.id = s.trainee_id "
    "JOIN scenarios c ON c.id = s.scenario_id LEFT JOIN scores sc ON sc.session_id = s.id ";

SessionInfo read_session_row(const PgResult& r, int i) {
  SessionInfo s;
  s.id = r.i64(i, 0);
  s.trainee = r.text(i, 1);
  s.scenario = r.text(i, 2);
  s.scenario_version = r.text(i, 3);
  s.scenario_hash = r.text(i, 4);
  s.start_unix = r.f64(i, 5);
  if (!r.is_null(i, 6)) s.end_unix = r.f64(i, 6);
  s.duration_s = r.f64(i, 7);
  s.device = r.text(i, 8);
  s.engine_version = r.text(i, 9);
  s.outcome = r.text(i, 10);
  s.abort_reason = r.text(i, 11);
  s.sample_rate_hz = r.f64(i, 12);
  s.scoring_rules_json = r.text(i, 13);
  s.metric_settings_json = r.text(i, 14);
  if (!r.is_null(i, 15)) s.score = r.f64(i, 15);
  if (!r.is_null(i, 16)) s.passed = r.i64(i, 16) != 0;
  s.station = r.text(i, 17);
  s.uuid = r.text(i, 18);
  return s;
}

Result<void> PgBackend::load_instruments(std::vector<SessionInfo>& sessions) {
  for (auto& s : sessions) {
    PgResult r(run("instruments", "SELECT name FROM instruments WHERE session_id = $1 ORDER BY idx",
                   PgParams().add(s.id)));
    if (!r.ok()) return fail(r, "cannot read instruments");
    for (int i = 0; i < r.rows(); ++i) s.instruments.push_back(r.text(i, 0));
  }
  return {};
}

Result<std::vector<SessionInfo>> PgBackend::sessions(const SessionFilter& f) {
  PgParams p;
  if (f.trainee)
    p.add(*f.trainee);
  else
    p.add_null();
  if (f.scenario)
    p.add(*f.scenario);
  else
    p.add_null();
  PgResult r(run("sessions",
                 (std::string(kSessionSelect) +
                  "WHERE ($1::text IS NULL OR t.name = $1) AND ($2::text IS NULL OR c.name = $2) "
                  "ORDER BY s.start_unix, s.id")
                     .c_str(),
                 p));
  if (!r.ok()) return fail(r, "cannot list sessions");
  std::vector<SessionInfo> out;
  for (int i = 0; i < r.rows(); ++i) out.push_back(read_session_row(r, i));
  if (auto l = load_instruments(out); !l) return l.error();
  return out;
}

Result<SessionInfo> PgBackend::session(std::int64_t id) {
  PgResult r(run("session", (std::string(kSessionSelect) + "WHERE s.id = $1").c_str(),
                 PgParams().add(id)));
  if (!r.ok()) return fail(r, "cannot read session");
  if (r.rows() == 0) return make_error(where_, "no session " + std::to_string(id));
  std::vector<SessionInfo> one{read_session_row(r, 0)};
  if (auto l = load_instruments(one); !l) return l.error();
  return std::move(one[0]);
}

Result<std::optional<std::int64_t>> PgBackend::find_session(const std::string& station,
                                                            const std::string& uuid) {
  PgResult r(run("find_session",
                 "SELECT id FROM sessions WHERE station_id = $1 AND session_uuid = $2",
                 PgParams().add(station).add(uuid)));
  if (!r.ok()) return fail(r, "cannot look up session " + uuid);
  if (r.rows() == 0) return std::optional<std::int64_t>{};
  return std::optional<std::int64_t>{r.i64(0, 0)};
}

Result<std::vector<RawSampleBlock>> PgBackend::blocks(std::int64_t session) {
  // binary results: the blobs come as bytes, not as hex text twice their size
  PgResult r(
      run("blocks",
          "SELECT instrument, t0, t1, count, format, data FROM sample_blocks WHERE session_id = $1 "
          "ORDER BY t0, instrument, id",
          PgParams().add(session), 1));
  if (!r.ok()) return fail(r, "cannot read samples");
  std::vector<RawSampleBlock> out;
  out.reserve(static_cast<std::size_t>(r.rows()));
  for (int i = 0; i < r.rows(); ++i) {
    RawSampleBlock b;
    // range-checked before narrowing: an altered row must not wrap into a valid-looking value
    b.instrument = static_cast<int>(std::clamp<std::int64_t>(r.bin_i64(i, 0), -1, 256));
    b.t0 = r.bin_f64(i, 1);
    b.t1 = r.bin_f64(i, 2);
    b.count = r.bin_i64(i, 3);
    b.format = static_cast<int>(std::clamp<std::int64_t>(r.bin_i64(i, 4), -1, 1 << 16));
    const auto* p = reinterpret_cast<const unsigned char*>(r.bin_data(i, 5));
    b.data.assign(p, p + r.bin_size(i, 5));
    out.push_back(std::move(b));
  }
  return out;
}

Result<std::vector<StoredEvent>> PgBackend::events(std::int64_t session) {
  PgResult r(run("events",
                 "SELECT t, type, payload FROM events WHERE session_id = $1 ORDER BY t, id",
                 PgParams().add(session)));
  if (!r.ok()) return fail(r, "cannot read events");
  std::vector<StoredEvent> out;
  for (int i = 0; i < r.rows(); ++i) out.push_back({r.f64(i, 0), r.text(i, 1), r.text(i, 2)});
  return out;
}

Result<std::vector<StepResult>> PgBackend::step_results(std::int64_t session) {
  PgResult r(
      run("steps",
          "SELECT name, t_start, t_end, completed, ord FROM step_results WHERE session_id = $1 "
          "ORDER BY ord, t_start",
          PgParams().add(session)));
  if (!r.ok()) return fail(r, "cannot read step results");
  std::vector<StepResult> out;
  for (int i = 0; i < r.rows(); ++i)
    out.push_back({r.text(i, 0), r.f64(i, 1), r.f64(i, 2), r.i64(i, 3) != 0,
                   static_cast<int>(std::clamp<std::int64_t>(r.i64(i, 4), -1, 1 << 20))});
  return out;
}

Result<std::vector<MetricValue>> PgBackend::metrics(std::int64_t session) {
  PgResult r(
      run("metrics",
          "SELECT name, instrument, value, unit, source FROM metric_values WHERE session_id = $1 "
          "ORDER BY source, seq",
          PgParams().add(session)));
  if (!r.ok()) return fail(r, "cannot read metrics");
  std::vector<MetricValue> out;
  for (int i = 0; i < r.rows(); ++i) {
    MetricValue m;
    m.name = r.text(i, 0);
    m.instrument = static_cast<int>(std::clamp<std::int64_t>(r.i64(i, 1), -1, 1 << 16));
    m.value = r.is_null(i, 2) ? std::nan("") : r.f64(i, 2);
    m.unit = r.text(i, 3);
    m.source = r.text(i, 4);
    out.push_back(std::move(m));
  }
  return out;
}

Result<std::optional<StoredScore>> PgBackend::score(std::int64_t session) {
  PgResult r(run(
      "score",
      "SELECT score, passed, critical_failure, critical_reason, fls_raw, fls_normalized, details "
      "FROM scores WHERE session_id = $1",
      PgParams().add(session)));
  if (!r.ok()) return fail(r, "cannot read score");
  if (r.rows() == 0) return std::optional<StoredScore>{};
  StoredScore s;
  s.score = r.f64(0, 0);
  s.passed = r.i64(0, 1) != 0;
  s.critical_failure = r.i64(0, 2) != 0;
  s.critical_reason = r.text(0, 3);
  if (!r.is_null(0, 4)) s.fls_raw = r.f64(0, 4);
  if (!r.is_null(0, 5)) s.fls_normalized = r.f64(0, 5);
  s.details_json = r.text(0, 6);
  return std::optional<StoredScore>{s};
}

Result<std::vector<StoredCounter>> PgBackend::counters(std::int64_t session) {
  PgResult r(run("counters",
                 "SELECT t, name, value FROM perf_counters WHERE session_id = $1 ORDER BY seq",
                 PgParams().add(session)));
  if (!r.ok()) return fail(r, "cannot read counters");
  std::vector<StoredCounter> out;
  for (int i = 0; i < r.rows(); ++i) out.push_back({r.f64(i, 0), r.text(i, 1), r.f64(i, 2)});
  return out;
}

Result<std::string> PgBackend::integrity_check() {
  // the server keeps its own pages consistent; what it cannot know is the packing of the blobs
  PgResult r(PQexec(conn_,
                    "SELECT count(*) FROM sample_blocks WHERE format NOT IN (1, 2) OR count < 0 OR "
                    "length(data) <> count * CASE format WHEN 1 THEN 62 ELSE 74 END"));
  if (!r.ok()) return fail(r, "cannot run the integrity check");
  const std::int64_t bad = r.i64(0, 0);
  if (bad == 0) return std::string("ok");
  return std::to_string(bad) + " sample blocks whose size does not match their count and format";
}

}  // namespace

Result<std::unique_ptr<StoreBackend>> open_postgres(const std::string& conninfo,
                                                    const std::string& shown, Store::Mode mode) {
  auto b = std::make_unique<PgBackend>(conninfo, shown, mode);
  if (auto r = b->open(); !r) return r.error();
  return std::unique_ptr<StoreBackend>(std::move(b));
}

}  // namespace trocar::metrics::detail
