// Declaration checks: unknown keys with suggestions, missing keys, out-of-range values, unknown
// materials, missing meshes; every problem is listed with file:line before anything runs.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "scenario_test_util.h"
#include "trocar/lua/schema.h"

using namespace trocar::lua;
using test::contains;

TEST_CASE("check: a minimal scenario loads into plain defs", "[lua][check]") {
  LoadResult r = test::load(test::kMinimal);
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const Scenario& s = *r.scenario;
  CHECK(s.info.name == "minimal");
  REQUIRE(s.world.tissues.size() == 1);
  CHECK(s.world.tissues[0].name == "wall");
  CHECK(s.world.tissues[0].model.node_count() == 18);  // 3 x 3 x 2 lattice
  // the library material arrived: E and nu from assets/materials.lua
  CHECK(s.materials.at("wall").young_modulus == Approx(10e3));
  CHECK(s.materials.at("wall").poisson_ratio == Approx(0.25));
  REQUIRE(s.procedure.steps.size() == 1);
  CHECK(s.procedure.steps[0].done.valid());
  CHECK(s.procedure.steps[0].where.line == 3);
}

TEST_CASE("check: an unknown key names the declaration and suggests the right key", "[lua][check]") {
  LoadResult r = test::load(
      "scenario { name = 'x' }\n"
      "tissue \"wall\" { material = 'abdominal-wall', stifness = 2, cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n");
  REQUIRE_FALSE(r.ok());
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].text() == "t.lua:2: unknown key 'stifness' in tissue 'wall'; did you mean 'stiffness'?");
  CHECK(suggest("tmie_limit", {"time_limit", "hold", "hints"}) == "time_limit");
  CHECK(suggest("zzzzzz", {"time_limit", "hold"}).empty());
  CHECK(edit_distance("kitten", "sitting") == 3);
}

TEST_CASE("check: out-of-range values, unknown material, missing mesh and missing keys are all listed",
          "[lua][check]") {
  LoadResult r = test::load(
      "scenario { name = 'x' }\n"                                                                    // 1
      "tissue 'a' { material = { base = 'peritoneum', nu = 0.5 }, grid = { nx = 3, ny = 3, dx = 0.01, dy = 0.01 } }\n"  // 2
      "tissue 'b' { material = { base = 'peritoneum', E = 0 }, grid = { nx = 3, ny = 3, dx = 0.01, dy = 0.01 } }\n"     // 3
      "tissue 'c' { material = 'peritonium', grid = { nx = 3, ny = 3, dx = 0.01, dy = 0.01 } }\n"     // 4
      "tissue 'd' { material = 'liver', mesh = 'assets/no_such_mesh.msh' }\n"                          // 5
      "step 's' { done = function() return true end }\n"                                              // 6
      "tissue 'e' { material = 'liver', model = 'wang-ch9', grid = { nx = 1, ny = 3, dx = -1, dy = 0.01 } }\n");  // 7
  REQUIRE_FALSE(r.ok());
  const std::string all = test::all_problems(r);
  INFO(all);
  CHECK(contains(all, "t.lua:2: tissue 'a' material: nu 0.5 is out of range (-1, 0.5)"));
  CHECK(contains(all, "t.lua:3: tissue 'b' material: E 0 Pa is out of range (0, 1e+12] Pa"));
  CHECK(contains(all, "t.lua:4: tissue 'c': unknown material 'peritonium' (not in assets/materials.lua); "
                      "did you mean 'peritoneum'?"));
  CHECK(contains(all, "t.lua:5: tissue 'd': mesh file 'assets/no_such_mesh.msh' not found"));
  CHECK(contains(all, "t.lua:6: step 's': missing required key 'instruction'"));
  CHECK(contains(all, "t.lua:7: tissue 'e': unknown model 'wang-ch9'; did you mean 'wang-ch4'?"));
  CHECK(contains(all, "t.lua:7: tissue 'e' grid: nx = 1 is out of range"));
  CHECK(contains(all, "t.lua:7: tissue 'e' grid: dx = -1 is out of range (must be > 0)"));
  CHECK(r.problems.size() == 8);
  // no scenario comes back when anything is wrong
  CHECK(r.scenario == nullptr);
}

TEST_CASE("check: cross references are checked", "[lua][check]") {
  LoadResult r = test::load(std::string(test::kMinimal) +
                            "port 'p' { position = { 0, 0, 0.1 } }\n"
                            "instrument 'g' { port = 'q', tip = { 0, 0, 0.05 } }\n"
                            "trajectory 'x' { instrument = 'h', keys = { { t = 0, tip = { 0, 0, 0 } }, { t = 0, tip = { 0, 0, 0 } } } }\n"
                            "region 'r' { tissue = 'wal', box = { min = { 0, 0, 0 }, max = { 1, 1, 1 } } }\n");
  const std::string all = test::all_problems(r);
  INFO(all);
  CHECK(contains(all, "t.lua:5: instrument 'g': unknown port 'q'; did you mean 'p'?"));
  CHECK(contains(all, "t.lua:6: trajectory 'x': unknown instrument 'h'; did you mean 'g'?"));
  CHECK(contains(all, "t.lua:6: trajectory 'x' keys[2]: t = 0 must be after the previous key (0)"));
  CHECK(contains(all, "t.lua:7: region 'r': unknown tissue 'wal'; did you mean 'wall'?"));
}

TEST_CASE("check: script errors at load time carry file:line", "[lua][check]") {
  LoadResult r = test::load("scenario { name = 'x' }\nlocal a = 1\nerror('my mistake')\n");
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].text() == "t.lua:3: my mistake");
  // an undefined global is an error with a suggestion
  r = test::load("scenario { name = 'x' }\non_grap(function() end)\n");
  REQUIRE(r.problems.size() == 1);
  CHECK(r.problems[0].text() == "t.lua:2: unknown name 'on_grap'; did you mean 'on_grasp'?");
  // sim queries exist only while the procedure runs
  r = test::load("scenario { name = 'x' }\nlocal t = sim.time()\n");
  REQUIRE(r.problems.size() == 1);
  CHECK(contains(r.problems[0].text(), "t.lua:2: sim.time is only available while the procedure runs"));
  // a declaration without its table
  r = test::load("scenario { name = 'x' }\ntissue 'w' 'oops'\n");
  REQUIRE(r.problems.size() == 1);
  CHECK(contains(r.problems[0].text(), "t.lua:2: tissue 'w' needs a table"));
}

TEST_CASE("check: an infinite loop or a memory bomb in the scenario file is stopped", "[lua][check]") {
  LoadOptions o = test::options();
  o.limits.instruction_budget = 1'000'000;
  o.limits.memory_bytes = 16u << 20;
  LoadResult r = load_scenario_string("scenario { name = 'x' }\nwhile true do end\n", "loop.lua", o);
  REQUIRE(r.problems.size() == 1);
  CHECK(contains(r.problems[0].text(), "loop.lua:2: instruction budget"));
  r = load_scenario_string("local t = {}\nfor i = 1, 1e9 do t[i] = {i} end\n", "bomb.lua", o);
  REQUIRE(r.problems.size() == 1);
  CHECK(contains(r.problems[0].text(), "memory limit of 16 MiB exceeded"));
}

TEST_CASE("check: the drill and the tutorial are valid, trocar check exits 0 or 1", "[lua][check]") {
  for (const char* f : {"/scenarios/drills/flap_retraction.lua", "/scenarios/tutorial/lift_sheet.lua"}) {
    LoadResult r = load_scenario(std::string(TROCAR_SOURCE_DIR) + f);
    INFO(f << "\n" << test::all_problems(r));
    CHECK(r.ok());
  }
  const std::string exe = std::string(TROCAR_BINARY_DIR) + "/apps/trocar";
  std::ifstream probe(exe);
  if (!probe) {
    WARN("trocar executable not built; skipping the command-line part");
    return;
  }
  const std::string good = exe + " check --quiet " + TROCAR_SOURCE_DIR "/scenarios/drills/flap_retraction.lua";
  CHECK(std::system(good.c_str()) == 0);
  const std::string bad_file = std::string(TROCAR_BINARY_DIR) + "/lua_check_bad.lua";
  {
    std::ofstream out(bad_file);
    out << "scenario { name = 'bad' }\ntissue 'w' { material = 'nosuch', grid = { nx = 2, ny = 2, dx = 0.01, dy = 0.01 } }\n";
  }
  const std::string bad = exe + " check --data " TROCAR_SOURCE_DIR " " + bad_file + " 2>/dev/null";
  const int rc = std::system(bad.c_str());
  CHECK(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);
  std::remove(bad_file.c_str());
}

TEST_CASE("check: parameterization warnings reach the author with file and line", "[lua][check]") {
  // peritoneum asks for nu = 0.25; a 2D network is locked to 1/3: a warning, not a problem
  LoadResult r = test::load(
      "scenario { name = 'x' }\n"
      "tissue 'sheet' { material = 'peritoneum', model = 'wang-ch5', equilateral = { cols = 5, rows = 4, spacing = 0.01, flexion = true } }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  REQUIRE(r.warnings.size() == 1);
  CHECK(r.warnings[0].file == "t.lua");
  CHECK(r.warnings[0].line == 2);
  CHECK(contains(r.warnings[0].message, "tissue 'sheet'"));
  CHECK(contains(r.warnings[0].message, "locked to nu = 1/3"));
  // at nu = 1/3 there is nothing to say
  LoadResult q = test::load(
      "scenario { name = 'x' }\n"
      "tissue 'sheet' { material = { base = 'peritoneum', nu = 0.3333333333333333 }, model = 'wang-ch5', equilateral = { cols = 5, rows = 4, spacing = 0.01, flexion = true } }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n");
  INFO(test::all_problems(q));
  REQUIRE(q.ok());
  CHECK(q.warnings.empty());
}

TEST_CASE("check: a tissue colour reaches the world definition, a bad one names its line", "[lua][check]") {
  LoadResult r = test::load(
      "scenario { name = 'x' }\n"
      "tissue 'wall' { material = 'abdominal-wall', model = 'wang-ch7', color = { 0.8, 0.2, 0.1 }, cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const auto& t = r.scenario->world.tissues.at(0);
  CHECK(t.display_color[0] == Approx(0.8f));
  CHECK(t.display_color[1] == Approx(0.2f));
  CHECK(t.display_color[2] == Approx(0.1f));
  LoadResult bad = test::load(
      "scenario { name = 'x' }\n"
      "step 's' { instruction = 'i', done = function() return true end }\n"
      "tissue 'wall' { material = 'abdominal-wall', model = 'wang-ch7', color = { 255, 0, 0 }, cubic = { nx = 3, ny = 3, nz = 2, spacing = 0.01 } }\n");
  REQUIRE_FALSE(bad.ok());
  CHECK(contains(test::all_problems(bad), "t.lua:3: tissue 'wall': color components must be in [0, 1]"));
}
