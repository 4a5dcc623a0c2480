// Scoring: turns a session's metric values and events into a 0-100 score with pass/fail, and an
// FLS-style "cutoff time - time - penalties" score. Rules are plain structs that the scenario
// (Lua) fills in; the rules in effect are stored with each session as JSON, so re-scoring an old
// session uses the rules it was run under, not the scenario's current ones.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trocar/metrics/json.h"
#include "trocar/metrics/records.h"
#include "trocar/result.h"

namespace trocar::metrics {

enum class Direction { LowerIsBetter, HigherIsBetter };

/// One metric's benchmark. A value at or better than `benchmark` scores 100; the score falls
/// linearly to 0 at `tolerance` beyond it (in the metric's unit).
struct MetricRule {
  std::string metric;         // metric name, e.g. "path_length"
  int instrument = -1;        // -1 = the session-wide value (or the sum over instruments)
  double benchmark = 0.0;     // expert value, metric unit
  double tolerance = 1.0;     // metric unit, > 0
  double weight = 1.0;        // relative weight in the total, >= 0
  Direction direction = Direction::LowerIsBetter;
};

/// An event type that fails the session whatever the score (e.g. "staple_in_danger_zone").
struct CriticalRule {
  std::string event_type;
  std::string description;
};

/// FLS-style penalty: seconds added per event of a type, or per unit of a metric.
struct Penalty {
  std::string event_type;     // either an event type ...
  std::string metric;         // ... or a metric name (session-wide value)
  double seconds = 0.0;       // s per event, or s per metric unit
};

struct ScoringRules {
  std::vector<MetricRule> metrics;
  double pass_score = 70.0;              // total score needed to pass, 0-100
  std::vector<CriticalRule> critical;
  double fls_cutoff_s = 0.0;             // s; 0 disables the FLS-style score
  double fls_normaliser = 0.0;           // s; FLS normalised = raw / normaliser * 100 (0 = cutoff)
  std::vector<Penalty> fls_penalties;
};

json::Value to_json(const ScoringRules& r);
Result<ScoringRules> rules_from_json(const json::Value& v, const std::string& where = "scoring rules");

struct MetricScore {
  MetricRule rule;
  bool found = false;     // false when the session has no such metric (scores 0)
  double value = 0.0;     // metric unit
  double score = 0.0;     // 0-100
};

struct ScoreResult {
  double score = 0.0;                 // 0-100, weighted mean of the metric scores
  bool passed = false;
  bool critical_failure = false;
  std::string critical_reason;        // description of the first critical event
  std::optional<double> fls_raw;      // s, cutoff - time - penalties, clamped at 0
  std::optional<double> fls_normalized;  // 0-100 (may exceed 100 if normaliser < cutoff)
  std::vector<MetricScore> per_metric;
};

/// Scores one metric value against its rule (0-100).
double score_metric(const MetricRule& rule, double value);

/// Scores a session. `task_time_s` is the completion time used by the FLS score.
ScoreResult score_session(const ScoringRules& rules, const std::vector<MetricValue>& values,
                          const std::vector<StoredEvent>& events, double task_time_s);

json::Value to_json(const ScoreResult& r);

}  // namespace trocar::metrics
