// Scoring rules -> 0-100 score, pass/fail, critical errors, FLS-style score; rules <-> JSON.
#include "trocar/metrics/scoring.h"

#include <algorithm>
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

double score_metric(const MetricRule& rule, double value) {
  if (!std::isfinite(value)) return 0.0;
  // how far the value is on the wrong side of the benchmark, in the metric's unit
  const double excess = rule.direction == Direction::LowerIsBetter ? value - rule.benchmark : rule.benchmark - value;
  if (excess <= 0) return 100.0;
  if (!(rule.tolerance > 0)) return 0.0;
  return 100.0 * std::clamp(1.0 - excess / rule.tolerance, 0.0, 1.0);
}

ScoreResult score_session(const ScoringRules& rules, const std::vector<MetricValue>& values,
                          const std::vector<StoredEvent>& events, double task_time_s) {
  ScoreResult r;
  double wsum = 0.0, total = 0.0;
  for (const auto& rule : rules.metrics) {
    MetricScore ms;
    ms.rule = rule;
    if (const MetricValue* v = find_metric(values, rule.metric, rule.instrument)) {
      ms.found = true;
      ms.value = v->value;
      ms.score = score_metric(rule, v->value);
    }
    wsum += std::max(0.0, rule.weight);
    total += std::max(0.0, rule.weight) * ms.score;
    r.per_metric.push_back(ms);
  }
  // no weighted metrics: the score is 100 unless something critical happened
  r.score = wsum > 0 ? total / wsum : 100.0;
  for (const auto& c : rules.critical) {
    for (const auto& e : events) {
      if (e.type == c.event_type) {
        r.critical_failure = true;
        r.critical_reason = (c.description.empty() ? c.event_type : c.description) + " at t = " +
                            json::number_text(std::round(e.t * 1000.0) / 1000.0) + " s";
        break;
      }
    }
    if (r.critical_failure) break;
  }
  r.passed = !r.critical_failure && r.score >= rules.pass_score;

  if (rules.fls_cutoff_s > 0) {
    double penalties = 0.0;
    for (const auto& p : rules.fls_penalties) {
      if (!p.event_type.empty()) penalties += p.seconds * count_events(events, p.event_type);
      if (!p.metric.empty())
        if (const MetricValue* v = find_metric(values, p.metric, -1); v && std::isfinite(v->value))
          penalties += p.seconds * v->value;
    }
    const double raw = std::max(0.0, rules.fls_cutoff_s - task_time_s - penalties);
    const double norm = rules.fls_normaliser > 0 ? rules.fls_normaliser : rules.fls_cutoff_s;
    r.fls_raw = raw;
    r.fls_normalized = raw / norm * 100.0;
  }
  return r;
}

json::Value to_json(const ScoringRules& r) {
  json::Value v = json::Value::object();
  v.set("format", 1);
  json::Value ms = json::Value::array();
  for (const auto& m : r.metrics) {
    json::Value o = json::Value::object();
    o.set("metric", m.metric);
    o.set("instrument", m.instrument);
    o.set("benchmark", m.benchmark);
    o.set("tolerance", m.tolerance);
    o.set("weight", m.weight);
    o.set("direction", m.direction == Direction::LowerIsBetter ? "lower" : "higher");
    ms.push(o);
  }
  v.set("metrics", ms);
  v.set("pass_score", r.pass_score);
  json::Value cs = json::Value::array();
  for (const auto& c : r.critical) {
    json::Value o = json::Value::object();
    o.set("event_type", c.event_type);
    o.set("description", c.description);
    cs.push(o);
  }
  v.set("critical", cs);
  v.set("fls_cutoff_s", r.fls_cutoff_s);
  v.set("fls_normaliser", r.fls_normaliser);
  json::Value ps = json::Value::array();
  for (const auto& p : r.fls_penalties) {
    json::Value o = json::Value::object();
    if (!p.event_type.empty()) o.set("event_type", p.event_type);
    if (!p.metric.empty()) o.set("metric", p.metric);
    o.set("seconds", p.seconds);
    ps.push(o);
  }
  v.set("fls_penalties", ps);
  return v;
}

Result<ScoringRules> rules_from_json(const json::Value& v, const std::string& where) {
  ScoringRules r;
  if (v.is_null() || (v.is_object() && v.members().empty())) return r;
  if (!v.is_object()) return make_error(where, "must be a JSON object");
  int i = 0;
  for (const auto& o : v["metrics"].items()) {
    MetricRule m;
    if (!o["metric"].is_string()) return make_error(where, "metrics[" + std::to_string(i) + "].metric: missing name");
    m.metric = o["metric"].as_string();
    const std::string at = "metrics[" + std::to_string(i) + "]";
    if (!o["instrument"].is_null()) {
      m.instrument = o["instrument"].as_int(-2, -1, 255);
      if (m.instrument == -2) return make_error(where, at + ".instrument: must be an instrument index in [-1, 255]");
    }
    m.benchmark = o["benchmark"].as_number(0);
    m.tolerance = o["tolerance"].as_number(1);
    m.weight = o["weight"].as_number(1);
    if (!(std::abs(m.benchmark) < 1e12) || !(m.weight >= 0 && m.weight < 1e6) || !(m.tolerance < 1e12))
      return make_error(where, at + ": benchmark, tolerance or weight out of range");
    const std::string dir = o["direction"].is_string() ? o["direction"].as_string() : "lower";
    if (dir != "lower" && dir != "higher")
      return make_error(where, "metrics[" + std::to_string(i) + "].direction: must be \"lower\" or \"higher\"");
    m.direction = dir == "lower" ? Direction::LowerIsBetter : Direction::HigherIsBetter;
    if (!(m.tolerance > 0)) return make_error(where, "metrics[" + std::to_string(i) + "].tolerance: must be > 0");
    r.metrics.push_back(m);
    ++i;
  }
  r.pass_score = v["pass_score"].as_number(r.pass_score);
  if (!(r.pass_score >= 0 && r.pass_score <= 100)) return make_error(where, "pass_score: must be in [0, 100]");
  for (const auto& o : v["critical"].items())
    r.critical.push_back({o["event_type"].as_string(), o["description"].as_string()});
  r.fls_cutoff_s = v["fls_cutoff_s"].as_number(0);
  r.fls_normaliser = v["fls_normaliser"].as_number(0);
  if (!(std::abs(r.fls_cutoff_s) < 1e9) || !(std::abs(r.fls_normaliser) < 1e9))
    return make_error(where, "fls_cutoff_s / fls_normaliser out of range");
  for (const auto& o : v["fls_penalties"].items())
    r.fls_penalties.push_back({o["event_type"].as_string(), o["metric"].as_string(), o["seconds"].as_number(0)});
  return r;
}

json::Value to_json(const ScoreResult& r) {
  json::Value v = json::Value::object();
  v.set("score", r.score);
  v.set("passed", r.passed);
  v.set("critical_failure", r.critical_failure);
  v.set("critical_reason", r.critical_reason);
  v.set("fls_raw", r.fls_raw ? json::Value(*r.fls_raw) : json::Value());
  v.set("fls_normalized", r.fls_normalized ? json::Value(*r.fls_normalized) : json::Value());
  json::Value ms = json::Value::array();
  for (const auto& m : r.per_metric) {
    json::Value o = json::Value::object();
    o.set("metric", m.rule.metric);
    o.set("instrument", m.rule.instrument);
    o.set("found", m.found);
    o.set("value", m.found ? json::Value(m.value) : json::Value());
    o.set("benchmark", m.rule.benchmark);
    o.set("tolerance", m.rule.tolerance);
    o.set("weight", m.rule.weight);
    o.set("direction", m.rule.direction == Direction::LowerIsBetter ? "lower" : "higher");
    o.set("score", m.score);
    ms.push(o);
  }
  v.set("metrics", ms);
  return v;
}

}  // namespace trocar::metrics
