// Scoring rules -> 0-100 score, pass/fail, critical errors, FLS-style score; rules <-> JSON.
#include "trocar/metrics/scoring.h"

#include <algorithm>
#include <cmath>

#include "trocar/metrics/metrics.h"

namespace trocar::metrics {

namespace {

// how far the value is on the wrong side of the benchmark, in the metric's unit
double excess_of(const MetricRule& rule, double value) {
  return rule.direction == Direction::LowerIsBetter ? value - rule.benchmark : rule.benchmark - value;
}

bool beyond_limit(const MetricRule& rule, double value) {
  if (!rule.limit) return false;
  if (!std::isfinite(value)) return true;
  return rule.direction == Direction::LowerIsBetter ? value > *rule.limit : value < *rule.limit;
}

}  // namespace

double rule_z(const MetricRule& rule, double value) {
  if (!(rule.spread > 0) || !std::isfinite(value)) return std::nan("");
  return excess_of(rule, value) / rule.spread;
}

bool needs_completion(const std::string& name) {
  return name == "total_time" || name.rfind("step_time.", 0) == 0 || name == "path_length" ||
         name == "angular_path" || name == "movements" || name == "idle_time";
}

double score_metric(const MetricRule& rule, double value) {
  if (!std::isfinite(value)) return 0.0;
  // excess beyond the level that still scores 100, and the distance over which the score falls
  // to 0: metric units for absolute rules, spreads beyond the expert band for cohort rules
  const double excess = rule.spread > 0 ? rule_z(rule, value) - rule.z_band : excess_of(rule, value);
  if (excess <= 0) return 100.0;
  if (!(rule.tolerance > 0)) return 0.0;
  const double s = 100.0 * (1.0 - excess / rule.tolerance);
  return rule.growing ? s : std::clamp(s, 0.0, 100.0);
}

ScoreResult score_session(const ScoringRules& rules, const std::vector<MetricValue>& values,
                          const std::vector<StoredEvent>& events, double task_time_s, const std::string& outcome,
                          double progress) {
  ScoreResult r;
  r.completed = outcome == "completed";
  r.progress = r.completed ? 1.0 : std::clamp(std::isfinite(progress) ? progress : 0.0, 0.0, 1.0);
  double wsum = 0.0, total = 0.0;
  std::string limit_reason;
  for (const auto& rule : rules.metrics) {
    MetricScore ms;
    ms.rule = rule;
    if (const MetricValue* v = find_metric(values, rule.metric, rule.instrument)) {
      ms.found = true;
      ms.value = v->value;
      ms.score = score_metric(rule, v->value);
      const double z = rule_z(rule, v->value);
      if (std::isfinite(z)) ms.z = z;
      if (beyond_limit(rule, v->value)) {
        ms.over_limit = true;
        ms.score = std::min(ms.score, 0.0);
        if (rule.critical && limit_reason.empty())
          limit_reason = (rule.description.empty() ? rule.metric : rule.description) + " (" + rule.metric + " " +
                         json::number_text(std::round(v->value * 1e4) / 1e4) + ", limit " +
                         json::number_text(*rule.limit) + ")";
      }
      // the time (or path) of a session that did not finish the task is not a completion time
      if (!r.completed && needs_completion(rule.metric)) {
        ms.no_time_credit = true;
        ms.score = std::min(ms.score, 0.0);
      }
    }
    wsum += std::max(0.0, rule.weight);
    total += std::max(0.0, rule.weight) * ms.score;
    r.per_metric.push_back(ms);
  }
  // no weighted metrics: the score is 100 unless something critical happened
  r.score = r.progress * (wsum > 0 ? std::clamp(total / wsum, 0.0, 100.0) : 100.0);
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
  if (!r.critical_failure && !limit_reason.empty()) {
    r.critical_failure = true;
    r.critical_reason = limit_reason;
  }
  r.passed = r.completed && !r.critical_failure && r.score >= rules.pass_score;

  if (rules.fls_cutoff_s > 0) {
    double penalties = 0.0;
    for (const auto& p : rules.fls_penalties) {
      if (!p.event_type.empty()) penalties += p.seconds * count_events(events, p.event_type);
      if (!p.metric.empty())
        if (const MetricValue* v = find_metric(values, p.metric, -1); v && std::isfinite(v->value))
          penalties += p.seconds * v->value;
    }
    const double raw = r.completed ? std::max(0.0, rules.fls_cutoff_s - task_time_s - penalties) : 0.0;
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
    if (m.spread > 0) {
      o.set("spread", m.spread);
      o.set("z_band", m.z_band);
    }
    if (m.growing) o.set("growing", true);
    if (m.limit) {
      o.set("limit", *m.limit);
      o.set("critical", m.critical);
    }
    if (!m.description.empty()) o.set("description", m.description);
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
    m.spread = o["spread"].as_number(0);
    if (!(m.spread >= 0)) return make_error(where, "metrics[" + std::to_string(i) + "].spread: must be >= 0");
    m.z_band = o["z_band"].as_number(m.z_band);
    m.growing = o["growing"].as_bool(false);
    if (o["limit"].is_number()) m.limit = o["limit"].as_number();
    m.critical = o["critical"].as_bool(false);
    if (o["description"].is_string()) m.description = o["description"].as_string();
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
  v.set("completed", r.completed);
  v.set("progress", r.progress);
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
    if (m.rule.spread > 0) o.set("spread", m.rule.spread);
    o.set("z", m.z ? json::Value(*m.z) : json::Value());
    if (m.rule.limit) o.set("limit", *m.rule.limit);
    o.set("over_limit", m.over_limit);
    if (m.no_time_credit) o.set("no_time_credit", true);
    ms.push(o);
  }
  v.set("metrics", ms);
  return v;
}

}  // namespace trocar::metrics
