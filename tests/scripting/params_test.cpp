// Scenario parameters: `param "name" { default = ..., choices = | min/max = }` returns the host's
// value (LoadOptions::params) or the default, typed like the default and checked against the
// declaration; mistakes by the author and by the host give file:line errors.
#include <catch2/catch.hpp>

#include <string>

#include "scenario_test_util.h"

using namespace trocar::lua;
using test::contains;

namespace {

// The number of nodes along x follows a numeric parameter, so the value must reach the scene.
const char* kScene = R"lua(scenario { name = "params" }
local defect = param "defect" { default = "indirect", choices = { "indirect", "direct", "femoral" },
                                description = "hernia type" }
local n = param "n" { default = 3, min = 2, max = 6 }
local wet = param "wet" { default = false }
tissue "wall" { material = "abdominal-wall", model = "wang-ch7", cubic = { nx = n, ny = 3, nz = 2, spacing = 0.01 } }
step (defect) { instruction = wet and "wet" or "dry", done = function() return true end }
)lua";

LoadResult load_with(std::map<std::string, std::string> params, const std::string& code = kScene) {
  LoadOptions o = test::options();
  o.params = std::move(params);
  return load_scenario_string(code, "p.lua", o);
}

}  // namespace

TEST_CASE("params: defaults build the scene and are listed with their declarations",
          "[lua][params]") {
  LoadResult r = load_with({});
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const Scenario& s = *r.scenario;
  CHECK(s.world.tissues[0].model.node_count() == 3 * 3 * 2);
  REQUIRE(s.procedure.steps.size() == 1);
  CHECK(s.procedure.steps[0].name == "indirect");
  CHECK(s.procedure.steps[0].instruction == "dry");
  REQUIRE(s.params.size() == 3);
  CHECK(s.params[0].name == "defect");
  CHECK(s.params[0].type == "string");
  CHECK(s.params[0].value == "indirect");
  CHECK(s.params[0].choices == std::vector<std::string>{"indirect", "direct", "femoral"});
  CHECK(s.params[0].description == "hernia type");
  CHECK_FALSE(s.params[0].given);
  CHECK(s.params[0].where.line == 2);
  CHECK(s.params[1].type == "number");
  CHECK(s.params[1].min == 2.0);
  CHECK(s.params[1].max == 6.0);
  CHECK(s.params[2].type == "boolean");
  CHECK(s.params[2].value == "false");
}

TEST_CASE("params: host values are converted to the declared type and change the scene",
          "[lua][params]") {
  LoadResult r = load_with({{"defect", "femoral"}, {"n", "5"}, {"wet", "true"}});
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  const Scenario& s = *r.scenario;
  CHECK(s.world.tissues[0].model.node_count() == 5 * 3 * 2);
  CHECK(s.procedure.steps[0].name == "femoral");
  CHECK(s.procedure.steps[0].instruction == "wet");
  CHECK(s.params[0].given);
  CHECK(s.params[0].value == "femoral");
  CHECK(s.params[0].default_value == "indirect");
  CHECK(s.params[1].value == "5");
}

TEST_CASE("params: a host value outside the declaration is refused with the file, line and choices",
          "[lua][params]") {
  auto first = [](const LoadResult& r) {
    return r.problems.empty() ? std::string() : r.problems[0].text();
  };
  LoadResult r = load_with({{"defect", "umbilical"}});
  REQUIRE_FALSE(r.ok());
  CHECK(
      first(r) ==
      "p.lua:2: param 'defect': 'umbilical' is not one of its choices (indirect, direct, femoral)");
  r = load_with({{"n", "9"}});
  REQUIRE_FALSE(r.ok());
  CHECK(first(r) == "p.lua:4: param 'n': 9 is outside [2, 6]");
  r = load_with({{"n", "three"}});
  REQUIRE_FALSE(r.ok());
  CHECK(contains(first(r), "p.lua:4: param 'n': the value 'three' is not a finite number"));
  r = load_with({{"n", "inf"}});
  REQUIRE_FALSE(r.ok());
  CHECK(contains(first(r), "is not a finite number"));
  r = load_with({{"wet", "yes"}});
  REQUIRE_FALSE(r.ok());
  CHECK(contains(first(r), "p.lua:5: param 'wet': the value 'yes' is not a boolean"));
  // a name the scenario does not declare: a suggestion
  r = load_with({{"defekt", "direct"}});
  REQUIRE_FALSE(r.ok());
  CHECK(contains(first(r), "declares no parameter 'defekt'; did you mean 'defect'?"));
}

TEST_CASE("params: author mistakes in a declaration are file:line errors", "[lua][params]") {
  auto err = [](const std::string& decl) {
    LoadResult r = load_with({}, "scenario { name = 'x' }\nlocal v = " + decl + "\n");
    return r.problems.empty() ? std::string("(loaded)") : r.problems[0].text();
  };
  CHECK(err("param 'a' { default = 'x', choices = { 'y', 'z' } }") ==
        "p.lua:2: param 'a': 'x' is not one of its choices (y, z) (the default)");
  CHECK(err("param 'a' { default = 1, max = 0 }") ==
        "p.lua:2: param 'a': 1 is outside [-inf, 0] (the default)");
  CHECK(err("param 'a' { default = 1, min = 2, max = 1 }") ==
        "p.lua:2: param 'a': min 2 is above max 1");
  CHECK(err("param 'a' { choices = { 'y' } }") ==
        "p.lua:2: param 'a': 'default' must be a string, a number or a boolean");
  CHECK(err("param 'a' { default = 1, choices = { 'y' } }") ==
        "p.lua:2: param 'a': 'choices' must be a list of 1 to 32 strings, with a string default");
  CHECK(
      err("param 'a' { default = 1, dafault = 2 }") ==
      "p.lua:2: param 'a': unknown key 'dafault' (keys: default, choices, min, max, description)");
  CHECK(err("param 'a' { default = 0/0 }") == "p.lua:2: param 'a': 'default' must be finite");
  CHECK(contains(err("param 'a' { default = 1 }\nlocal w = param 'a' { default = 2 }"),
                 "p.lua:3: param 'a' is declared twice"));
  CHECK(contains(err("param '" + std::string(40, 'x') + "' { default = 1 }"),
                 "param needs a name of 1 to 32 bytes"));
}

TEST_CASE("params: the host's NAME=VALUE text is checked before it reaches the scenario",
          "[lua][params]") {
  std::string k, v;
  CHECK(parse_param_assignment("defect=direct", &k, &v).empty());
  CHECK(k == "defect");
  CHECK(v == "direct");
  CHECK(parse_param_assignment("side=", &k, &v).empty());
  CHECK(v.empty());
  CHECK(contains(parse_param_assignment("defect", &k, &v), "expected NAME=VALUE"));
  CHECK(contains(parse_param_assignment("=x", &k, &v), "expected NAME=VALUE"));
  CHECK(contains(parse_param_assignment("a b=1", &k, &v), "only letters, digits and '_'"));
  CHECK(contains(parse_param_assignment("a=\x1b[31m", &k, &v), "control character"));
  CHECK(contains(parse_param_assignment("a=" + std::string(65, 'x'), &k, &v),
                 "longer than 64 bytes"));
}
