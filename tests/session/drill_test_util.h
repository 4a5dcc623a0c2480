// Helpers for the drill tests: load the flap-retraction drill, temporary databases, counters.
#pragma once

#include <sqlite3.h>

#include <cstdio>
#include <string>

#include <catch2/catch.hpp>

#include "trocar/lua/scenario.h"

namespace drill_test {

inline const char* kDrill = TROCAR_SOURCE_DIR "/scenarios/drills/flap_retraction.lua";

inline trocar::lua::LoadResult load_drill() {
  trocar::lua::LoadOptions o;
  o.data_root = TROCAR_SOURCE_DIR;
  trocar::lua::LoadResult r = trocar::lua::load_scenario(kDrill, o);
  std::string problems;
  for (const auto& p : r.problems) problems += p.text() + "\n";
  INFO(problems);
  REQUIRE(r.ok());
  return r;
}

/// A database path in the build tree, removed (with its WAL files) on construction and destruction.
struct TempDb {
  std::string path;
  explicit TempDb(const std::string& name) : path(std::string(TROCAR_BINARY_DIR) + "/drill_" + name + ".db") { clean(); }
  ~TempDb() { clean(); }
  TempDb(const TempDb&) = delete;
  TempDb& operator=(const TempDb&) = delete;
  void clean() const {
    for (const char* s : {"", "-wal", "-shm", "-journal"}) std::remove((path + s).c_str());
  }
};

/// The perf_counters value `name` of `session` (schema in docs/metrics.md); NaN when absent.
inline double counter(const std::string& db, long long session, const std::string& name) {
  sqlite3* h = nullptr;
  double v = std::nan("");
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT value FROM perf_counters WHERE session_id = ?1 AND name = ?2", -1, &st,
                           nullptr) == SQLITE_OK) {
      sqlite3_bind_int64(st, 1, session);
      sqlite3_bind_text(st, 2, name.c_str(), -1, SQLITE_TRANSIENT);
      if (sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_double(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return v;
}

}  // namespace drill_test
