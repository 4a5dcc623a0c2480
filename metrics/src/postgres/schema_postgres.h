// The PostgreSQL schema's version and its migrations (schema_postgres.cpp).
#pragma once

#include <libpq-fe.h>

#include <cstdint>
#include <string>

#include "trocar/metrics/store.h"

namespace trocar::metrics::detail {

/// What a connection finds in its current schema.
struct PgSchemaState {
  bool has_schema_table = false;  // a trocar_schema table exists
  std::int64_t tables = 0;        // tables (and views) in the current schema, Trocar's or not
  std::int64_t application_id = 0;
  int version = 0;
};

Result<PgSchemaState> pg_schema_state(PGconn* conn, const std::string& where);
/// Migrates the current schema up to `target`, one transaction per step.
Result<void> pg_migrate(PGconn* conn, int target, const std::string& where);

}  // namespace trocar::metrics::detail
