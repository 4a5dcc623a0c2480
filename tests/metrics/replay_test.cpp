// Replay: stored samples read back in time order reproduce the metrics computed from the samples
// as they were recorded; re-scoring uses the rules stored with the session.
#include <catch2/catch.hpp>

#include <cmath>

#include "session_fixture.h"
#include "temp_dir.h"
#include "trocar/metrics/replay.h"

using namespace trocar::metrics;
using namespace trocar::metrics::test;

TEST_CASE("metrics recomputed from stored samples equal those of the recorded samples", "[replay]") {
  TempDir dir;
  const std::string db = dir.file("replay.db");
  const FixtureSession f = record_fixture_session(db, "dave", 2.5);
  REQUIRE(f.id > 0);
  auto store = Store::open(db);
  REQUIRE(store.ok());

  // the replay hook: per-instrument, time-ordered
  auto track = ReplayTrack::load(*store, f.id);
  REQUIRE(track.ok());
  REQUIRE(track->instrument_count() == 2);
  for (int k = 0; k < 2; ++k) {
    const auto& s = track->samples(k);
    REQUIRE(s.size() == f.samples.size() / 2);
    bool ordered = true;
    for (std::size_t i = 1; i < s.size(); ++i) ordered = ordered && s[i].t > s[i - 1].t;
    CHECK(ordered);
  }
  const ToolSample* mid = track->at(1, 1.2345);
  REQUIRE(mid);
  CHECK(mid->t == Approx(1.234).margin(1e-6));  // zero-order hold: the sample at or before t
  CHECK(track->at(0, -1.0)->t == 0.0);

  // reference: the metrics of exactly what was pushed, computed in memory
  SessionData live;
  live.duration_s = f.duration_s;
  live.instrument_count = 2;
  live.samples = f.samples;
  live.events = f.events;
  live.steps = f.steps;
  const auto expected = compute_metrics(live, fixture_settings());
  auto stored = store->metrics(f.id);
  REQUIRE(stored.ok());
  int compared = 0;
  for (const auto& e : expected) {
    const MetricValue* s = find_metric(*stored, e.name, e.instrument);
    INFO(e.name << " [" << e.instrument << "]");
    REQUIRE(s);
    CHECK(s->unit == e.unit);
    // sample times are stored as float offsets within a block (< 1e-8 s error); everything else
    // is stored bit-exact, so the tolerance is 1e-6 relative (1e-9 absolute near zero)
    if (std::isnan(e.value)) {
      CHECK(std::isnan(s->value));
    } else {
      CHECK(s->value == Approx(e.value).epsilon(1e-6).margin(1e-9));
    }
    ++compared;
  }
  CHECK(compared >= 30);
  // the scenario metric from Lua is kept alongside
  const MetricValue* overlap = find_metric(*stored, "mesh_overlap");
  REQUIRE(overlap);
  CHECK(overlap->source == "scenario");
  CHECK(overlap->value == 0.031);
}

TEST_CASE("old sessions keep their scores when the scenario's rules change", "[replay][scoring]") {
  TempDir dir;
  const std::string db = dir.file("rescore.db");
  const FixtureSession a = record_fixture_session(db, "erin", 1.0);
  REQUIRE(a.id > 0);
  ScoringRules stricter = fixture_rules();
  // halve every "lower is better" benchmark
  for (auto& m : stricter.metrics)
    if (m.direction == Direction::LowerIsBetter) m.benchmark *= 0.5;
  const FixtureSession b = record_fixture_session(db, "erin", 1.0, false, stricter);
  REQUIRE(b.id > 0);
  auto store = Store::open(db);
  REQUIRE(store.ok());
  const double score_a = store->score(a.id).value()->score;
  const double score_b = store->score(b.id).value()->score;
  CHECK(score_b < score_a);  // same performance, stricter rules
  // re-evaluating session a uses the rules stored with it, not the newer ones
  auto again = evaluate_session(*store, a.id);
  REQUIRE(again.ok());
  CHECK(again->score == Approx(score_a).epsilon(1e-12));
  CHECK(store->score(a.id).value()->score == Approx(score_a).epsilon(1e-12));
}

TEST_CASE("a critical error fails an otherwise good session", "[replay][scoring]") {
  TempDir dir;
  const std::string db = dir.file("critical.db");
  const FixtureSession good = record_fixture_session(db, "fay", 1.0, false);
  const FixtureSession bad = record_fixture_session(db, "fay", 1.0, true);
  REQUIRE(good.id > 0);
  REQUIRE(bad.id > 0);
  auto store = Store::open(db);
  auto g = store->score(good.id).value();
  auto b = store->score(bad.id).value();
  REQUIRE(g);
  REQUIRE(b);
  CHECK(g->passed);
  CHECK(b->score == Approx(g->score));
  CHECK_FALSE(b->passed);
  CHECK(b->critical_failure);
  CHECK(b->critical_reason.find("triangle of doom") != std::string::npos);
}
