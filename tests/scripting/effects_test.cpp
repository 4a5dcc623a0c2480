// Effects: only declared effects are built; an undeclared effect builds no system.
#include <catch2/catch.hpp>

#include "scenario_test_util.h"
#include "trocar/lua/effects.h"

using namespace trocar::lua;

TEST_CASE("effects: only the declared effects are built", "[lua][effects]") {
  const std::uint64_t bleeding0 = effect_construction_count("bleeding");
  const std::uint64_t smoke0 = effect_construction_count("smoke");

  LoadResult r = test::load(std::string(test::kMinimal) + "effects { 'smoke' }\n");
  INFO(test::all_problems(r));
  REQUIRE(r.ok());
  REQUIRE(r.scenario->effects.size() == 1);
  CHECK(r.scenario->effects[0].name == "smoke");
  auto built = build_effects(r.scenario->effects);
  REQUIRE(built.ok());
  REQUIRE(built->size() == 1);
  CHECK(std::string((*built)[0]->name()) == "smoke");
  CHECK(effect_construction_count("smoke") == smoke0 + 1);
  CHECK(effect_construction_count("bleeding") == bleeding0);  // undeclared: never constructed

  // a scene without effects{} builds none at all
  LoadResult none = test::load(test::kMinimal);
  REQUIRE(none.ok());
  CHECK(none.scenario->effects.empty());
  auto nothing = build_effects(none.scenario->effects);
  REQUIRE(nothing.ok());
  CHECK(nothing->empty());
  CHECK(effect_construction_count("bleeding") == bleeding0);
}

TEST_CASE("effects: unknown names and settings are errors with suggestions", "[lua][effects]") {
  LoadResult r = test::load(std::string(test::kMinimal) + "effects { 'bleding', smoke = { densty = 1 } }\n");
  const std::string all = test::all_problems(r);
  INFO(all);
  CHECK(test::contains(all, "t.lua:4: unknown effect 'bleding'; did you mean 'bleeding'?"));
  CHECK(test::contains(all, "t.lua:4: unknown setting 'densty' of effect 'smoke'; did you mean 'density'?"));
  // settings reach the declaration
  LoadResult ok = test::load(std::string(test::kMinimal) + "effects { smoke = { density = 0.5 } }\n");
  REQUIRE(ok.ok());
  CHECK(ok.scenario->effects.at(0).settings.at("density") == 0.5);
}
