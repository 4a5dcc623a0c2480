// Store: the session database (schema: docs/metrics.md), one interface over two backends:
//  - a SQLite file (the embedded default: one station, one file), store_sqlite.cpp;
//  - a PostgreSQL server (an institution's many stations, one record), through libpq,
//    postgres/store_postgres.cpp (docs/institution.md). Chosen by the target string: a libpq URI
//    (postgresql://...) or key=value connection string selects the server, anything else is a path.
//
// One Store is one connection; use it from one thread at a time. Real-time code never calls it:
// it pushes to a Recorder, whose writer thread owns its own Store. Several Stores (processes or
// threads, or stations) may open the same database: SQLite runs in WAL mode and PostgreSQL is
// MVCC, so reports read while sessions are being written.
//
// Opening is careful with databases it did not create: a file that is not a SQLite database, a
// damaged one, or a database of another application is refused and left untouched; a database
// written by a newer Trocar (higher schema version) is refused with a message saying so. An older
// schema is migrated in place, one version step per transaction.
//
// Messages never show a password: path() of a server store is the connection string with its
// password removed (redact_target).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trocar/metrics/metrics.h"
#include "trocar/metrics/records.h"
#include "trocar/metrics/scoring.h"
#include "trocar/result.h"

struct sqlite3;

namespace trocar::metrics {

namespace detail {
class StoreBackend;
}

/// The schema version this build writes (SQLite: PRAGMA user_version; PostgreSQL: the
/// trocar_schema table).
constexpr int kSchemaVersion = 3;
/// PRAGMA application_id of a Trocar database ("TRCR").
constexpr std::int32_t kApplicationId = 0x54524352;

/// What a new session is: who runs which scenario on what.
struct SessionDef {
  std::string trainee = "anonymous";
  std::string scenario = "unnamed";
  std::string scenario_version = "0";
  std::string scenario_hash;             // content hash of the scenario files (hex), may be empty
  std::string device = "none";           // haptic device name, e.g. "replay", "touch", "keyboard"
  std::string engine_version;            // empty = this build's TROCAR_VERSION
  std::vector<std::string> instruments;  // names, index = ToolSample::instrument
  double sample_rate_hz = 1000.0;        // per instrument; the recorder keeps at most this rate
  std::string scoring_rules_json = "{}"; // the rules in effect (scoring.h to_json)
  std::string metric_settings_json = "{}";  // MetricSettings in effect (metrics.h to_json)
  std::string station;                   // station id; empty = default_station()
};

/// A session row as read back.
struct SessionInfo {
  std::int64_t id = 0;
  std::string trainee, scenario, scenario_version, scenario_hash;
  double start_unix = 0.0;              // s since 1970 UTC
  std::optional<double> end_unix;       // unset while running
  double duration_s = 0.0;              // s of session time (end, or last sample while running)
  std::string device, engine_version;
  std::string outcome;                  // "running", "completed", "failed", "aborted"
  std::string abort_reason;
  std::vector<std::string> instruments;
  double sample_rate_hz = 0.0;
  std::string scoring_rules_json, metric_settings_json;
  std::optional<double> score;          // 0-100 when scored
  std::optional<bool> passed;
  std::string station;                  // station id ("" for sessions recorded before schema 3)
  std::string uuid;                     // session uuid: (station, uuid) names a session everywhere
};

/// A stored score (scoring.h ScoreResult plus its JSON detail).
struct StoredScore {
  double score = 0.0;
  bool passed = false;
  bool critical_failure = false;
  std::string critical_reason;
  std::optional<double> fls_raw, fls_normalized;
  std::string details_json;  // to_json(ScoreResult)
};

struct SessionFilter {
  std::optional<std::string> trainee;
  std::optional<std::string> scenario;
};

/// An engine performance counter as stored (Store::put_counter).
struct StoredCounter {
  double t = 0.0;  // s, session time
  std::string name;
  double value = 0.0;
};

/// A sample block exactly as stored (docs/metrics.md: sample blocks), copied unopened by sync.
struct RawSampleBlock {
  int instrument = 0;
  double t0 = 0.0, t1 = 0.0;  // s, first and last sample time
  std::int64_t count = 0;
  int format = 0;
  std::vector<unsigned char> data;
};

/// Everything stored about one finished session, for copying it between stores (trocar sync).
struct SessionRecord {
  SessionInfo info;
  std::vector<RawSampleBlock> blocks;
  std::vector<StoredEvent> events;
  std::vector<StepResult> steps;
  std::vector<MetricValue> metrics;
  std::optional<StoredScore> score;
  std::vector<StoredCounter> counters;
};

/// True when `target` names a PostgreSQL server: a postgresql:// or postgres:// URI, or a libpq
/// key=value connection string (its first word is a libpq keyword followed by '='). A file whose
/// name looks like that is reached as ./name.
bool is_server_target(const std::string& target);
/// `target` fit for messages: a connection string without its password (URI user:password@,
/// password=...), a path unchanged.
std::string redact_target(const std::string& target);
/// Replaces every occurrence of the password in `target` found in `text` (libpq's messages).
std::string redact_message(const std::string& text, const std::string& target);
/// $TROCAR_STATION if set, else the host name, else "station".
std::string default_station();
class Store {
 public:
  enum class Mode { ReadWrite, ReadOnly };

  /// Opens (ReadWrite: creating a file and its parent folders if needed) and migrates the
  /// database. ReadWrite also marks sessions whose writer died (no end, writer process or server
  /// connection gone) as aborted. `target` is a file path or a PostgreSQL connection string.
  static Result<Store> open(const std::string& target, Mode mode = Mode::ReadWrite);

  /// $TROCAR_DB if set, else $XDG_DATA_HOME/trocar/sessions.db, else
  /// $HOME/.local/share/trocar/sessions.db, else ./trocar-sessions.db.
  static std::string default_path();
  /// The station's local SQLite file, whatever $TROCAR_DB says: $TROCAR_LOCAL_DB if set, else
  /// $XDG_DATA_HOME/trocar/sessions.db, else $HOME/.local/share/trocar/sessions.db, else
  /// ./trocar-sessions.db. An offline station records here (docs/institution.md).
  static std::string local_default_path();

  Store(Store&& other) noexcept;
  Store& operator=(Store&& other) noexcept;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();

  /// The file path, or the connection string without its password.
  const std::string& path() const { return path_; }
  /// "sqlite" or "postgresql".
  const char* backend() const;
  int schema_version() const;
  /// Number of sessions this open marked aborted.
  int recovered_sessions() const;

  // ---- writing (ReadWrite only) ----
  Result<std::int64_t> begin_session(const SessionDef& def);
  /// Ends a session: outcome "completed", "failed" or "aborted" (with a reason).
  Result<void> end_session(std::int64_t session, const std::string& outcome, double duration_s,
                           const std::string& abort_reason = "");
  /// Explicit transactions group many appends into one commit (the recorder's batches).
  Result<void> begin_transaction();
  Result<void> commit();
  Result<void> rollback();
  /// Appends samples of ONE instrument as one packed block (docs/metrics.md: sample blocks).
  Result<void> append_sample_block(std::int64_t session, const ToolSample* samples, std::size_t n);
  Result<void> append_event(std::int64_t session, const StoredEvent& e);
  /// Records that the writer is alive and how far the session got (session time, s).
  Result<void> heartbeat(std::int64_t session, double last_t);
  Result<void> put_step_results(std::int64_t session, const std::vector<StepResult>& steps);
  /// Inserts or replaces metric values (keyed by session, name, instrument).
  Result<void> put_metrics(std::int64_t session, const std::vector<MetricValue>& values);
  Result<void> put_score(std::int64_t session, const ScoreResult& score);
  /// Engine performance counters (e.g. step time), keyed by name, at session time t.
  Result<void> put_counter(std::int64_t session, double t, const std::string& name, double value);
  /// Limits the file size in pages (PRAGMA max_page_count): used to test the disk-full path.
  /// SQLite only (a server has its own quotas): an error on PostgreSQL.
  Result<void> set_max_page_count(std::int64_t pages);
  /// Copies a finished session from another store, keeping its station and uuid. Returns the new
  /// id, or nothing when a session with that (station, uuid) is already here (idempotent).
  Result<std::optional<std::int64_t>> import_session(const SessionRecord& record);

  // ---- reading ----
  Result<std::vector<SessionInfo>> sessions(const SessionFilter& filter = {});
  Result<SessionInfo> session(std::int64_t id);
  /// The id of the session (station, uuid) in this store, if it is here.
  Result<std::optional<std::int64_t>> find_session(const std::string& station, const std::string& uuid);
  /// All samples of a session in time order (ties: instrument order). For replay and metrics.
  Result<std::vector<ToolSample>> samples(std::int64_t session);
  Result<std::vector<StoredEvent>> events(std::int64_t session);
  Result<std::vector<StepResult>> step_results(std::int64_t session);
  Result<std::vector<MetricValue>> metrics(std::int64_t session);
  Result<std::optional<StoredScore>> score(std::int64_t session);
  Result<std::vector<StoredCounter>> counters(std::int64_t session);
  /// Samples, events, steps and duration in the form compute_metrics takes, read in one snapshot
  /// (consistent while the session is being written).
  Result<SessionData> session_data(std::int64_t session);
  /// The whole session, raw, in one snapshot (for import_session into another store).
  Result<SessionRecord> export_session(std::int64_t session);
  /// "ok" or the list of problems (SQLite: PRAGMA integrity_check; PostgreSQL: sample blocks
  /// whose size does not match their count, rows without a session).
  Result<std::string> integrity_check();

  /// Raw SQLite handle, for tests and for the schema migration code; nullptr on PostgreSQL.
  sqlite3* handle() const;

 private:
  Store() = default;
  /// Runs `read` inside one read snapshot of the backend.
  template <typename T, typename F>
  Result<T> in_snapshot(F&& read);

  std::unique_ptr<detail::StoreBackend> impl_;
  std::string path_;
  Mode mode_ = Mode::ReadWrite;
};

/// Applies the schema migrations on a raw connection up to `target` (tests build old databases
/// with this). Each step runs in its own transaction.
Result<void> migrate(sqlite3* db, int target, const std::string& where);

}  // namespace trocar::metrics
