// The PostgreSQL server of the tests and a fresh database on it per test.
//
// Under CTest the server is a fixture ("metrics: postgresql test server start/stop", module.cmake)
// and TROCAR_TEST_PG_STATE names its state file; a test binary run by hand starts its own server
// with the same script (scripts/pg-test-server) and stops it at exit. Each PgTestDb is a new
// database, dropped at scope exit, so tests running in parallel never see each other's sessions.
// Without the server binaries (or in a build without PostgreSQL) create() says why and the test
// skips with that message; in CI the binaries are installed, so the tests run.
#pragma once

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#if TROCAR_TEST_POSTGRESQL
#include <libpq-fe.h>
#endif

namespace trocar::metrics::test {

#if TROCAR_TEST_POSTGRESQL

/// Runs SQL on a connection string; "" on success, else the server's message.
inline std::string pg_exec(const std::string& conninfo, const std::string& sql) {
  PGconn* c = PQconnectdb(conninfo.c_str());
  std::string err;
  if (PQstatus(c) != CONNECTION_OK) {
    err = PQerrorMessage(c);
  } else {
    PGresult* r = PQexec(c, sql.c_str());
    if (PQresultStatus(r) != PGRES_COMMAND_OK && PQresultStatus(r) != PGRES_TUPLES_OK)
      err = PQresultErrorMessage(r);
    PQclear(r);
  }
  PQfinish(c);
  return err;
}

/// The first column of the first row of a query, "" on error.
inline std::string pg_scalar(const std::string& conninfo, const std::string& sql) {
  PGconn* c = PQconnectdb(conninfo.c_str());
  std::string v;
  if (PQstatus(c) == CONNECTION_OK) {
    PGresult* r = PQexec(c, sql.c_str());
    if (PQresultStatus(r) == PGRES_TUPLES_OK && PQntuples(r) > 0) v = PQgetvalue(r, 0, 0);
    PQclear(r);
  }
  PQfinish(c);
  return v;
}

namespace detail {

inline std::string read_state(const std::string& file, std::string& why) {
  std::ifstream in(file);
  std::string line, conninfo;
  while (std::getline(in, line)) {
    if (line.rfind("absent: ", 0) == 0) why = line.substr(8);
    if (line.rfind("conninfo ", 0) == 0) conninfo = line.substr(9);
  }
  if (conninfo.empty() && why.empty())
    why = "the test server's state file " + file + " has no connection string";
  return conninfo;
}

// a server of our own when not run through CTest; stopped when the process exits
inline std::string own_server(std::string& why) {
  static std::string state, conninfo, reason;
  static bool started = false;
  if (!started) {
    started = true;
    state = "/tmp/trocar-pg-test-" + std::to_string(::getpid()) + ".state";
    const std::string cmd = std::string("'") + TROCAR_SOURCE_DIR +
                            "/scripts/pg-test-server' start '" + state + "' >/dev/null";
    if (std::system(cmd.c_str()) != 0) {
      reason = "scripts/pg-test-server could not start a server";
    } else {
      conninfo = read_state(state, reason);
      std::atexit([] {
        const std::string stop =
            std::string("'") + TROCAR_SOURCE_DIR + "/scripts/pg-test-server' stop '" + state + "'";
        if (std::system(stop.c_str()) != 0)
          std::fprintf(stderr, "could not stop the test server\n");
      });
    }
  }
  why = reason;
  return conninfo;
}

}  // namespace detail

/// The server's connection string (to its "postgres" database), or "" with `why` set.
inline std::string pg_server(std::string& why) {
  if (const char* s = std::getenv("TROCAR_TEST_PG_STATE"); s && *s)
    return detail::read_state(s, why);
  return detail::own_server(why);
}

class PgTestDb {
 public:
  /// A new empty database, or nothing with `why` set.
  static std::optional<PgTestDb> create(std::string& why) {
    const std::string server = pg_server(why);
    if (server.empty()) return std::nullopt;
    static std::atomic<int> counter{0};
    PgTestDb db;
    db.server_ = server;
    db.name_ = "trocar_t" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    if (std::string e = pg_exec(server, "CREATE DATABASE " + db.name_); !e.empty()) {
      why = "cannot create a test database: " + e;
      return std::nullopt;
    }
    db.conninfo_ = server + " dbname=" + db.name_;
    return db;
  }
  PgTestDb(PgTestDb&& o) noexcept
      : server_(std::move(o.server_)),
        name_(std::move(o.name_)),
        conninfo_(std::move(o.conninfo_)) {
    o.name_.clear();
  }
  PgTestDb& operator=(PgTestDb&&) = delete;
  PgTestDb(const PgTestDb&) = delete;
  ~PgTestDb() {
    if (!name_.empty())
      (void)pg_exec(server_, "DROP DATABASE IF EXISTS " + name_ + " WITH (FORCE)");
  }
  /// libpq key=value connection string of this database.
  const std::string& conninfo() const { return conninfo_; }
  const std::string& server() const { return server_; }
  const std::string& name() const { return name_; }

 private:
  PgTestDb() = default;
  std::string server_, name_, conninfo_;
};

#else

class PgTestDb {
 public:
  static std::optional<PgTestDb> create(std::string& why) {
    why = "this build has no PostgreSQL backend (TROCAR_WITH_POSTGRESQL=OFF)";
    return std::nullopt;
  }
  const std::string& conninfo() const { return conninfo_; }

 private:
  std::string conninfo_;
};

#endif

}  // namespace trocar::metrics::test
