// One database of either backend for the parametrised store tests:
//   auto t = BackendTarget::make(GENERATE(as<std::string>{}, "sqlite", "postgresql"));
//   if (t.skipped()) return;   (after a WARN with the reason, PostgreSQL only)
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "pg_test_db.h"
#include "temp_dir.h"

namespace trocar::metrics::test {

struct BackendTarget {
  std::string backend;  // "sqlite" or "postgresql"
  std::string target;   // what Store::open takes
  std::string skip;     // why this backend cannot run here ("" = it runs)
  std::unique_ptr<TempDir> dir;
  std::optional<PgTestDb> pg;

  static BackendTarget make(const std::string& backend) {
    BackendTarget t;
    t.backend = backend;
    t.dir = std::make_unique<TempDir>();
    if (backend == "sqlite") {
      t.target = t.dir->file("sessions.db");
    } else {
      if (auto db = PgTestDb::create(t.skip)) {
        t.pg.emplace(std::move(*db));
        t.target = t.pg->conninfo();
      }
    }
    return t;
  }
  bool skipped() const { return !skip.empty(); }
};

}  // namespace trocar::metrics::test
