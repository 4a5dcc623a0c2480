// The SQLite schema and its migrations. Version N of the schema is what migrations 1..N produce
// from an empty database; a migration is never edited once released, only appended. The
// PostgreSQL backend has the same versions in its own dialect (postgres/schema_postgres.cpp).
// docs/metrics.md describes every table.
#include <sqlite3.h>

#include <string>

#include "trocar/metrics/store.h"

namespace trocar::metrics {

namespace {

// migration i turns schema version i into version i + 1
const char* const kMigrations[] = {
    // 0 -> 1: the first schema
    R"sql(
CREATE TABLE trainees(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  created_unix REAL NOT NULL
);
CREATE TABLE scenarios(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  version TEXT NOT NULL,
  content_hash TEXT NOT NULL DEFAULT '',
  UNIQUE(name, version, content_hash)
);
CREATE TABLE sessions(
  id INTEGER PRIMARY KEY,
  trainee_id INTEGER NOT NULL REFERENCES trainees(id),
  scenario_id INTEGER NOT NULL REFERENCES scenarios(id),
  start_unix REAL NOT NULL,
  end_unix REAL,
  duration_s REAL NOT NULL DEFAULT 0,
  device TEXT NOT NULL DEFAULT '',
  engine_version TEXT NOT NULL DEFAULT '',
  outcome TEXT NOT NULL DEFAULT 'running'
    CHECK(outcome IN ('running','completed','failed','aborted')),
  abort_reason TEXT NOT NULL DEFAULT '',
  sample_rate_hz REAL NOT NULL DEFAULT 1000,
  scoring_rules TEXT NOT NULL DEFAULT '{}',
  metric_settings TEXT NOT NULL DEFAULT '{}',
  writer_pid INTEGER,
  heartbeat_unix REAL
);
CREATE INDEX sessions_trainee ON sessions(trainee_id, start_unix);
CREATE TABLE instruments(
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  name TEXT NOT NULL,
  PRIMARY KEY(session_id, idx)
);
CREATE TABLE sample_blocks(
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  instrument INTEGER NOT NULL,
  t0 REAL NOT NULL,
  t1 REAL NOT NULL,
  count INTEGER NOT NULL,
  format INTEGER NOT NULL DEFAULT 1,
  data BLOB NOT NULL
);
CREATE INDEX sample_blocks_session ON sample_blocks(session_id, t0);
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  t REAL NOT NULL,
  type TEXT NOT NULL,
  payload TEXT NOT NULL DEFAULT '{}'
);
CREATE INDEX events_session ON events(session_id, t);
CREATE TABLE step_results(
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  ord INTEGER NOT NULL,
  name TEXT NOT NULL,
  t_start REAL NOT NULL,
  t_end REAL NOT NULL,
  completed INTEGER NOT NULL DEFAULT 1,
  PRIMARY KEY(session_id, ord, name)
);
CREATE TABLE metric_values(
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  instrument INTEGER NOT NULL DEFAULT -1,
  value REAL,
  unit TEXT NOT NULL DEFAULT '',
  source TEXT NOT NULL DEFAULT 'builtin',
  PRIMARY KEY(session_id, name, instrument)
);
CREATE TABLE scores(
  session_id INTEGER PRIMARY KEY REFERENCES sessions(id) ON DELETE CASCADE,
  score REAL NOT NULL,
  passed INTEGER NOT NULL,
  critical_failure INTEGER NOT NULL DEFAULT 0,
  critical_reason TEXT NOT NULL DEFAULT '',
  fls_raw REAL,
  fls_normalized REAL,
  details TEXT NOT NULL DEFAULT '{}'
);
)sql",
    // 1 -> 2: engine performance counters (design guide item 14: a slow session is explainable)
    R"sql(
CREATE TABLE perf_counters(
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  t REAL NOT NULL,
  name TEXT NOT NULL,
  value REAL NOT NULL
);
CREATE INDEX perf_counters_session ON perf_counters(session_id, name, t);
)sql",
    // 2 -> 3: a session's identity beyond this file (trocar sync): the station that recorded it
    // and a random uuid; sessions recorded before get a fresh uuid and an empty station
    R"sql(
ALTER TABLE sessions ADD COLUMN station_id TEXT NOT NULL DEFAULT '';
ALTER TABLE sessions ADD COLUMN session_uuid TEXT;
UPDATE sessions SET session_uuid = lower(hex(randomblob(4)) || '-' || hex(randomblob(2)) || '-4' ||
  substr(hex(randomblob(2)), 2) || '-' || substr('89ab', 1 + (abs(random()) % 4), 1) ||
  substr(hex(randomblob(2)), 2) || '-' || hex(randomblob(6)));
CREATE UNIQUE INDEX sessions_identity ON sessions(station_id, session_uuid);
)sql",
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion,
              "one migration per schema version");

int user_version(sqlite3* db) {
  sqlite3_stmt* st = nullptr;
  int v = -1;
  if (sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW)
    v = sqlite3_column_int(st, 0);
  sqlite3_finalize(st);
  return v;
}

}  // namespace

Result<void> migrate(sqlite3* db, int target, const std::string& where) {
  int v = user_version(db);
  if (v < 0) return make_error(where, std::string("cannot read the schema version: ") + sqlite3_errmsg(db));
  while (v < target) {
    const std::string sql = std::string("BEGIN IMMEDIATE;\n") + kMigrations[v] +
                            "PRAGMA user_version = " + std::to_string(v + 1) + ";\n" +
                            "PRAGMA application_id = " + std::to_string(kApplicationId) + ";\nCOMMIT;";
    char* msg = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &msg) != SQLITE_OK) {
      std::string what = "schema migration " + std::to_string(v) + " -> " + std::to_string(v + 1) +
                         " failed: " + (msg ? msg : sqlite3_errmsg(db));
      sqlite3_free(msg);
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      return make_error(where, what);
    }
    ++v;
  }
  return {};
}

}  // namespace trocar::metrics
