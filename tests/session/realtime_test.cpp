// The realtime path of a session: the real 1 kHz HapticLoop thread drives the drill while physics
// steps on the session thread. Coarse sanity only (no timing assertions): the loop ran, ticked
// about 1000 times per simulated second, never sent a force above the device limit, and the
// session and its haptic counters were stored. The synchronous path stores the same counters.
#include <cmath>

#include <catch2/catch.hpp>

#include "drill_test_util.h"
#include "trocar/session/session.h"
#include "trocar/metrics/store.h"

using namespace trocar;

namespace {

session::SessionResult run_short(bool realtime, const std::string& db, double seconds) {
  lua::LoadResult r = drill_test::load_drill();
  r.scenario->info.duration = seconds;  // a short run: the session ends at "time is up"
  session::SessionOptions o;
  o.device = "scripted:expert";
  o.trainee = "drill-test";
  o.db_path = db;
  o.realtime = realtime;
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  auto res = run_session(*r.scenario, o);
  if (!res.ok()) FAIL(res.error().message());
  return res.value();
}

}  // namespace

TEST_CASE("drill realtime: the haptic thread runs at about 1 kHz and the session is stored", "[drill][realtime]") {
  drill_test::TempDb db("realtime");
  const double seconds = 1.5;
  const session::SessionResult res = run_short(true, db.path, seconds);
  const session::HapticStats& h = res.haptics;
  INFO("ticks " << h.ticks << ", loop time " << h.loop_time << " s, sim " << res.sim_time << " s, wall "
                << res.wall_time << " s, p50 " << h.period_p50 << " s, missed " << h.missed_fraction
                << ", loop: " << h.message);
  CHECK(h.threaded);
  CHECK(res.outcome != "aborted");
  CHECK(res.sim_time == Approx(seconds).margin(0.01));
  // about 1000 ticks per simulated second; wide (0.5x-2x) because the machine is shared
  CHECK(h.ticks >= static_cast<std::uint64_t>(0.5 * 1000.0 * res.sim_time));
  CHECK(h.ticks <= static_cast<std::uint64_t>(2.0 * 1000.0 * res.sim_time));
  // the median period is the 1 ms deadline (coarse: 0.5-2 ms)
  CHECK(h.period_p50 > 0.5e-3);
  CHECK(h.period_p50 < 2e-3);
  CHECK(h.models_seen > 0);  // the loop used models physics published
  CHECK(h.max_force_sent <= h.device_max_force + 1e-9);
  CHECK(h.device_max_force > 0.0);

  REQUIRE(res.session_id > 0);
  auto store = metrics::Store::open(db.path, metrics::Store::Mode::ReadOnly);
  REQUIRE(store.ok());
  auto info = store->session(res.session_id);
  REQUIRE(info.ok());
  CHECK(info->outcome == res.outcome);
  CHECK(info->device == "scripted:expert");
  auto samples = store->samples(res.session_id);
  REQUIRE(samples.ok());
  CHECK(samples->size() == res.physics_steps);
  CHECK(drill_test::counter(db.path, res.session_id, "haptic_threaded") == 1.0);
  CHECK(drill_test::counter(db.path, res.session_id, "haptic_ticks") == static_cast<double>(h.ticks));
  CHECK(drill_test::counter(db.path, res.session_id, "haptic_period_p99_s") == Approx(h.period_p99));
  CHECK(drill_test::counter(db.path, res.session_id, "physics_step_median_s") == Approx(res.step_time_median));
}

TEST_CASE("drill synchronous: one haptic tick per physics step on the simulated clock, stored", "[drill]") {
  drill_test::TempDb db("sync");
  const session::SessionResult res = run_short(false, db.path, 0.5);
  const session::HapticStats& h = res.haptics;
  CHECK_FALSE(h.threaded);
  CHECK(h.ticks == res.physics_steps);
  CHECK(res.physics_steps == 500);
  // simulated clock: every period is the physics dt (1 ms), nothing is missed
  CHECK(h.period_p50 == Approx(1e-3).epsilon(1e-6));
  CHECK(h.period_max == Approx(1e-3).epsilon(1e-6));
  CHECK(h.missed_fraction == 0.0);
  CHECK(h.max_force_sent <= h.device_max_force + 1e-9);
  REQUIRE(res.session_id > 0);
  CHECK(drill_test::counter(db.path, res.session_id, "haptic_threaded") == 0.0);
  CHECK(drill_test::counter(db.path, res.session_id, "haptic_ticks") == static_cast<double>(h.ticks));
  CHECK(drill_test::counter(db.path, res.session_id, "physics_steps") == 500.0);
}
