// Store: the SQLite session database (schema: docs/metrics.md).
//
// One Store is one connection; use it from one thread at a time. Real-time code never calls it:
// it pushes to a Recorder, whose writer thread owns its own Store. Several Stores (processes or
// threads) may open the same file: the database runs in WAL mode, so reports read while a session
// is being written.
//
// Opening is careful with files it did not create: a file that is not a SQLite database, a damaged
// one, or a SQLite database of another application is refused and left untouched; a database
// written by a newer Trocar (higher schema version) is refused with a message saying so. An older
// schema is migrated in place, one version step per transaction.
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

/// The schema version this build writes (PRAGMA user_version).
constexpr int kSchemaVersion = 2;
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

class Store {
 public:
  enum class Mode { ReadWrite, ReadOnly };

  /// Opens (ReadWrite: creating it and its parent folders if needed) and migrates the database.
  /// ReadWrite also marks sessions whose writer died (no end, writer process gone) as aborted.
  static Result<Store> open(const std::string& path, Mode mode = Mode::ReadWrite);

  /// $TROCAR_DB if set, else $XDG_DATA_HOME/trocar/sessions.db, else
  /// $HOME/.local/share/trocar/sessions.db, else ./trocar-sessions.db.
  static std::string default_path();

  Store(Store&& other) noexcept;
  Store& operator=(Store&& other) noexcept;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();

  const std::string& path() const { return path_; }
  int schema_version() const;
  /// Number of sessions this open marked aborted.
  int recovered_sessions() const { return recovered_; }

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
  Result<void> set_max_page_count(std::int64_t pages);

  // ---- reading ----
  Result<std::vector<SessionInfo>> sessions(const SessionFilter& filter = {});
  Result<SessionInfo> session(std::int64_t id);
  /// All samples of a session in time order (ties: instrument order). For replay and metrics.
  Result<std::vector<ToolSample>> samples(std::int64_t session);
  Result<std::vector<StoredEvent>> events(std::int64_t session);
  Result<std::vector<StepResult>> step_results(std::int64_t session);
  Result<std::vector<MetricValue>> metrics(std::int64_t session);
  Result<std::optional<StoredScore>> score(std::int64_t session);
  /// Samples, events, steps and duration in the form compute_metrics takes.
  Result<SessionData> session_data(std::int64_t session);
  /// "ok" or SQLite's list of problems (PRAGMA integrity_check).
  Result<std::string> integrity_check();

  /// Raw handle, for tests and for the schema migration code.
  sqlite3* handle() const { return db_; }

 private:
  Store() = default;
  Result<void> exec(const char* sql, const char* what);
  Result<void> recover_abandoned();

  sqlite3* db_ = nullptr;
  std::string path_;
  Mode mode_ = Mode::ReadWrite;
  int recovered_ = 0;
};

/// Applies the schema migrations on a raw connection up to `target` (tests build old databases
/// with this). Each step runs in its own transaction.
Result<void> migrate(sqlite3* db, int target, const std::string& where);

}  // namespace trocar::metrics
