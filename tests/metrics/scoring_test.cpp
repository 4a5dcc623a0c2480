// Scoring: benchmark/tolerance/weight -> 0-100, pass/fail, critical errors, FLS-style score.
#include <catch2/catch.hpp>

#include "trocar/metrics/scoring.h"

using namespace trocar::metrics;

namespace {
MetricValue mv(const std::string& name, double v, int inst = -1) {
  MetricValue m;
  m.name = name;
  m.value = v;
  m.instrument = inst;
  return m;
}
}  // namespace

TEST_CASE("a metric scores 100 at its benchmark and falls linearly to 0 at the tolerance", "[scoring]") {
  MetricRule lower{"path_length", -1, 10.0, 5.0, 1.0, Direction::LowerIsBetter};
  CHECK(score_metric(lower, 8.0) == 100.0);
  CHECK(score_metric(lower, 10.0) == 100.0);
  CHECK(score_metric(lower, 12.5) == Approx(50.0));
  CHECK(score_metric(lower, 15.0) == Approx(0.0));
  CHECK(score_metric(lower, 40.0) == 0.0);
  MetricRule higher{"economy_of_motion", 0, 0.8, 0.4, 1.0, Direction::HigherIsBetter};
  CHECK(score_metric(higher, 0.6) == Approx(50.0));
  CHECK(score_metric(higher, 0.9) == 100.0);
  CHECK(score_metric(higher, std::nan("")) == 0.0);
}

TEST_CASE("the session score is the weighted mean, pass needs the pass score", "[scoring]") {
  ScoringRules r;
  r.metrics = {{"total_time", -1, 100, 50, 1.0, Direction::LowerIsBetter},
               {"force_peak", -1, 2.0, 2.0, 3.0, Direction::LowerIsBetter}};
  const std::vector<MetricValue> values = {mv("total_time", 90), mv("force_peak", 3.0)};
  r.pass_score = 60;
  auto s = score_session(r, values, {}, 90);
  CHECK(s.score == Approx((100 * 1 + 50 * 3) / 4.0));
  CHECK(s.passed);
  REQUIRE(s.per_metric.size() == 2);
  CHECK(s.per_metric[1].score == Approx(50));
  r.pass_score = 70;
  CHECK_FALSE(score_session(r, values, {}, 90).passed);
  // a metric the session lacks scores 0 and is reported as not found
  r.metrics.push_back({"missing", -1, 1, 1, 4.0, Direction::LowerIsBetter});
  auto s2 = score_session(r, values, {}, 90);
  CHECK_FALSE(s2.per_metric[2].found);
  CHECK(s2.score == Approx(250.0 / 8.0));
}

TEST_CASE("a critical error fails the session whatever its score", "[scoring]") {
  ScoringRules r;
  r.metrics = {{"total_time", -1, 100, 50, 1.0, Direction::LowerIsBetter}};
  r.critical = {{"staple_in_danger_zone", "staple in the triangle of doom"}};
  const std::vector<MetricValue> values = {mv("total_time", 50)};
  auto ok = score_session(r, values, {{12.0, "staple", "{}"}}, 50);
  CHECK(ok.passed);
  auto bad = score_session(r, values, {{12.0, "staple", "{}"}, {30.5, "staple_in_danger_zone", "{}"}}, 50);
  CHECK(bad.score == 100.0);
  CHECK(bad.critical_failure);
  CHECK_FALSE(bad.passed);
  CHECK(bad.critical_reason.find("triangle of doom") != std::string::npos);
  CHECK(bad.critical_reason.find("30.5") != std::string::npos);
}

TEST_CASE("FLS-style score is cutoff - time - penalties, normalised", "[scoring]") {
  ScoringRules r;
  r.fls_cutoff_s = 300;
  r.fls_normaliser = 260;
  r.fls_penalties = {{"drop", "", 10.0}, {"", "path_length", 20.0}};
  const std::vector<MetricValue> values = {mv("path_length", 1.5)};
  const std::vector<StoredEvent> events = {{1, "drop", "{}"}, {2, "drop", "{}"}, {3, "grasp", "{}"}};
  auto s = score_session(r, values, events, 120);
  REQUIRE(s.fls_raw);
  CHECK(*s.fls_raw == Approx(300 - 120 - 2 * 10 - 1.5 * 20));
  CHECK(*s.fls_normalized == Approx(130.0 / 260.0 * 100.0));
  // over the cutoff the raw score is 0, never negative
  CHECK(*score_session(r, values, events, 400).fls_raw == 0.0);
  // disabled without a cutoff
  r.fls_cutoff_s = 0;
  CHECK_FALSE(score_session(r, values, events, 120).fls_raw);
}

TEST_CASE("scoring rules survive a JSON round trip, bad rules name the field", "[scoring]") {
  ScoringRules r;
  r.metrics = {{"economy_of_motion", 1, 0.8, 0.3, 2.0, Direction::HigherIsBetter}};
  r.pass_score = 65;
  r.critical = {{"cautery_on_vessel", "cautery on the iliac vessels"}};
  r.fls_cutoff_s = 240;
  r.fls_penalties = {{"drop", "", 5}};
  auto parsed = json::parse(to_json(r).dump());
  REQUIRE(parsed.ok());
  auto back = rules_from_json(*parsed);
  REQUIRE(back.ok());
  REQUIRE(back->metrics.size() == 1);
  CHECK(back->metrics[0].metric == "economy_of_motion");
  CHECK(back->metrics[0].instrument == 1);
  CHECK(back->metrics[0].direction == Direction::HigherIsBetter);
  CHECK(back->metrics[0].weight == 2.0);
  CHECK(back->pass_score == 65);
  CHECK(back->critical.at(0).description == "cautery on the iliac vessels");
  CHECK(back->fls_cutoff_s == 240);
  CHECK(back->fls_penalties.at(0).event_type == "drop");

  auto bad = json::parse(R"({"metrics":[{"metric":"x","tolerance":0}]})");
  REQUIRE(bad.ok());
  auto err = rules_from_json(*bad, "hernia.lua scoring");
  REQUIRE_FALSE(err.ok());
  CHECK(err.error().message().find("hernia.lua scoring") != std::string::npos);
  CHECK(err.error().message().find("metrics[0].tolerance") != std::string::npos);
}

TEST_CASE("json parser reads what the writer writes and rejects garbage", "[scoring][json]") {
  auto v = json::parse(R"({"a": [1, 2.5, -3e-3, true, null, "x\"y\u00e9"], "b": {}})");
  REQUIRE(v.ok());
  CHECK((*v)["a"].items().size() == 6);
  CHECK((*v)["a"].items()[2].as_number() == -3e-3);
  CHECK((*v)["a"].items()[5].as_string() == "x\"y\xc3\xa9");
  auto again = json::parse(v->dump());
  REQUIRE(again.ok());
  CHECK(again->dump() == v->dump());
  CHECK_FALSE(json::parse("{\"a\": }").ok());
  CHECK_FALSE(json::parse("[1, 2").ok());
  CHECK_FALSE(json::parse("{} x").ok());
  CHECK(json::number_text(0.1) == "0.1");
  CHECK(json::parse(json::number_text(1.0 / 3.0))->as_number() == 1.0 / 3.0);
}
