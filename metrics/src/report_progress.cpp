// A trainee's progress on a scenario: per-metric learning curves with the expert band and the
// proficiency level, z-scores against the expert cohort, and attempts to proficiency as in
// proficiency-based progression (Gallagher et al. 2005, Ann Surg 241:364: a trainee progresses
// once every metric is at the expert-derived level on two consecutive trials).
#include <algorithm>
#include <cmath>

#include "report_internal.h"
#include "trocar/metrics/metrics.h"
#include "trocar/metrics/scoring.h"

namespace trocar::metrics::detail {

using json::Value;

namespace {

Value num_or_null(double v) { return std::isfinite(v) ? Value(v) : Value(); }

Value pair(double a, double b) {
  Value v = Value::array();
  v.push(num_or_null(a));
  v.push(num_or_null(b));
  return v;
}

// One ended session of the scenario as the progress needs it.
struct Attempt {
  const SessionInfo* info = nullptr;
  std::optional<StoredScore> score;
  std::vector<MetricValue> values;
  ScoringRules rules;
  bool have_rules = false;
};

std::string instrument_name(const SessionInfo& s, int instrument) {
  if (instrument < 0) return "all";
  if (instrument < static_cast<int>(s.instruments.size())) return s.instruments[static_cast<std::size_t>(instrument)];
  return "instrument " + std::to_string(instrument);
}

}  // namespace

std::optional<int> attempts_to_proficiency(const std::vector<bool>& proficient, int consecutive) {
  int run = 0;
  for (std::size_t i = 0; i < proficient.size(); ++i) {
    run = proficient[i] ? run + 1 : 0;
    if (run >= std::max(1, consecutive)) return static_cast<int>(i + 1);
  }
  return std::nullopt;
}

Result<void> add_progress(Store& store, const std::vector<const SessionInfo*>& sessions, Value& curve) {
  std::vector<Attempt> attempts;
  for (const SessionInfo* s : sessions) {
    if (s->outcome == "running") continue;  // not an attempt yet
    Attempt a;
    a.info = s;
    auto sc = store.score(s->id);
    if (!sc) return sc.error();
    a.score = *sc;
    auto mv = store.metrics(s->id);
    if (!mv) return mv.error();
    a.values = std::move(*mv);
    if (auto js = json::parse(s->scoring_rules_json, "session " + std::to_string(s->id) + " scoring rules"))
      if (auto r = rules_from_json(*js)) {
        a.rules = std::move(*r);
        a.have_rules = !a.rules.metrics.empty();
      }
    attempts.push_back(std::move(a));
  }
  // Every attempt is judged against one standard: the rules (benchmarks, proficiency levels) of
  // the latest attempt that has any. A session's stored score keeps the rules it ran under.
  const Attempt* ref = nullptr;
  for (auto it = attempts.rbegin(); it != attempts.rend() && !ref; ++it)
    if (it->have_rules) ref = &*it;

  curve.set("attempts", static_cast<int>(attempts.size()));
  curve.set("pass_score", ref ? Value(ref->rules.pass_score) : Value());
  curve.set("benchmarks_from_session", ref ? Value(static_cast<long long>(ref->info->id)) : Value());

  std::vector<bool> proficient(attempts.size(), false);
  std::vector<bool> all_expert(attempts.size(), true);
  Value metrics = Value::array();
  int cohort_rules = 0;
  if (ref) {
    for (const MetricRule& rule : ref->rules.metrics) {
      const bool cohort = rule.spread > 0;
      cohort_rules += cohort ? 1 : 0;
      const double sign = rule.direction == Direction::LowerIsBetter ? 1.0 : -1.0;  // bad side of the median
      const double level = cohort ? rule.benchmark + sign * rule.z_band * rule.spread : rule.benchmark;
      Value m = Value::object();
      const std::string iname = instrument_name(*ref->info, rule.instrument);
      m.set("key", rule.instrument < 0 ? rule.metric : rule.metric + "@" + iname);
      m.set("metric", rule.metric);
      m.set("instrument", rule.instrument);
      m.set("instrument_name", iname);
      std::string unit;
      if (const MetricValue* v = find_metric(ref->values, rule.metric, rule.instrument)) unit = v->unit;
      m.set("unit", unit);
      m.set("direction", rule.direction == Direction::LowerIsBetter ? "lower" : "higher");
      m.set("kind", cohort ? "cohort" : "absolute");
      m.set("weight", rule.weight);
      m.set("expert_median", rule.benchmark);
      m.set("expert_spread", cohort ? Value(rule.spread) : Value());
      m.set("z_band", cohort ? Value(rule.z_band) : Value());
      m.set("expert_band", cohort ? pair(rule.benchmark - rule.spread, rule.benchmark + rule.spread) : Value());
      m.set("proficiency_level", level);
      // the plot's y range: every value, the band and the level, padded by 5 % each side
      double lo = level, hi = level;
      if (cohort) {
        lo = std::min(lo, rule.benchmark - rule.spread);
        hi = std::max(hi, rule.benchmark + rule.spread);
      }
      Value pts = Value::array();
      for (std::size_t i = 0; i < attempts.size(); ++i) {
        const Attempt& a = attempts[i];
        const MetricValue* v = find_metric(a.values, rule.metric, rule.instrument);
        const double value = v ? v->value : std::nan("");
        const bool completed = a.info->outcome == "completed";
        bool expert = v && std::isfinite(value) && score_metric(rule, value) >= 100.0 - 1e-9;
        if (expert && rule.limit)
          expert = rule.direction == Direction::LowerIsBetter ? value <= *rule.limit : value >= *rule.limit;
        // a short time or path of an unfinished attempt is no achievement (scoring.h)
        if (!completed && needs_completion(rule.metric)) expert = false;
        if (rule.weight > 0 && !expert) all_expert[i] = false;
        if (std::isfinite(value)) {
          lo = std::min(lo, value);
          hi = std::max(hi, value);
        }
        Value p = Value::object();
        p.set("attempt", static_cast<int>(i + 1));
        p.set("session", static_cast<long long>(a.info->id));
        p.set("value", num_or_null(value));
        p.set("z", cohort ? num_or_null(rule_z(rule, value)) : Value());
        p.set("score", std::isfinite(value) ? Value(score_metric(rule, value)) : Value());
        p.set("expert_level", expert);
        pts.push(p);
      }
      if (!(hi - lo > 1e-12)) {
        lo -= 0.5 * std::max(std::fabs(lo), 1.0);
        hi += 0.5 * std::max(std::fabs(hi), 1.0);
      }
      const double pad = 0.05 * (hi - lo);
      m.set("y_range", pair(lo - pad, hi + pad));
      m.set("points", pts);
      metrics.push(m);
    }
  }
  curve.set("metrics", metrics);

  // the proficiency flag of every attempt and the total-score points' attempt numbers
  Value flags = Value::array();
  for (std::size_t i = 0; i < attempts.size(); ++i) {
    const Attempt& a = attempts[i];
    proficient[i] = ref && a.score && a.info->outcome == "completed" && !a.score->critical_failure && all_expert[i];
    Value f = Value::object();
    f.set("attempt", static_cast<int>(i + 1));
    f.set("session", static_cast<long long>(a.info->id));
    f.set("start_utc", iso_utc(a.info->start_unix));
    f.set("outcome", a.info->outcome);
    f.set("score", a.score ? Value(a.score->score) : Value());
    f.set("passed", a.score ? Value(a.score->passed) : Value());
    f.set("critical_failure", a.score ? Value(a.score->critical_failure) : Value());
    f.set("all_metrics_at_expert_level", ref ? Value(static_cast<bool>(all_expert[i])) : Value());
    f.set("proficient", static_cast<bool>(proficient[i]));
    flags.push(f);
  }
  curve.set("attempt_list", flags);
  Value pts = Value::array();
  for (const Value& p : curve["points"].items()) {
    Value q = p;
    for (std::size_t i = 0; i < attempts.size(); ++i)
      if (static_cast<double>(attempts[i].info->id) == p["session"].as_number()) q.set("attempt", static_cast<int>(i + 1));
    pts.push(q);
  }
  curve.set("points", pts);

  const auto reached = attempts_to_proficiency(proficient, 2);
  Value prof = Value::object();
  prof.set("criterion",
           "completed, no critical error and every weighted metric at expert level (scores 100: within the expert band of "
           "a cohort benchmark, or at or better than an absolute one) on 2 consecutive attempts");
  prof.set("consecutive", 2);
  prof.set("attempts_to_proficiency", reached ? Value(*reached) : Value());
  prof.set("status", reached ? "proficient" : "not yet");
  prof.set("reached_at_session",
           reached ? Value(static_cast<long long>(attempts[static_cast<std::size_t>(*reached - 1)].info->id)) : Value());
  curve.set("proficiency", prof);

  std::string note;
  if (!ref)
    note = "these sessions carry no scoring rules: no per-metric curves, z-scores or proficiency";
  else if (cohort_rules == 0)
    note = "the benchmarks are absolute (no expert cohort): no z-scores or expert band; run `trocar proficiency` for "
           "the scenario to derive them from experts";
  curve.set("note", note);
  return {};
}

}  // namespace trocar::metrics::detail
