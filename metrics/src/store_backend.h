// The interface the two store backends implement (SQLite: store_sqlite.cpp; PostgreSQL:
// postgres/store_postgres.cpp). Store (store.cpp) forwards to it and adds what is the same for
// both: argument checks, the combined reads, snapshots. Every message a backend returns is already
// prefixed by its (redacted) target.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "trocar/metrics/store.h"

namespace trocar::metrics::detail {

class StoreBackend {
 public:
  virtual ~StoreBackend() = default;

  virtual const char* name() const = 0;
  virtual int schema_version() = 0;
  virtual int recovered_sessions() const = 0;

  virtual Result<std::int64_t> begin_session(const SessionDef& def, const std::string& station,
                                             const std::string& uuid) = 0;
  virtual Result<void> end_session(std::int64_t session, const std::string& outcome,
                                   double duration_s, const std::string& abort_reason) = 0;
  virtual Result<void> begin_transaction() = 0;
  virtual Result<void> commit() = 0;
  virtual Result<void> rollback() = 0;
  /// A read-only snapshot: every read until end_snapshot() sees the same committed state.
  virtual Result<void> begin_snapshot() = 0;
  virtual void end_snapshot() = 0;
  virtual Result<void> append_block(std::int64_t session, const RawSampleBlock& block) = 0;
  virtual Result<void> append_event(std::int64_t session, const StoredEvent& e) = 0;
  virtual Result<void> heartbeat(std::int64_t session, double last_t) = 0;
  virtual Result<void> put_step_results(std::int64_t session,
                                        const std::vector<StepResult>& steps) = 0;
  virtual Result<void> put_metrics(std::int64_t session,
                                   const std::vector<MetricValue>& values) = 0;
  virtual Result<void> put_score(std::int64_t session, const StoredScore& score) = 0;
  virtual Result<void> put_counter(std::int64_t session, const StoredCounter& c) = 0;
  virtual Result<void> set_max_page_count(std::int64_t pages) = 0;
  /// Inserts the session row of an imported record (its station, uuid, times and outcome) with
  /// its instruments; nothing when (station, uuid) exists. Inside the caller's transaction.
  virtual Result<std::optional<std::int64_t>> insert_imported(const SessionInfo& info) = 0;

  virtual Result<std::vector<SessionInfo>> sessions(const SessionFilter& filter) = 0;
  virtual Result<SessionInfo> session(std::int64_t id) = 0;
  virtual Result<std::optional<std::int64_t>> find_session(const std::string& station,
                                                           const std::string& uuid) = 0;
  virtual Result<std::vector<RawSampleBlock>> blocks(std::int64_t session) = 0;
  virtual Result<std::vector<StoredEvent>> events(std::int64_t session) = 0;
  virtual Result<std::vector<StepResult>> step_results(std::int64_t session) = 0;
  virtual Result<std::vector<MetricValue>> metrics(std::int64_t session) = 0;
  virtual Result<std::optional<StoredScore>> score(std::int64_t session) = 0;
  virtual Result<std::vector<StoredCounter>> counters(std::int64_t session) = 0;
  virtual Result<std::string> integrity_check() = 0;
  virtual sqlite3* sqlite_handle() const { return nullptr; }
};

/// Opens a SQLite file (store_sqlite.cpp).
Result<std::unique_ptr<StoreBackend>> open_sqlite(const std::string& path, Store::Mode mode);
/// Connects to a PostgreSQL server (postgres/store_postgres.cpp; without TROCAR_WITH_POSTGRESQL
/// an error saying so). `shown` is the redacted target for messages.
Result<std::unique_ptr<StoreBackend>> open_postgres(const std::string& conninfo,
                                                    const std::string& shown, Store::Mode mode);

/// Seconds since 1970 UTC, now.
double unix_now();
/// A random RFC 4122 version 4 uuid, lower-case hex with dashes.
std::string new_uuid();

/// A writer that has not sent a heartbeat for this long is abandoned even if its process (or its
/// server connection) still seems alive (pids are reused, connections hang), s.
constexpr double kHeartbeatStale_s = 30.0;

}  // namespace trocar::metrics::detail
