// The flap-retraction drill end to end: the scripted expert passes and the scripted novice fails,
// for reasons the session result names.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

#include "scenario_test_util.h"
#include "trocar/session/session.h"

using namespace trocar::lua;
using namespace trocar::session;
using test::contains;

namespace {

SessionResult run_trainee(const std::string& who) {
  LoadResult r = load_scenario(TROCAR_SOURCE_DIR "/scenarios/drills/flap_retraction.lua");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const std::string db = std::string(TROCAR_BINARY_DIR) + "/lua_drill_" + who + ".db";
  std::remove(db.c_str());
  SessionOptions o;
  o.device = "scripted:" + who;
  o.trainee = who;
  o.db_path = db;
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  auto res = run_session(*r.scenario, o);
  if (!res.ok()) FAIL(res.error().message());
  std::remove(db.c_str());
  return res.value();
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

}  // namespace

TEST_CASE("drill: the novice fails, and the result names why", "[lua][drill]") {
  const SessionResult res = run_trainee("novice");
  const std::string reasons = joined(res.reasons);
  INFO("outcome " << res.outcome << ", score " << res.score << "\n" << reasons);
  REQUIRE(res.scored);
  CHECK_FALSE(res.passed);
  // the reasons name the novice's faults: the missed grasp, the long path and the torn flap. It
  // over-retracts the flap edge to y = -0.105 m, which stretches the sheet past the 0.4 tear limit.
  // Its press 6 mm into the wall no longer scores as excess force: with the contact a pressure per
  // depth on the real tool surface (issue [scale]) a 2 mm jaw pressed 6 mm into the 10 kPa wall
  // takes about 0.9 N; the 3.99 N it used to score came from sample spheres of 0.4 x the 1 cm
  // lattice spacing, which made the jaws 10 mm thick on the wall
  CHECK(contains(reasons, "missed grasps 1 count"));
  CHECK(contains(reasons, "path length"));
  CHECK(contains(reasons, "critical error in step 'hold': the peritoneum tore"));
  CHECK(contains(reasons, "below the pass mark 70"));
  // (its peak tissue force, about 0.6 N on the engine of issue [scale], is no longer a fault)
  CHECK(res.outcome == "failed");
}

TEST_CASE("drill: the expert completes every step and passes", "[lua][drill]") {
  const SessionResult res = run_trainee("expert");
  const std::string reasons = joined(res.reasons);
  INFO("outcome " << res.outcome << ", score " << res.score << "\n" << reasons);
  REQUIRE(res.steps.size() == 5);
  for (const auto& s : res.steps) CHECK(s.completed);
  // the hold step lasted its 3 s
  CHECK(res.steps[3].t_end - res.steps[3].t_start == Approx(3.0).margin(0.02));
  CHECK(res.outcome == "completed");
  CHECK(res.passed);
  CHECK(res.reasons.empty());
  CHECK(res.score >= 70.0);
  // moderate force: the expert never crossed the 2.5 N threshold
  for (const auto& l : res.score_lines)
    if (l.label == "peak force") CHECK(l.value < 2.5);
}
