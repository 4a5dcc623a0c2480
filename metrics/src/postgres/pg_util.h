// Private helpers around libpq: a result wrapper, statement parameters, and error messages that
// say what happened in words a user can act on (server unreachable, permission, disk full).
// Parameters go as text (numbers printed exactly) except blobs, which go as binary.
#pragma once

#include <libpq-fe.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace trocar::metrics::detail {

class PgResult {
 public:
  explicit PgResult(PGresult* r = nullptr) : r_(r) {}
  ~PgResult() { PQclear(r_); }
  PgResult(PgResult&& o) noexcept : r_(std::exchange(o.r_, nullptr)) {}
  PgResult& operator=(PgResult&& o) noexcept {
    if (this != &o) {
      PQclear(r_);
      r_ = std::exchange(o.r_, nullptr);
    }
    return *this;
  }
  PgResult(const PgResult&) = delete;
  PgResult& operator=(const PgResult&) = delete;

  bool ok() const {
    const ExecStatusType s = r_ ? PQresultStatus(r_) : PGRES_FATAL_ERROR;
    return s == PGRES_COMMAND_OK || s == PGRES_TUPLES_OK;
  }
  const PGresult* get() const { return r_; }
  int rows() const { return r_ ? PQntuples(r_) : 0; }
  /// The command tag, e.g. "COMMIT" (or "ROLLBACK" for a COMMIT of a failed transaction).
  std::string command() const { return r_ ? PQcmdStatus(r_) : ""; }
  /// Rows changed by an INSERT/UPDATE/DELETE.
  long changed() const { return r_ ? std::strtol(PQcmdTuples(r_), nullptr, 10) : 0; }
  bool is_null(int row, int col) const { return PQgetisnull(r_, row, col) != 0; }
  std::string text(int row, int col) const {
    return std::string(PQgetvalue(r_, row, col),
                       static_cast<std::size_t>(PQgetlength(r_, row, col)));
  }
  std::int64_t i64(int row, int col) const {
    return std::strtoll(PQgetvalue(r_, row, col), nullptr, 10);
  }
  /// float8 text: PostgreSQL 12+ prints the shortest exact form, so strtod gives the same double.
  double f64(int row, int col) const { return std::strtod(PQgetvalue(r_, row, col), nullptr); }
  /// Binary-format result columns (network byte order).
  std::int64_t bin_i64(int row, int col) const {
    const auto* p = reinterpret_cast<const unsigned char*>(PQgetvalue(r_, row, col));
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return static_cast<std::int64_t>(v);
  }
  double bin_f64(int row, int col) const {
    const std::uint64_t v = static_cast<std::uint64_t>(bin_i64(row, col));
    double d;
    std::memcpy(&d, &v, sizeof d);
    return d;
  }
  const char* bin_data(int row, int col) const { return PQgetvalue(r_, row, col); }
  std::size_t bin_size(int row, int col) const {
    return static_cast<std::size_t>(PQgetlength(r_, row, col));
  }
  /// The five-character SQLSTATE of a failed statement, "" if none.
  std::string sqlstate() const {
    const char* s = r_ ? PQresultErrorField(r_, PG_DIAG_SQLSTATE) : nullptr;
    return s ? s : "";
  }

 private:
  PGresult* r_;
};

/// Statement parameters $1..$n.
class PgParams {
 public:
  PgParams& add(std::int64_t v) { return put(std::to_string(v), 0, false); }
  PgParams& add(int v) { return put(std::to_string(v), 0, false); }
  PgParams& add(double v) {
    if (std::isnan(v)) return put("NaN", 0, false);
    if (std::isinf(v)) return put(v > 0 ? "Infinity" : "-Infinity", 0, false);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);  // 17 significant digits: the same double back
    return put(buf, 0, false);
  }
  PgParams& add(const std::string& v) { return put(v, 0, false); }
  PgParams& add_null() { return put("", 0, true); }
  PgParams& add_bytes(const void* p, std::size_t n) {
    return put(std::string(static_cast<const char*>(p), n), 1, false);
  }

  int size() const { return static_cast<int>(values_.size()); }
  /// Pointers for PQexecParams; valid until the next add().
  void pointers(std::vector<const char*>& v, std::vector<int>& len, std::vector<int>& fmt) const {
    v.clear();
    len.clear();
    fmt.clear();
    for (std::size_t i = 0; i < values_.size(); ++i) {
      v.push_back(null_[i] ? nullptr : values_[i].data());
      len.push_back(static_cast<int>(values_[i].size()));
      fmt.push_back(formats_[i]);
    }
  }

 private:
  PgParams& put(std::string v, int format, bool null) {
    values_.push_back(std::move(v));
    formats_.push_back(format);
    null_.push_back(null);
    return *this;
  }
  std::vector<std::string> values_;
  std::vector<int> formats_;
  std::vector<bool> null_;
};

/// libpq's message for a failed statement (or connection), trimmed, with a plain-words reason for
/// the SQLSTATEs a user can act on.
inline std::string pg_describe(PGconn* conn, const PgResult& r, const std::string& what) {
  std::string msg = r.get() ? PQresultErrorMessage(r.get()) : "";
  if (msg.empty() && conn) msg = PQerrorMessage(conn);
  while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
  if (msg.rfind("ERROR:  ", 0) == 0) msg = msg.substr(8);
  const std::string state = r.sqlstate();
  std::string why;
  if (!conn || PQstatus(conn) == CONNECTION_BAD || state.rfind("08", 0) == 0 || state == "57P01")
    why = "the connection to the PostgreSQL server was lost";
  else if (state == "42501")
    why = "permission denied for this role (docs/institution.md lists the roles and grants)";
  else if (state == "53100")
    why = "the server's disk is full";
  else if (state == "25006")
    why = "opened read-only";
  else if (state == "53300")
    why = "the server has no free connection slots";
  std::string out = what + ": " + (msg.empty() ? std::string("unknown error") : msg);
  if (!why.empty()) out += " (" + why + ")";
  return out;
}

}  // namespace trocar::metrics::detail
