// Private helpers around the SQLite C API: a statement wrapper and error messages that say what
// happened in words a user can act on (disk full, read-only, damaged file).
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>

#include "trocar/result.h"

namespace trocar::metrics::detail {

/// "disk full ..." / "database is read-only ..." / SQLite's message, prefixed by `what`.
inline std::string describe(sqlite3* db, const std::string& what) {
  const int code = db ? sqlite3_errcode(db) & 0xff : SQLITE_ERROR;
  std::string why;
  switch (code) {
    case SQLITE_FULL: why = "disk full (or the database size limit was reached)"; break;
    case SQLITE_READONLY: why = "the database is read-only (check file and folder permissions)"; break;
    case SQLITE_CORRUPT: why = "the database file is damaged"; break;
    case SQLITE_NOTADB: why = "the file is not a SQLite database"; break;
    case SQLITE_BUSY: why = "the database is locked by another writer"; break;
    case SQLITE_CANTOPEN: why = "cannot open the file"; break;
    case SQLITE_IOERR: why = "I/O error"; break;
    default: break;
  }
  std::string msg = what + ": ";
  msg += db ? sqlite3_errmsg(db) : "no connection";
  if (!why.empty()) msg += " (" + why + ")";
  return msg;
}

class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql) {
    rc_ = sqlite3_prepare_v2(db, sql, -1, &st_, nullptr);
  }
  ~Stmt() { sqlite3_finalize(st_); }
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  bool ok() const { return rc_ == SQLITE_OK; }
  Stmt& bind(int i, std::int64_t v) { sqlite3_bind_int64(st_, i, v); return *this; }
  Stmt& bind(int i, int v) { sqlite3_bind_int(st_, i, v); return *this; }
  Stmt& bind(int i, double v) { sqlite3_bind_double(st_, i, v); return *this; }
  Stmt& bind(int i, const std::string& v) {
    sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind_blob(int i, const void* p, std::size_t n) {
    sqlite3_bind_blob(st_, i, p, static_cast<int>(n), SQLITE_TRANSIENT);
    return *this;
  }
  Stmt& bind_null(int i) { sqlite3_bind_null(st_, i); return *this; }
  /// SQLITE_ROW, SQLITE_DONE or an error code.
  int step() { return sqlite3_step(st_); }
  void reset() { sqlite3_reset(st_); sqlite3_clear_bindings(st_); }

  std::int64_t i64(int c) const { return sqlite3_column_int64(st_, c); }
  double f64(int c) const { return sqlite3_column_double(st_, c); }
  bool is_null(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(st_, c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
             : std::string();
  }
  const void* blob(int c) const { return sqlite3_column_blob(st_, c); }
  std::size_t bytes(int c) const { return static_cast<std::size_t>(sqlite3_column_bytes(st_, c)); }

 private:
  sqlite3_stmt* st_ = nullptr;
  int rc_ = SQLITE_OK;
};

}  // namespace trocar::metrics::detail
