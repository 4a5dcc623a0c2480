// Replay: the expert drill is recorded into a temporary database, replayed through the physics
// with the replay device (haptics::SampleDevice fed from metrics::ReplayTrack) and its metrics are
// recomputed. Tolerance: relative 1e-3 with an absolute floor of 1e-6 (the stored tool positions
// are float32, about 4 nm here, so the replayed inputs differ from the original by that much).
//
// The whole session is compared, release included. Until the contact stiffness of light explicit
// nodes was held to their collision sub-step (contact.cpp), a contact spring on one 12.5 mg sheet
// node under the closed jaws grew into a tear at 7.434 s of the replay from that 4 nm change alone,
// so this test stopped at 7 s; path_jitter_test.cpp covers that sensitivity directly.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <catch2/catch.hpp>

#include "drill_test_util.h"
#include "trocar/session/replay.h"
#include "trocar/session/session.h"
#include "trocar/metrics/store.h"

using namespace trocar;

TEST_CASE("drill replay: the replayed expert session reproduces the stored metrics", "[drill][replay]") {
  drill_test::TempDb db("replay");
  session::SessionResult original;
  {
    lua::LoadResult r = drill_test::load_drill();
    session::SessionOptions o;
    o.device = "scripted:expert";
    o.trainee = "expert";
    o.db_path = db.path;
    o.progress_interval = 0;
    o.print = [](const std::string&) {};
    auto res = run_session(*r.scenario, o);
    if (!res.ok()) FAIL(res.error().message());
    original = res.value();
  }
  REQUIRE(original.session_id > 0);
  REQUIRE(original.outcome == "completed");
  REQUIRE(original.steps.size() == 5);
  for (const auto& s : original.steps) REQUIRE(s.completed);  // reach, grasp, retract, hold, release

  lua::LoadResult r = drill_test::load_drill();
  session::ReplayOptions ro;
  ro.db_path = db.path;
  ro.session_id = original.session_id;
  ro.rel_tolerance = 1e-3;
  ro.abs_tolerance = 1e-6;
  auto rep = session::replay_session(*r.scenario, ro);
  if (!rep.ok()) FAIL(rep.error().message());
  const session::ReplayResult& x = rep.value();
  std::string table;
  for (const auto& m : x.metrics)
    table += m.name + "[" + std::to_string(m.instrument) + "] stored " + std::to_string(m.stored) + " replayed " +
             std::to_string(m.replayed) + (m.match ? "" : "  MISMATCH") + "\n";
  INFO(table);
  CHECK(x.samples == original.physics_steps);
  CHECK(x.run.physics_steps == original.physics_steps);
  CHECK(x.run.sim_time == original.sim_time);
  CHECK(x.run.outcome == original.outcome);
  CHECK(x.compared >= 10);  // the built-in metrics and the scenario's own
  CHECK(x.mismatched == 0);
  for (const auto& m : x.metrics) CHECK(m.found);
  REQUIRE(x.stored_scored);
  CHECK(x.stored_score == Approx(original.score).margin(1e-9));
  CHECK(x.run.score == Approx(x.stored_score).margin(0.1));
  CHECK(x.run.passed == original.passed);  // (the stored score row's pass flag ignores the outcome)
  // the replay read the database only: it still holds one session
  auto store = metrics::Store::open(db.path, metrics::Store::Mode::ReadOnly);
  REQUIRE(store.ok());
  auto all = store->sessions();
  REQUIRE(all.ok());
  CHECK(all->size() == 1);
}

TEST_CASE("drill replay: a session that does not exist is a clear error", "[drill][replay]") {
  drill_test::TempDb db("replay_missing");
  {
    auto s = metrics::Store::open(db.path);  // an empty, valid database
    REQUIRE(s.ok());
  }
  lua::LoadResult r = drill_test::load_drill();
  session::ReplayOptions ro;
  ro.db_path = db.path;
  ro.session_id = 42;
  auto rep = session::replay_session(*r.scenario, ro);
  REQUIRE_FALSE(rep.ok());
  CHECK_FALSE(rep.error().message().empty());
}

TEST_CASE("drill replay: trocar replay --scenario runs the replay device from the command line", "[drill][replay][cli]") {
  drill_test::TempDb db("replay_cli");
  std::int64_t id = 0;
  {
    lua::LoadResult r = drill_test::load_drill();
    r.scenario->info.duration = 4.0;  // reach, grasp and part of the retraction
    session::SessionOptions o;
    o.device = "scripted:expert";
    o.db_path = db.path;
    o.progress_interval = 0;
    o.print = [](const std::string&) {};
    auto res = run_session(*r.scenario, o);
    if (!res.ok()) FAIL(res.error().message());
    id = res->session_id;
  }
  REQUIRE(id > 0);
  const std::string cmd = std::string(TROCAR_EXE) + " replay " + std::to_string(id) + " --db " + db.path +
                          " --scenario " + drill_test::kDrill + " --data " + TROCAR_SOURCE_DIR + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  INFO(cmd << "\n" << out);
  CHECK(status == 0);
  CHECK(out.find("with the replay device") != std::string::npos);
  CHECK(out.find(" 0 mismatched") != std::string::npos);
  CHECK(out.find("MISMATCH") == std::string::npos);

  // a session of this database that does not exist: exit 1 and a message
  const std::string bad = std::string(TROCAR_EXE) + " replay 99 --db " + db.path + " --scenario " + drill_test::kDrill +
                          " > /dev/null 2>&1";
  CHECK(std::system(bad.c_str()) != 0);
}
