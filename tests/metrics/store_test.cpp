// Store: schema and migrations, refusal of foreign/damaged/newer files, clear errors, round trips.
#include <catch2/catch.hpp>
#include <sqlite3.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "temp_dir.h"
#include "trocar/metrics/recorder.h"
#include "trocar/metrics/store.h"

using namespace trocar::metrics;
using trocar::metrics::test::TempDir;

namespace {

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << data;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

SessionDef two_tools() {
  SessionDef d;
  d.trainee = "alice";
  d.scenario = "peg_transfer";
  d.scenario_version = "1.2";
  d.scenario_hash = "abc123";
  d.device = "replay";
  d.instruments = {"left grasper", "right grasper"};
  return d;
}

std::int64_t scalar(sqlite3* db, const char* sql) {
  sqlite3_stmt* st = nullptr;
  std::int64_t v = -1;
  if (sqlite3_prepare_v2(db, sql, -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  return v;
}

}  // namespace

TEST_CASE("a new database gets the current schema, WAL mode and Trocar's application id", "[store]") {
  TempDir dir;
  const std::string path = dir.file("nested/folder/sessions.db");  // parent folders are created
  auto s = Store::open(path);
  REQUIRE(s.ok());
  CHECK(s->schema_version() == kSchemaVersion);
  CHECK(scalar(s->handle(), "PRAGMA application_id") == kApplicationId);
  sqlite3_stmt* st = nullptr;
  REQUIRE(sqlite3_prepare_v2(s->handle(), "PRAGMA journal_mode", -1, &st, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(st) == SQLITE_ROW);
  CHECK(std::string(reinterpret_cast<const char*>(sqlite3_column_text(st, 0))) == "wal");
  sqlite3_finalize(st);
  CHECK(scalar(s->handle(), "SELECT count(*) FROM sqlite_master WHERE name = 'perf_counters'") == 1);
  // opening again is a no-op
  auto again = Store::open(path);
  REQUIRE(again.ok());
  CHECK(again->schema_version() == kSchemaVersion);
}

TEST_CASE("the default path follows TROCAR_DB, XDG_DATA_HOME, then HOME", "[store]") {
  const char* old_db = std::getenv("TROCAR_DB");
  const char* old_xdg = std::getenv("XDG_DATA_HOME");
  const char* old_home = std::getenv("HOME");
  const std::string save_db = old_db ? old_db : "", save_xdg = old_xdg ? old_xdg : "", save_home = old_home ? old_home : "";
  ::unsetenv("TROCAR_DB");
  ::setenv("XDG_DATA_HOME", "/data/x", 1);
  CHECK(Store::default_path() == "/data/x/trocar/sessions.db");
  ::unsetenv("XDG_DATA_HOME");
  ::setenv("HOME", "/home/u", 1);
  CHECK(Store::default_path() == "/home/u/.local/share/trocar/sessions.db");
  ::setenv("TROCAR_DB", "/tmp/explicit.db", 1);
  CHECK(Store::default_path() == "/tmp/explicit.db");
  // restore
  if (old_db) ::setenv("TROCAR_DB", save_db.c_str(), 1); else ::unsetenv("TROCAR_DB");
  if (old_xdg) ::setenv("XDG_DATA_HOME", save_xdg.c_str(), 1); else ::unsetenv("XDG_DATA_HOME");
  if (old_home) ::setenv("HOME", save_home.c_str(), 1); else ::unsetenv("HOME");
}

TEST_CASE("a database from a newer schema is refused with a clear message", "[store]") {
  TempDir dir;
  const std::string path = dir.file("s.db");
  {
    auto s = Store::open(path);
    REQUIRE(s.ok());
    REQUIRE(sqlite3_exec(s->handle(), "PRAGMA user_version = 99", nullptr, nullptr, nullptr) == SQLITE_OK);
  }
  auto s = Store::open(path);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message(), "schema version 99 is newer"));
  CHECK(contains(s.error().message(), path));
  CHECK_FALSE(Store::open(path, Store::Mode::ReadOnly).ok());
}

TEST_CASE("a file that is not SQLite is refused and left untouched", "[store]") {
  TempDir dir;
  const std::string path = dir.file("notes.db");
  const std::string content = "these are a trainee's notes, not a database\n";
  write_bytes(path, content);
  auto s = Store::open(path);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message(), "not a SQLite database"));
  CHECK(read_bytes(path) == content);
}

TEST_CASE("a damaged SQLite file is refused and left untouched", "[store]") {
  TempDir dir;
  const std::string path = dir.file("broken.db");
  {
    auto s = Store::open(path);
    REQUIRE(s.ok());
    REQUIRE(s->begin_session(two_tools()).ok());
  }
  std::string bytes = read_bytes(path);
  REQUIRE(bytes.size() >= 4096);
  // keep the 100-byte header, scribble over the rest of page 1 (the schema catalogue's b-tree)
  for (std::size_t i = 100; i < 4096; ++i) bytes[i] = static_cast<char>(0xA5);
  write_bytes(path, bytes);
  auto s = Store::open(path);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message(), "damaged"));
  CHECK(read_bytes(path) == bytes);
}

TEST_CASE("another application's SQLite database is refused", "[store]") {
  TempDir dir;
  const std::string path = dir.file("other.db");
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  REQUIRE(sqlite3_exec(db, "CREATE TABLE invoices(id INTEGER); INSERT INTO invoices VALUES(1);", nullptr, nullptr, nullptr) == SQLITE_OK);
  sqlite3_close(db);
  const std::string before = read_bytes(path);
  auto s = Store::open(path);
  REQUIRE_FALSE(s.ok());
  CHECK(contains(s.error().message(), "not a Trocar session database"));
  CHECK(read_bytes(path) == before);
}

TEST_CASE("an unwritable path gives a clear error", "[store]") {
  TempDir dir;
  write_bytes(dir.file("plainfile"), "x");
  auto s = Store::open(dir.file("plainfile/sessions.db"));
  REQUIRE_FALSE(s.ok());
  INFO(s.error().message());
  CHECK(contains(s.error().message(), "plainfile is not a folder"));
  auto d = Store::open(dir.path());
  REQUIRE_FALSE(d.ok());
  CHECK(contains(d.error().message(), "is a folder"));
  auto ro = Store::open(dir.file("absent.db"), Store::Mode::ReadOnly);
  REQUIRE_FALSE(ro.ok());
  CHECK(contains(ro.error().message(), "no session database"));
}

TEST_CASE("a version-1 database is migrated to the current schema, keeping its sessions", "[store]") {
  TempDir dir;
  const std::string path = dir.file("v1.db");
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(path.c_str(), &db) == SQLITE_OK);
  REQUIRE(migrate(db, 1, path).ok());
  REQUIRE(sqlite3_exec(db,
                       "INSERT INTO trainees(name, created_unix) VALUES('bob', 0);"
                       "INSERT INTO scenarios(name, version) VALUES('suturing', '1');"
                       "INSERT INTO sessions(trainee_id, scenario_id, start_unix, outcome, duration_s, end_unix) "
                       "VALUES(1, 1, 1000, 'completed', 42, 1042);",
                       nullptr, nullptr, nullptr) == SQLITE_OK);
  CHECK(scalar(db, "PRAGMA user_version") == 1);
  CHECK(scalar(db, "SELECT count(*) FROM sqlite_master WHERE name = 'perf_counters'") == 0);
  sqlite3_close(db);

  auto s = Store::open(path);
  REQUIRE(s.ok());
  CHECK(s->schema_version() == kSchemaVersion);
  auto list = s->sessions();
  REQUIRE(list.ok());
  REQUIRE(list->size() == 1);
  CHECK(list->at(0).trainee == "bob");
  CHECK(list->at(0).duration_s == 42);
  CHECK(s->put_counter(list->at(0).id, 1.0, "step_ms", 0.8).ok());  // the v2 table exists now
}

TEST_CASE("disk full (SQLITE_FULL) is reported as such", "[store]") {
  TempDir dir;
  auto s = Store::open(dir.file("full.db"));
  REQUIRE(s.ok());
  auto id = s->begin_session(two_tools());
  REQUIRE(id.ok());
  const auto pages = scalar(s->handle(), "PRAGMA page_count");
  REQUIRE(s->set_max_page_count(pages + 8).ok());
  std::vector<ToolSample> block(1000);
  for (std::size_t i = 0; i < block.size(); ++i) block[i].t = 0.001 * static_cast<double>(i);
  std::optional<trocar::Error> err;
  for (int k = 0; k < 20 && !err; ++k)
    if (auto r = s->append_sample_block(*id, block.data(), block.size()); !r) err = r.error();
  REQUIRE(err);
  CHECK(contains(err->message(), "disk full"));
}

TEST_CASE("a session round-trips: samples, events, steps, metrics, score", "[store]") {
  TempDir dir;
  auto s = Store::open(dir.file("rt.db"));
  REQUIRE(s.ok());
  auto id = s->begin_session(two_tools());
  REQUIRE(id.ok());
  std::vector<ToolSample> a(10), b(10);
  for (int i = 0; i < 10; ++i) {
    a[i].t = 100.0 + 0.001 * i;  // late in a long session: dt is stored relative to the block
    a[i].pos[0] = 0.1f * static_cast<float>(i);
    a[i].quat[2] = 0.5f;
    a[i].vel[1] = -1.5f;
    a[i].force[2] = 2.25f;
    a[i].jaw = 0.3f;
    a[i].buttons = static_cast<std::uint16_t>(i);
    b[i] = a[i];
    b[i].t += 0.0005;
    b[i].instrument = 1;
  }
  REQUIRE(s->begin_transaction().ok());
  REQUIRE(s->append_sample_block(*id, a.data(), a.size()).ok());
  REQUIRE(s->append_sample_block(*id, b.data(), b.size()).ok());
  REQUIRE(s->append_event(*id, {100.002, "grasp", R"({"tissue":"peritoneum"})"}).ok());
  REQUIRE(s->commit().ok());
  REQUIRE(s->put_step_results(*id, {{"dissect", 1.0, 61.5, true, 1}, {"place mesh", 61.5, 90, false, 2}}).ok());
  MetricValue m;
  m.name = "mesh_overlap";
  m.value = 0.03;
  m.unit = "m";
  m.source = "scenario";
  REQUIRE(s->put_metrics(*id, {m}).ok());
  ScoreResult sc;
  sc.score = 77.5;
  sc.passed = true;
  REQUIRE(s->put_score(*id, sc).ok());
  REQUIRE(s->end_session(*id, "completed", 100.01).ok());

  auto info = s->session(*id);
  REQUIRE(info.ok());
  CHECK(info->trainee == "alice");
  CHECK(info->scenario == "peg_transfer");
  CHECK(info->scenario_hash == "abc123");
  CHECK(info->outcome == "completed");
  CHECK(info->end_unix.has_value());
  CHECK(info->instruments == std::vector<std::string>{"left grasper", "right grasper"});
  CHECK(info->engine_version == TROCAR_VERSION);
  REQUIRE(info->score);
  CHECK(*info->score == 77.5);

  auto samples = s->samples(*id);
  REQUIRE(samples.ok());
  REQUIRE(samples->size() == 20);
  for (std::size_t k = 0; k < 20; ++k) {
    const ToolSample& x = (*samples)[k];
    const ToolSample& src = (k % 2 == 0) ? a[k / 2] : b[k / 2];  // interleaved in time order
    CHECK(x.instrument == src.instrument);
    CHECK(x.t == Approx(src.t).margin(1e-7));
    CHECK(x.pos[0] == src.pos[0]);
    CHECK(x.quat[2] == 0.5f);
    CHECK(x.vel[1] == -1.5f);
    CHECK(x.force[2] == 2.25f);
    CHECK(x.jaw == 0.3f);
    CHECK(x.buttons == src.buttons);
  }
  auto ev = s->events(*id);
  REQUIRE(ev.ok());
  REQUIRE(ev->size() == 1);
  CHECK(ev->at(0).payload_json == R"({"tissue":"peritoneum"})");
  auto steps = s->step_results(*id);
  REQUIRE(steps.ok());
  REQUIRE(steps->size() == 2);
  CHECK(steps->at(1).name == "place mesh");
  CHECK_FALSE(steps->at(1).completed);
  CHECK(s->end_session(*id, "finished", 1).ok() == false);  // outcome names are checked
  CHECK(s->integrity_check().value() == "ok");
}

TEST_CASE("readers see committed samples while a session is being written", "[store][recorder]") {
  TempDir dir;
  const std::string path = dir.file("live.db");
  auto rec = Recorder::start(path, two_tools());
  REQUIRE(rec.ok());
  auto& r = **rec;
  auto push = [&](int from, int to) {
    for (int i = from; i < to; ++i) {
      ToolSample s;
      s.t = 0.001 * i;
      s.pos[0] = 0.001f * static_cast<float>(i);
      REQUIRE(r.push_sample(s));
    }
  };
  auto wait_written = [&](std::uint64_t n) {
    // the writer commits every 50 ms; poll (bounded) until it has caught up
    for (int k = 0; k < 2000 && r.stats().samples_written < n; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    REQUIRE(r.stats().samples_written == n);
  };
  push(0, 1000);
  wait_written(1000);
  auto reader = Store::open(path, Store::Mode::ReadOnly);
  REQUIRE(reader.ok());
  auto first = reader->samples(r.session_id());
  REQUIRE(first.ok());
  CHECK(first->size() == 1000);
  CHECK(reader->session(r.session_id())->outcome == "running");
  // a read-write open meanwhile (e.g. a report) must not mistake the live session for a crashed one
  auto rw = Store::open(path);
  REQUIRE(rw.ok());
  CHECK(rw->recovered_sessions() == 0);
  push(1000, 2500);
  wait_written(2500);
  auto second = reader->samples(r.session_id());  // same reader connection, newer snapshot
  REQUIRE(second.ok());
  CHECK(second->size() == 2500);
  REQUIRE(r.finish("completed").ok());
  CHECK(reader->session(r.session_id())->outcome == "completed");
  CHECK(reader->session(r.session_id())->duration_s == Approx(2.499));
}

TEST_CASE("size on disk of one minute of two instruments at 1 kHz", "[store][size]") {
  // what the recorder writes at 1 kHz with 50 ms commits: per commit one 50-sample block per
  // instrument plus a heartbeat. `test_metrics "[size]" -s` prints the measured bytes per minute.
  TempDir dir;
  const std::string path = dir.file("size.db");
  {
    auto s = Store::open(path);
    REQUIRE(s.ok());
    auto id = s->begin_session(two_tools());
    REQUIRE(id.ok());
    std::vector<ToolSample> block(50);
    for (int c = 0; c < 1200; ++c) {
      REQUIRE(s->begin_transaction().ok());
      for (int k = 0; k < 2; ++k) {
        for (int i = 0; i < 50; ++i) {
          ToolSample& x = block[static_cast<std::size_t>(i)];
          x.t = 0.05 * c + 0.001 * i;
          x.instrument = static_cast<std::uint8_t>(k);
          x.pos[0] = static_cast<float>(0.01 * x.t);
          x.force[2] = 0.5f;
        }
        REQUIRE(s->append_sample_block(*id, block.data(), block.size()).ok());
      }
      REQUIRE(s->heartbeat(*id, 0.05 * c).ok());
      REQUIRE(s->commit().ok());
    }
  }  // closing the last connection checkpoints the WAL into the main file
  const double bytes_per_minute = static_cast<double>(std::filesystem::file_size(path));
  const double payload = 2 * 1000 * 60 * 74.0;
  CHECK(bytes_per_minute >= payload);
  CHECK(bytes_per_minute / 1e6 < 1.25 * payload / 1e6);
  CHECK(scalar(Store::open(path)->handle(), "PRAGMA page_size") == 16384);
}
