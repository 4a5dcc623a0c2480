// Recorder: everything pushed is stored, the rate option, disk full mid-session, and a writer
// process killed with SIGKILL (a real child process) loses at most the last 250 ms.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "backend_target.h"
#include "temp_dir.h"
#include "trocar/metrics/recorder.h"

using namespace trocar::metrics;
using trocar::metrics::test::BackendTarget;
using trocar::metrics::test::TempDir;

namespace {
SessionDef def2(double rate = 1000.0) {
  SessionDef d;
  d.trainee = "carol";
  d.scenario = "recorder_test";
  d.instruments = {"left", "right"};
  d.sample_rate_hz = rate;
  return d;
}
}  // namespace

TEST_CASE("the recorder stores every pushed sample and event", "[recorder]") {
  TempDir dir;
  const std::string path = dir.file("r.db");
  std::int64_t id = 0;
  {
    auto rec = Recorder::start(path, def2());
    REQUIRE(rec.ok());
    Recorder& r = **rec;
    id = r.session_id();
    for (int i = 0; i < 3000; ++i)
      for (int k = 0; k < 2; ++k) {
        ToolSample s;
        s.t = 0.001 * i;
        s.instrument = static_cast<std::uint8_t>(k);
        s.pos[2] = static_cast<float>(i);
        CHECK(r.push_sample(s));
      }
    CHECK(r.push_event(make_event(1.5, "tear", R"({"strain":0.42})")));
    CHECK(r.push_event(make_event(2.0, "a_type_name_much_longer_than_thirty_one_chars")));
    r.add_step_result({"expose", 0.1, 2.9, true, 1});
    r.add_scenario_metric("staples", 12, "count");
    REQUIRE(r.finish("completed").ok());
    const auto st = r.stats();
    CHECK(st.samples_pushed == 6000);
    CHECK(st.samples_written == 6000);
    CHECK(st.samples_dropped == 0);
    CHECK(st.events_written == 2);
    CHECK(st.commits >= 1);
  }
  auto s = Store::open(path);
  REQUIRE(s.ok());
  auto samples = s->samples(id);
  REQUIRE(samples.ok());
  REQUIRE(samples->size() == 6000);
  CHECK(samples->back().pos[2] == 2999.0f);
  auto info = s->session(id);
  CHECK(info->outcome == "completed");
  CHECK(info->duration_s == Approx(2.999));
  auto ev = s->events(id);
  REQUIRE(ev->size() == 2);
  CHECK(ev->at(0).payload_json == R"({"strain":0.42})");
  CHECK(ev->at(1).type.size() == 31);  // truncated to the fixed record, not lost
  auto m = s->metrics(id);
  REQUIRE(m->size() == 1);
  CHECK(m->at(0).source == "scenario");
  CHECK(s->step_results(id)->size() == 1);
}

TEST_CASE("the rate option keeps at most one sample per 1/rate", "[recorder]") {
  TempDir dir;
  auto rec = Recorder::start(dir.file("rate.db"), def2(250.0));
  REQUIRE(rec.ok());
  Recorder& r = **rec;
  for (int i = 0; i < 1000; ++i) {
    ToolSample s;
    s.t = 0.001 * i;
    r.push_sample(s);
  }
  REQUIRE(r.finish("completed").ok());
  CHECK(r.stats().samples_written == 250);
  CHECK(r.stats().samples_decimated == 750);
}

TEST_CASE("disk full mid-session is reported, and the database stays usable", "[recorder]") {
  TempDir dir;
  const std::string path = dir.file("full.db");
  RecorderSettings rs;
  rs.max_page_count = 60;  // about 240 kB
  auto rec = Recorder::start(path, def2(), rs);
  REQUIRE(rec.ok());
  Recorder& r = **rec;
  for (int i = 0; i < 20000; ++i) {
    ToolSample s;
    s.t = 0.001 * i;
    r.push_sample(s);  // the queue may fill up while the writer is failing: that is counted, not fatal
  }
  auto done = r.finish("completed");
  REQUIRE_FALSE(done.ok());
  CHECK(done.error().message().find("disk full") != std::string::npos);
  CHECK(r.stats().failed_commits >= 1);
  CHECK(r.error().has_value());
  auto s = Store::open(path);
  REQUIRE(s.ok());
  CHECK(s->integrity_check().value() == "ok");
}

TEST_CASE("a recorder destroyed without finish() ends its session as aborted", "[recorder]") {
  TempDir dir;
  const std::string path = dir.file("d.db");
  std::int64_t id = 0;
  {
    auto rec = Recorder::start(path, def2());
    REQUIRE(rec.ok());
    id = (*rec)->session_id();
  }
  auto s = Store::open(path);
  REQUIRE(s.ok());
  CHECK(s->session(id)->outcome == "aborted");
  CHECK(s->session(id)->abort_reason.find("finish") != std::string::npos);
}

TEST_CASE("SIGKILL mid-session: the file opens cleanly, at most 250 ms are lost, the session is aborted",
          "[recorder][crash]") {
  // both backends: a SQLite file, and a PostgreSQL server whose writer connection dies with it
  auto backend = BackendTarget::make(GENERATE(as<std::string>{}, "sqlite", "postgresql"));
  if (backend.skipped()) {
    WARN("PostgreSQL: skipped: " << backend.skip);
    return;
  }
  INFO("backend " << backend.backend);
  const std::string path = backend.target;
  int out[2];
  REQUIRE(::pipe(out) == 0);
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::close(out[1]);
    ::execl(TROCAR_METRICS_KILL_HELPER, TROCAR_METRICS_KILL_HELPER, path.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  FILE* in = ::fdopen(out[0], "r");
  REQUIRE(in);
  // read the child's progress until it has pushed 0.8 s of samples, then kill it at once
  double last_pushed = -1.0;
  char line[128];
  while (std::fgets(line, sizeof line, in)) {
    double t = 0;
    if (std::sscanf(line, "t %lf", &t) == 1) last_pushed = t;
    if (last_pushed >= 0.8) break;
  }
  REQUIRE(last_pushed >= 0.8);
  REQUIRE(::kill(pid, SIGKILL) == 0);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  std::fclose(in);
  REQUIRE(WIFSIGNALED(status));
  CHECK(WTERMSIG(status) == SIGKILL);

  auto s = Store::open(path);
  REQUIRE(s.ok());
  // the server notices the closed connection and drops the writer's lock within moments (bounded
  // wait, 10 s); a SQLite file is recovered by the first open
  for (int i = 0; i < 200 && backend.backend == "postgresql" && s->recovered_sessions() == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    s = Store::open(path);
    REQUIRE(s.ok());
  }
  CHECK(s->integrity_check().value() == "ok");
  CHECK(s->recovered_sessions() == 1);
  auto sessions = s->sessions();
  REQUIRE(sessions->size() == 1);
  const SessionInfo& info = sessions->at(0);
  CHECK(info.outcome == "aborted");
  CHECK(info.abort_reason.find("ended without closing") != std::string::npos);
  auto samples = s->samples(info.id);
  REQUIRE(samples.ok());
  for (int k = 0; k < 2; ++k) {
    double last = -1.0;
    std::size_t n = 0;
    for (const auto& x : *samples)
      if (x.instrument == k) {
        last = x.t;
        ++n;
      }
    INFO("instrument " << k << ": last stored t = " << last << " s, last pushed before the kill = " << last_pushed << " s");
    CHECK(last >= last_pushed - 0.25);
    // what is stored has no holes: one sample per millisecond from t = 0
    CHECK(n == static_cast<std::size_t>(std::lround(last * 1000.0)) + 1);
  }
  CHECK(info.duration_s >= last_pushed - 0.25);
  CHECK(s->events(info.id)->size() >= 5);  // ticks at 0, 0.1, ... 0.5 s at least
  // a second open finds nothing left to recover
  auto again = Store::open(path);
  REQUIRE(again.ok());
  CHECK(again->recovered_sessions() == 0);
}
