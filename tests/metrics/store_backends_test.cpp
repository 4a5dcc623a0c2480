// The store's interface, the same cases on both backends (GENERATE: a SQLite file and a database
// on the real PostgreSQL test server): schema, round trip of every kind of record, refusals,
// import (trocar sync) idempotence, and 16 concurrent 1 kHz recorders with a reader checking
// snapshot consistency while they write. SQLite-only behaviour (file refusals, WAL, page size,
// disk full) stays in store_test.cpp; server-only behaviour in postgres_test.cpp.
#include <sqlite3.h>
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "backend_target.h"
#include "session_fixture.h"
#include "trocar/metrics/recorder.h"
#include "trocar/metrics/store.h"
#include "trocar/metrics/sync.h"

using namespace trocar::metrics;
using trocar::metrics::test::BackendTarget;

#define TROCAR_BACKEND(t)                                                            \
  auto t = BackendTarget::make(GENERATE(as<std::string>{}, "sqlite", "postgresql")); \
  if (t.skipped()) {                                                                 \
    WARN("PostgreSQL: skipped: " << t.skip);                                         \
    return;                                                                          \
  }                                                                                  \
  INFO("backend " << t.backend)

namespace {

SessionDef def_for(const std::string& trainee, const std::string& scenario = "knot") {
  SessionDef d;
  d.trainee = trainee;
  d.scenario = scenario;
  d.scenario_version = "1.2";
  d.scenario_hash = "abc123";
  d.device = "synthetic";
  d.instruments = {"left grasper", "right needle driver"};
  d.station = "station-7";
  return d;
}

ToolSample sample(double t, int instrument) {
  ToolSample s;
  s.t = t;
  s.instrument = static_cast<std::uint8_t>(instrument);
  s.pos[0] = static_cast<float>(0.1 + t);
  s.pos[1] = -0.0375f;
  s.pos[2] = 1e-7f;
  s.quat[0] = 0.70710678f;
  s.quat[3] = 0.70710678f;
  s.vel[1] = 0.25f;
  s.force[2] = 2.25f;
  s.device_force[0] = -1.5f;
  s.jaw = 0.4f;
  s.buttons = 5;
  return s;
}

bool same(const ToolSample& a, const ToolSample& b) {
  // the time is stored as float32 offset from the block's first sample (sample_codec.h)
  return std::abs(a.t - b.t) < 1e-6 && a.instrument == b.instrument &&
         std::memcmp(a.pos, b.pos, sizeof a.pos) == 0 &&
         std::memcmp(a.quat, b.quat, sizeof a.quat) == 0 &&
         std::memcmp(a.vel, b.vel, sizeof a.vel) == 0 &&
         std::memcmp(a.force, b.force, sizeof a.force) == 0 &&
         std::memcmp(a.device_force, b.device_force, sizeof a.device_force) == 0 &&
         a.jaw == b.jaw && a.buttons == b.buttons;
}

}  // namespace

TEST_CASE("store backends: a new database is created at the current schema version, and reopens",
          "[store][backends]") {
  TROCAR_BACKEND(t);
  {
    auto s = Store::open(t.target);
    REQUIRE(s.ok());
    CHECK(std::string(s->backend()) == t.backend);
    CHECK(s->schema_version() == kSchemaVersion);
    CHECK(s->recovered_sessions() == 0);
    CHECK(s->sessions()->empty());
  }
  auto again = Store::open(t.target);
  REQUIRE(again.ok());
  CHECK(again->schema_version() == kSchemaVersion);
  auto ro = Store::open(t.target, Store::Mode::ReadOnly);
  REQUIRE(ro.ok());
  CHECK_FALSE(ro->begin_session(def_for("x")).ok());
}

TEST_CASE("store backends: every kind of record comes back exactly as written",
          "[store][backends]") {
  TROCAR_BACKEND(t);
  auto s = Store::open(t.target);
  REQUIRE(s.ok());
  const double before =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  auto id = s->begin_session(def_for("alice"));
  REQUIRE(id.ok());
  auto other = s->begin_session(def_for("bob", "suture"));
  REQUIRE(other.ok());

  std::vector<ToolSample> written;
  REQUIRE(s->begin_transaction().ok());
  for (int k = 0; k < 2; ++k) {
    std::vector<ToolSample> block;
    for (int i = 0; i < 10; ++i) block.push_back(sample(0.001 * i + 1.0 / 3.0, k));
    REQUIRE(s->append_sample_block(*id, block.data(), block.size()).ok());
    written.insert(written.end(), block.begin(), block.end());
  }
  REQUIRE(s->append_event(*id,
                          {0.004, "grasp", R"({"tissue":"peritoneum","note":"it's \"quoted\" ✓"})"})
              .ok());
  REQUIRE(s->append_event(*id, {0.002, "tear", ""}).ok());
  REQUIRE(s->heartbeat(*id, 0.009 + 1.0 / 3.0).ok());
  REQUIRE(s->commit().ok());
  REQUIRE(s->put_step_results(*id, {{"expose", 0.0, 0.1, true, 1}, {"dissect", 0.1, 0.3, false, 2}})
              .ok());
  MetricValue a{"path_length", 0, 0.125, "m", "builtin"},
      b{"force_peak", -1, std::nan(""), "N", "builtin"};
  MetricValue c{"mesh_overlap", -1, 0.031, "m", "scenario"};
  REQUIRE(s->put_metrics(*id, {a, b, c}).ok());
  a.value = 0.5;  // replacing a value moves it last, on both backends (SQLite's INSERT OR REPLACE)
  REQUIRE(s->put_metrics(*id, {a}).ok());
  ScoreResult sc;
  sc.score = 72.5;
  sc.passed = true;
  sc.fls_raw = 123.0;
  REQUIRE(s->put_score(*id, sc).ok());
  REQUIRE(s->put_counter(*id, 0.1, "step_ms", 0.75).ok());
  REQUIRE(s->put_counter(*id, 0.2, "step_ms", 0.5).ok());
  REQUIRE(s->end_session(*id, "completed", 0.3).ok());
  CHECK_FALSE(s->end_session(*id, "exploded", 0.3).ok());
  CHECK_FALSE(s->end_session(987654, "completed", 0.3).ok());

  auto info = s->session(*id);
  REQUIRE(info.ok());
  CHECK(info->trainee == "alice");
  CHECK(info->scenario == "knot");
  CHECK(info->scenario_version == "1.2");
  CHECK(info->scenario_hash == "abc123");
  CHECK(info->device == "synthetic");
  CHECK(info->outcome == "completed");
  CHECK(info->duration_s == 0.3);
  CHECK(info->start_unix >= before - 1.0);
  REQUIRE(info->end_unix.has_value());
  CHECK(info->instruments == std::vector<std::string>{"left grasper", "right needle driver"});
  CHECK(info->station == "station-7");
  CHECK(info->uuid.size() == 36);
  CHECK(info->uuid[14] == '4');
  CHECK(info->score == 72.5);
  CHECK(info->passed == true);
  CHECK(s->session(*other)->uuid != info->uuid);
  CHECK_FALSE(s->session(424242).ok());

  auto got = s->samples(*id);
  REQUIRE(got.ok());
  REQUIRE(got->size() == written.size());
  for (const auto& w : written) {
    bool found = false;
    for (const auto& g : *got) found = found || same(g, w);
    CHECK(found);
  }
  for (std::size_t i = 1; i < got->size(); ++i) CHECK((*got)[i - 1].t <= (*got)[i].t);

  auto ev = s->events(*id);
  REQUIRE(ev->size() == 2);
  CHECK(ev->at(0).type == "tear");
  CHECK(ev->at(0).payload_json == "{}");
  CHECK(ev->at(1).payload_json == R"({"tissue":"peritoneum","note":"it's \"quoted\" ✓"})");
  auto steps = s->step_results(*id);
  REQUIRE(steps->size() == 2);
  CHECK(steps->at(1).name == "dissect");
  CHECK_FALSE(steps->at(1).completed);
  auto m = s->metrics(*id);
  REQUIRE(m->size() == 3);
  CHECK(m->at(0).name == "force_peak");
  CHECK(std::isnan(m->at(0).value));
  CHECK(m->at(1).name == "path_length");
  CHECK(m->at(1).value == 0.5);
  CHECK(m->at(2).source == "scenario");
  auto stored = s->score(*id);
  REQUIRE(stored.ok());
  REQUIRE(stored->has_value());
  CHECK((*stored)->fls_raw == 123.0);
  CHECK_FALSE((*stored)->fls_normalized.has_value());
  auto counters = s->counters(*id);
  REQUIRE(counters->size() == 2);
  CHECK(counters->at(1).value == 0.5);

  CHECK(s->sessions()->size() == 2);
  SessionFilter f;
  f.trainee = "bob";
  REQUIRE(s->sessions(f)->size() == 1);
  CHECK(s->sessions(f)->at(0).id == *other);
  f.trainee.reset();
  f.scenario = "knot";
  CHECK(s->sessions(f)->size() == 1);
  f.scenario = "'; DROP TABLE sessions; --";
  CHECK(s->sessions(f)->empty());
  CHECK(s->sessions()->size() == 2);

  auto data = s->session_data(*id);
  REQUIRE(data.ok());
  CHECK(data->samples.size() == written.size());
  CHECK(data->instrument_count == 2);
  CHECK(s->integrity_check().value() == "ok");
  CHECK(s->find_session("station-7", info->uuid).value() == *id);
  CHECK_FALSE(s->find_session("station-8", info->uuid).value().has_value());
}

TEST_CASE("store backends: a database of a newer schema version is refused", "[store][backends]") {
  TROCAR_BACKEND(t);
  {
    auto s = Store::open(t.target);
    REQUIRE(s.ok());
    REQUIRE(s->begin_session(def_for("alice")).ok());
    if (t.backend == "sqlite") {
      REQUIRE(sqlite3_exec(s->handle(), "PRAGMA user_version = 99", nullptr, nullptr, nullptr) ==
              SQLITE_OK);
    }
  }
#if TROCAR_TEST_POSTGRESQL
  if (t.backend == "postgresql")
    REQUIRE(
        trocar::metrics::test::pg_exec(t.target, "UPDATE trocar_schema SET version = 99").empty());
#endif
  for (auto mode : {Store::Mode::ReadWrite, Store::Mode::ReadOnly}) {
    auto s = Store::open(t.target, mode);
    REQUIRE_FALSE(s.ok());
    CHECK(s.error().message().find("newer than this trocar supports") != std::string::npos);
  }
}

TEST_CASE("store backends: sync copies finished sessions once, whole and unchanged",
          "[store][backends][sync]") {
  TROCAR_BACKEND(t);
  trocar::metrics::test::TempDir dir;
  const std::string station_db = dir.file("station.db");
  auto first = trocar::metrics::test::record_fixture_session(station_db, "alice", 1.0);
  auto second = trocar::metrics::test::record_fixture_session(station_db, "bob", 2.5);
  REQUIRE(first.id != 0);
  REQUIRE(second.id != 0);
  auto from = Store::open(station_db);
  REQUIRE(from.ok());
  // a session still being recorded on the station is not copied
  auto running = from->begin_session(def_for("carol"));
  REQUIRE(running.ok());

  auto to = Store::open(t.target);
  REQUIRE(to.ok());
  auto rep = sync_sessions(*from, *to);
  REQUIRE(rep.ok());
  CHECK(rep->copied == 2);
  CHECK(rep->already_there == 0);
  CHECK(rep->still_running == 1);
  CHECK(rep->samples_copied ==
        static_cast<std::int64_t>(first.samples.size() + second.samples.size()));

  auto again = sync_sessions(*from, *to);
  REQUIRE(again.ok());
  CHECK(again->copied == 0);
  CHECK(again->already_there == 2);
  REQUIRE(to->sessions()->size() == 2);

  for (const auto& src : {first, second}) {
    const SessionInfo a = from->session(src.id).value();
    auto where = to->find_session(a.station, a.uuid);
    REQUIRE(where.ok());
    REQUIRE(where->has_value());
    const SessionInfo b = to->session(**where).value();
    CHECK(b.trainee == a.trainee);
    CHECK(b.outcome == a.outcome);
    CHECK(b.start_unix == a.start_unix);
    CHECK(b.end_unix == a.end_unix);
    CHECK(b.duration_s == a.duration_s);
    CHECK(b.score == a.score);
    CHECK(b.instruments == a.instruments);
    CHECK(b.scoring_rules_json == a.scoring_rules_json);
    auto ra = from->export_session(a.id).value();
    auto rb = to->export_session(b.id).value();
    REQUIRE(ra.blocks.size() == rb.blocks.size());
    for (std::size_t i = 0; i < ra.blocks.size(); ++i)
      CHECK(ra.blocks[i].data == rb.blocks[i].data);
    CHECK(rb.events.size() == ra.events.size());
    CHECK(rb.steps.size() == ra.steps.size());
    CHECK(rb.metrics.size() == ra.metrics.size());
    for (std::size_t i = 0; i < ra.metrics.size() && i < rb.metrics.size(); ++i) {
      CHECK(rb.metrics[i].name == ra.metrics[i].name);
      CHECK((rb.metrics[i].value == ra.metrics[i].value ||
             (std::isnan(ra.metrics[i].value) && std::isnan(rb.metrics[i].value))));
    }
    REQUIRE(rb.score.has_value());
    CHECK(rb.score->details_json == ra.score->details_json);
    auto samples = to->samples(b.id).value();
    REQUIRE(samples.size() == src.samples.size());
  }
  // the station's session finishes later: the next sync takes it, and only it
  REQUIRE(from->end_session(*running, "failed", 1.0).ok());
  auto third = sync_sessions(*from, *to);
  REQUIRE(third.ok());
  CHECK(third->copied == 1);
  CHECK(third->already_there == 2);
  CHECK(to->sessions()->size() == 3);
}

// (no ';' in a test name: CTest would cut the name there and run no case)
TEST_CASE("store backends: 16 concurrent 1 kHz recorders lose nothing, and a reader sees whole batches",
          "[store][backends][load]") {
  TROCAR_BACKEND(t);
  REQUIRE(Store::open(t.target).ok());  // create the schema once, before the writers race
  constexpr int kWriters = 16;
  constexpr int kSamples = 1500;  // per instrument: 1.5 s of 1 kHz, paced by the wall clock
  std::vector<std::unique_ptr<Recorder>> recs;
  for (int w = 0; w < kWriters; ++w) {
    auto r = Recorder::start(t.target, def_for("trainee" + std::to_string(w)));
    REQUIRE(r.ok());
    recs.push_back(std::move(*r));
  }
  std::atomic<bool> done{false};
  std::atomic<int> snapshots{0}, inconsistent{0};
  std::string reader_error;
  // a report while they write: within one snapshot the heartbeat (committed with each batch)
  // always equals the newest stored sample, and every stored instrument stream is gap-free
  std::thread reader([&] {
    auto s = Store::open(t.target, Store::Mode::ReadOnly);
    if (!s) {
      reader_error = s.error().message();
      return;
    }
    while (!done.load()) {
      for (int w = 0; w < kWriters && !done.load(); w += 5) {
        auto d = s->session_data(recs[static_cast<std::size_t>(w)]->session_id());
        if (!d) {
          reader_error = d.error().message();
          return;
        }
        double last[2] = {-1.0, -1.0};
        std::size_t n[2] = {0, 0};
        for (const auto& x : d->samples) {
          last[x.instrument & 1] = std::max(last[x.instrument & 1], x.t);
          ++n[x.instrument & 1];
        }
        bool ok = true;
        for (int k = 0; k < 2; ++k)
          ok = ok &&
               (n[k] == 0 || n[k] == static_cast<std::size_t>(std::lround(last[k] * 1000)) + 1);
        // (stored times are float32 offsets within a block: equal to 1 us)
        if (!ok || (n[0] + n[1] > 0 && std::abs(d->duration_s - std::max(last[0], last[1])) > 1e-6))
          ++inconsistent;
        ++snapshots;
      }
    }
  });
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&, w] {
      Recorder& r = *recs[static_cast<std::size_t>(w)];
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < kSamples; ++i) {
        std::this_thread::sleep_until(start + std::chrono::microseconds(1000 * i));
        for (int k = 0; k < 2; ++k) r.push_sample(sample(0.001 * i, k));
      }
    });
  }
  for (auto& th : writers) th.join();
  for (auto& r : recs) REQUIRE(r->finish("completed").ok());
  done = true;
  reader.join();
  INFO(reader_error);
  CHECK(reader_error.empty());
  CHECK(snapshots.load() > 0);
  CHECK(inconsistent.load() == 0);

  auto s = Store::open(t.target);
  REQUIRE(s.ok());
  for (auto& r : recs) {
    const RecorderStats st = r->stats();
    CHECK(st.samples_dropped == 0);
    CHECK(st.failed_commits == 0);
    CHECK(st.samples_written == 2u * kSamples);
    auto got = s->samples(r->session_id());
    REQUIRE(got.ok());
    CHECK(got->size() == 2u * kSamples);
    CHECK(s->session(r->session_id())->outcome == "completed");
  }
}
