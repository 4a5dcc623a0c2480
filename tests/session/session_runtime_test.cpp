// Running procedures: the tutorial's final scenario (taken from docs/authoring.md) runs to the end;
// run-time script errors and runaway callbacks end the session cleanly with file:line and the step.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "scenario_test_util.h"
#include "trocar/session/session.h"

using namespace trocar::lua;
using namespace trocar::session;
using test::contains;

namespace {

std::string tutorial_from_doc() {
  std::ifstream in(TROCAR_SOURCE_DIR "/docs/authoring.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto marker = doc.find("<!-- tutorial-final -->");
  REQUIRE(marker != std::string::npos);
  const auto open = doc.find("```lua\n", marker);
  const auto close = doc.find("\n```", open + 7);
  REQUIRE(open != std::string::npos);
  REQUIRE(close != std::string::npos);
  return doc.substr(open + 7, close - open - 7 + 1);
}

SessionOptions quiet(const std::string& db) {
  SessionOptions o;
  o.db_path = db;
  o.progress_interval = 0;
  o.print = [](const std::string&) {};
  return o;
}

// the tutorial scene with a custom step appended in place of its procedure
std::string tutorial_scene_with(const std::string& steps) {
  std::string t = tutorial_from_doc();
  const auto cut = t.find("local function edge_height()");
  REQUIRE(cut != std::string::npos);
  const auto traj = t.find("trajectory \"demo\"");
  REQUIRE(traj != std::string::npos);
  return t.substr(0, cut) + steps + "\n" + t.substr(traj);
}

}  // namespace

TEST_CASE("runtime: the tutorial's final scenario runs, stores and scores a session", "[lua][runtime]") {
  const std::string code = tutorial_from_doc();
  // the page and the shipped file are the same scenario
  std::ifstream f(TROCAR_SOURCE_DIR "/scenarios/tutorial/lift_sheet.lua");
  std::stringstream fs;
  fs << f.rdbuf();
  CHECK(fs.str() == code);

  LoadResult r = test::load(code, "tutorial.lua");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const std::string db = std::string(TROCAR_BINARY_DIR) + "/lua_runtime_test.db";
  std::remove(db.c_str());
  auto res = run_session(*r.scenario, quiet(db));
  if (!res.ok()) FAIL(res.error().message());
  INFO("outcome " << res->outcome << " score " << res->score);
  for (const auto& reason : res->reasons) INFO(reason);
  CHECK(res->outcome == "completed");
  REQUIRE(res->steps.size() == 4);
  for (const auto& s : res->steps) CHECK(s.completed);
  // the lift step held its condition for at least its 1 s hold
  CHECK(res->steps[2].t_end - res->steps[2].t_start >= 1.0);
  CHECK(res->session_id > 0);
  CHECK(res->scored);
  CHECK(res->passed);
  REQUIRE(res->score_lines.size() == 3);
  // the scenario metric counted exactly one grasp
  CHECK(res->score_lines[2].value == 1.0);
  std::remove(db.c_str());
}

TEST_CASE("runtime: a script error ends the session with file:line, the step and the time", "[lua][runtime]") {
  const std::string code = tutorial_scene_with(
      "step \"first\" {\n"
      "  instruction = \"x\",\n"
      "  done = function() return sim.time() > 0.05 end,\n"
      "}\n"
      "step \"broken\" {\n"
      "  instruction = \"y\",\n"
      "  done = function()\n"
      "    local t = nil\n"
      "    return t.field\n"   // scenario line: counted below
      "  end,\n"
      "}\n");
  int line = 1;
  for (std::size_t i = 0; i < code.find("return t.field"); ++i) line += code[i] == '\n';
  LoadResult r = test::load(code, "broken.lua");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  auto res = run_session(*r.scenario, quiet("none"));
  REQUIRE(res.ok());
  CHECK(res->outcome == "aborted");
  CHECK_FALSE(res->passed);
  std::string all;
  for (const auto& reason : res->reasons) all += reason + "\n";
  INFO(all);
  CHECK(contains(all, "broken.lua:" + std::to_string(line) + ":"));
  CHECK(contains(all, "during step 'broken'"));
  CHECK(contains(all, "t = 0.05"));
}

TEST_CASE("runtime: a runaway handler is stopped by the instruction budget", "[lua][runtime]") {
  const std::string code = tutorial_scene_with(
      "step \"wait\" { instruction = \"x\", done = function() return false end }\n"
      "on_tick(function(e)\n"
      "  if sim.time() > 0.02 then while true do end end\n"
      "end)\n");
  LoadOptions o = test::options();
  o.limits.instruction_budget = 2'000'000;
  LoadResult r = load_scenario_string(code, "spin.lua", o);
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  auto res = run_session(*r.scenario, quiet("none"));
  REQUIRE(res.ok());
  CHECK(res->outcome == "aborted");
  std::string all;
  for (const auto& reason : res->reasons) all += reason + "\n";
  INFO(all);
  CHECK(contains(all, "instruction budget"));
  CHECK(contains(all, "in on_tick"));
  CHECK(res->sim_time < 0.1);
}

TEST_CASE("runtime: hold, hints, time limits, optional and repeatable steps", "[lua][runtime]") {
  const std::string code = tutorial_scene_with(
      "local restarts = 0\n"
      "step \"hold\" { instruction = \"a\", done = function() return sim.time() > 0.1 end, hold = 0.2,\n"
      "  hints = { { after = 0.05, text = \"soon\" } } }\n"
      "step \"maybe\" { instruction = \"b\", done = function() return false end, time_limit = 0.1, optional = true }\n"
      "step \"again\" { instruction = \"c\", repeatable = true, max_attempts = 2,\n"
      "  done = function() return false end,\n"
      "  fail = { { when = function() return sim.step_time() > 0.05 end, message = \"too slow\" } } }\n"
      "step \"last\" { instruction = \"d\", done = function() sim.emit(\"custom\", { n = 1 }) return sim.count(\"custom\") >= 3 end }\n");
  LoadResult r = test::load(code, "flow.lua");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  std::vector<std::string> lines;
  SessionOptions o = quiet("none");
  o.print = [&](const std::string& l) { lines.push_back(l); };
  auto res = run_session(*r.scenario, o);
  REQUIRE(res.ok());
  REQUIRE(res->steps.size() == 4);
  // hold: condition true from t = 0.1 s, held 0.2 s
  CHECK(res->steps[0].completed);
  CHECK(res->steps[0].t_end == Approx(0.3).margin(0.002));
  // optional time-out: skipped, not a failure
  CHECK(res->steps[1].skipped);
  CHECK(res->steps[1].t_end - res->steps[1].t_start == Approx(0.1).margin(0.002));
  // repeatable: two attempts, then failed
  CHECK_FALSE(res->steps[2].completed);
  CHECK(res->steps[2].attempts == 2);
  CHECK(res->steps[2].failure == "too slow");
  CHECK(res->steps[3].completed);
  CHECK(res->outcome == "failed");
  bool hint = false;
  for (const auto& l : lines) hint = hint || contains(l, "hint: soon");
  CHECK(hint);
  std::string all;
  for (const auto& reason : res->reasons) all += reason + "\n";
  CHECK(contains(all, "step failed in step 'again': too slow"));
}
