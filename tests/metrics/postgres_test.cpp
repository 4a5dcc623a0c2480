// The PostgreSQL backend on a real server (the test server of pg_test_db.h): what only a server
// has. Bad connection strings and unreachable servers get clear messages without the password; a
// foreign database is refused and left alone; stations opening a new database at once migrate it
// once; the roles of docs/institution.md (run from the document itself) let trainees see their own
// sessions and educators their cohort; trocar report and trocar sync work against it.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pg_test_db.h"
#include "session_fixture.h"
#include "temp_dir.h"
#include "trocar/metrics/store.h"

using namespace trocar::metrics;
using trocar::metrics::test::PgTestDb;

namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("postgresql: server targets are recognised and shown without their password",
          "[store][postgresql]") {
  CHECK(is_server_target("postgresql://alice@db.example.org/trocar"));
  CHECK(is_server_target("postgres://db/trocar"));
  CHECK(is_server_target("host=/tmp port=5432 dbname=trocar"));
  CHECK(is_server_target("  dbname = trocar"));
  CHECK_FALSE(is_server_target("sessions.db"));
  CHECK_FALSE(is_server_target("./host=x.db"));
  CHECK_FALSE(is_server_target("colour=blue.db"));
  CHECK_FALSE(is_server_target(""));

  CHECK(redact_target("postgresql://alice:s3cr3t@db.example.org:5433/trocar?sslmode=verify-full") ==
        "postgresql://alice:***@db.example.org:5433/trocar?sslmode=verify-full");
  CHECK(redact_target("postgresql://db/trocar?user=bob&password=s3cr3t&sslmode=require") ==
        "postgresql://db/trocar?user=bob&password=***&sslmode=require");
  CHECK(redact_target("host=db password=s3cr3t dbname=trocar") ==
        "host=db password=*** dbname=trocar");
  CHECK(redact_target(R"(host=db password = 'it\'s s3cr3t' sslpassword=k3y)") ==
        "host=db password = '***' sslpassword=***");
  // malformed (libpq refuses it): everything after the password's start is hidden
  CHECK(redact_target("host=db password = 'it''s s3cr3t' port=1") == "host=db password = '***");
  CHECK(redact_target("host=db password='s3cr3t") == "host=db password='***");
  CHECK(redact_target("postgresql://alice@db/trocar") == "postgresql://alice@db/trocar");
  CHECK(redact_target("sessions.db") == "sessions.db");
  CHECK(redact_message("auth failed for s3cr3t and s3cr3t", "host=db password=s3cr3t") ==
        "auth failed for *** and ***");
}

TEST_CASE(
    "postgresql: a bad connection string or an unreachable server is a clear error without the "
    "password",
    "[store][postgresql]") {
  auto bad = Store::open("postgresql://alice:s3cr3t@db/trocar?bogus_option=1");
  REQUIRE_FALSE(bad.ok());
  CHECK_FALSE(contains(bad.error().message(), "s3cr3t"));
#if !TROCAR_TEST_POSTGRESQL
  // a build without the backend still knows a server when it sees one, and says what is missing
  CHECK(contains(bad.error().message(), "built without PostgreSQL"));
  CHECK(contains(bad.error().message(), "TROCAR_WITH_POSTGRESQL"));
  return;
#endif
  CHECK(contains(bad.error().message(), "invalid PostgreSQL connection string"));

  auto quote = Store::open("host=db password='s3cr3t");
  REQUIRE_FALSE(quote.ok());
  CHECK_FALSE(contains(quote.error().message(), "s3cr3t"));

  trocar::metrics::test::TempDir dir;  // a socket folder with no server in it
  auto gone = Store::open("host=" + dir.path() +
                          " port=5432 user=alice password=s3cr3t dbname=trocar connect_timeout=2");
  REQUIRE_FALSE(gone.ok());
  INFO(gone.error().message());
  CHECK(contains(gone.error().message(), "cannot connect to the PostgreSQL server"));
  CHECK_FALSE(contains(gone.error().message(), "s3cr3t"));
  CHECK(contains(gone.error().message(), "password=***"));
  auto ro =
      Store::open("host=" + dir.path() + " dbname=trocar connect_timeout=2", Store::Mode::ReadOnly);
  CHECK_FALSE(ro.ok());
}

#if TROCAR_TEST_POSTGRESQL

#define TROCAR_PG_DB(db)                       \
  std::string why_##db;                        \
  auto db = PgTestDb::create(why_##db);        \
  if (!db) {                                   \
    WARN("PostgreSQL: skipped: " << why_##db); \
    return;                                    \
  }

using trocar::metrics::test::pg_exec;
using trocar::metrics::test::pg_scalar;

TEST_CASE(
    "postgresql: a missing database, a foreign one and an empty one are refused and left alone",
    "[store][postgresql]") {
  TROCAR_PG_DB(db);
  auto missing = Store::open(db->server() + " dbname=" + db->name() + "_absent password=s3cr3t");
  REQUIRE_FALSE(missing.ok());
  CHECK(contains(missing.error().message(), "does not exist"));
  CHECK_FALSE(contains(missing.error().message(), "s3cr3t"));

  auto empty = Store::open(db->conninfo(), Store::Mode::ReadOnly);
  REQUIRE_FALSE(empty.ok());
  CHECK(contains(empty.error().message(), "empty database"));

  REQUIRE(
      pg_exec(db->conninfo(), "CREATE TABLE invoices(id integer); INSERT INTO invoices VALUES (1)")
          .empty());
  auto foreign = Store::open(db->conninfo());
  REQUIRE_FALSE(foreign.ok());
  CHECK(contains(foreign.error().message(), "not a Trocar session database"));
  CHECK(pg_scalar(db->conninfo(), "SELECT count(*) FROM pg_tables WHERE schemaname = 'public'") ==
        "1");
  CHECK(pg_scalar(db->conninfo(), "SELECT id FROM invoices") == "1");
}

TEST_CASE("postgresql: eight stations opening a new database at once migrate it once",
          "[store][postgresql]") {
  TROCAR_PG_DB(db);
  std::vector<std::thread> th;
  std::vector<std::string> errors(8);
  for (int i = 0; i < 8; ++i)
    th.emplace_back([&, i] {
      auto s = Store::open(db->conninfo());
      if (!s)
        errors[static_cast<std::size_t>(i)] = s.error().message();
      else if (s->schema_version() != kSchemaVersion)
        errors[static_cast<std::size_t>(i)] = "wrong version";
    });
  for (auto& t : th) t.join();
  for (const auto& e : errors) CHECK(e.empty());
  CHECK(pg_scalar(db->conninfo(), "SELECT count(*) FROM trocar_schema") == "1");
  CHECK(pg_scalar(db->conninfo(), "SELECT version FROM trocar_schema") ==
        std::to_string(kSchemaVersion));
}

namespace {

// the SQL of docs/institution.md between <!-- roles:begin --> and <!-- roles:end -->, statement by
// statement (comments dropped)
std::vector<std::string> documented_role_statements() {
  std::ifstream in(std::string(TROCAR_SOURCE_DIR) + "/docs/institution.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto b = doc.find("<!-- roles:begin -->");
  const auto e = doc.find("<!-- roles:end -->");
  std::vector<std::string> out;
  if (b == std::string::npos || e == std::string::npos) return out;
  std::istringstream block(doc.substr(b, e - b));
  std::string line, stmt;
  while (std::getline(block, line)) {
    if (line.rfind("```", 0) == 0 || line.rfind("<!--", 0) == 0) continue;
    if (const auto c = line.find("--"); c != std::string::npos) line = line.substr(0, c);
    stmt += line + "\n";
    if (line.find(';') != std::string::npos) {
      out.push_back(stmt);
      stmt.clear();
    }
  }
  return out;
}

std::string as_role(const PgTestDb& db, const std::string& role) {
  return db.conninfo() + " user=" + role;
}

}  // namespace

TEST_CASE(
    "postgresql: with the roles of docs/institution.md trainees see their own sessions, educators "
    "their cohort",
    "[store][postgresql][access]") {
  TROCAR_PG_DB(db);
  // the owner creates the schema (the first open), then an administrator runs the documented SQL
  REQUIRE(Store::open(db->conninfo()).ok());
  const auto statements = documented_role_statements();
  REQUIRE(statements.size() >= 10);
  for (const auto& sql : statements) {
    const std::string err = pg_exec(db->conninfo(), sql);
    // the roles are the server's, not the database's: an earlier run may have made them
    INFO(sql << " -> " << err);
    CHECK((err.empty() || (contains(sql, "CREATE ROLE") && contains(err, "already exists"))));
  }

  // a station records three trainees' sessions
  std::int64_t ids[3] = {};
  {
    auto station = Store::open(as_role(*db, "station01"));
    REQUIRE(station.ok());
    const char* names[3] = {"alice", "bob", "carol"};
    for (int i = 0; i < 3; ++i) {
      SessionDef d;
      d.trainee = names[i];
      d.instruments = {"grasper"};
      auto id = station->begin_session(d);
      REQUIRE(id.ok());
      ids[i] = *id;
      ToolSample s;
      REQUIRE(station->append_sample_block(*id, &s, 1).ok());
      REQUIRE(station->end_session(*id, "completed", 1.0).ok());
    }
    CHECK(station->sessions()->size() == 3);
  }
  auto visible = [&](const std::string& role) {
    std::vector<std::string> out;
    auto s = Store::open(as_role(*db, role), Store::Mode::ReadOnly);
    if (!s) return std::vector<std::string>{"error: " + s.error().message()};
    auto list = s->sessions();
    if (!list) return std::vector<std::string>{"error: " + list.error().message()};
    for (const auto& x : *list) out.push_back(x.trainee);
    return out;
  };
  CHECK(visible("alice") == std::vector<std::string>{"alice"});
  CHECK(visible("bob") == std::vector<std::string>{"bob"});
  CHECK(visible("dr_grey") == (std::vector<std::string>{"alice", "bob"}));

  auto alice = Store::open(as_role(*db, "alice"));  // read-write open: allowed, writes are not
  REQUIRE(alice.ok());
  CHECK(alice->samples(ids[0])->size() == 1);
  CHECK(alice->samples(ids[2])->empty());
  CHECK_FALSE(alice->session(ids[2]).ok());
  SessionDef mine;
  mine.trainee = "alice";
  auto write = alice->begin_session(mine);
  REQUIRE_FALSE(write.ok());
  CHECK(contains(write.error().message(), "permission denied"));

  // a login without any Trocar role sees nothing at all
  (void)pg_exec(db->conninfo(), "CREATE ROLE mallory LOGIN");
  auto m = Store::open(as_role(*db, "mallory"), Store::Mode::ReadOnly);
  REQUIRE_FALSE(m.ok());
  CHECK(contains(m.error().message(), "permission denied"));
}

namespace {

int run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("postgresql: trocar sync uploads a station's file once, and trocar report reads the server",
          "[store][postgresql][cli]") {
  const std::string trocar = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  if (!std::filesystem::exists(trocar)) {
    WARN("SKIP: " << trocar << " is not built");
    return;
  }
  TROCAR_PG_DB(db);
  trocar::metrics::test::TempDir dir;
  const std::string file = dir.file("station.db");
  auto rec = trocar::metrics::test::record_fixture_session(file, "alice", 1.0);
  REQUIRE(rec.id != 0);
  // a password in the target is passed to libpq (trust auth ignores it) and never printed
  const std::string target = db->conninfo() + " password=s3cr3t";
  std::string out;
  REQUIRE(run(trocar + " sync --from " + file + " --to '" + target + "' 2>&1", out) == 0);
  INFO(out);
  CHECK(contains(out, "1 copied"));
  CHECK_FALSE(contains(out, "s3cr3t"));
  REQUIRE(run(trocar + " sync --from " + file + " --to '" + target + "' --json 2>&1", out) == 0);
  CHECK(contains(out, "\"copied\": 0"));
  CHECK(contains(out, "\"already_there\": 1"));
  CHECK(pg_scalar(db->conninfo(), "SELECT count(*) FROM sessions") == "1");

  REQUIRE(run("TROCAR_DB='" + target + "' " + trocar + " report --format json 2>&1", out) == 0);
  CHECK(contains(out, "\"trainee\": \"alice\""));
  CHECK_FALSE(contains(out, "s3cr3t"));
  CHECK(run(trocar + " report --db 'postgresql://u:s3cr3t@/nodb?host=" + dir.path() + "' 2>&1",
            out) == 1);
  CHECK(contains(out, "cannot connect"));
  CHECK_FALSE(contains(out, "s3cr3t"));
  CHECK(run(trocar + " sync --from " + dir.file("absent.db") + " --to '" + target + "' 2>&1",
            out) == 1);
  CHECK_FALSE(std::filesystem::exists(dir.file("absent.db")));
}

#endif
