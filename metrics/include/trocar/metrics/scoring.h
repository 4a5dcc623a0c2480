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

/// One metric's benchmark (docs/metrics.md §7).
///  - absolute (spread = 0): a value at or better than `benchmark` scores 100; the score falls
///    linearly to 0 at `tolerance` beyond it (metric unit).
///  - cohort (spread > 0, benchmarks from `trocar proficiency`): z = (value - benchmark) / spread,
///    signed so that z > 0 is worse; z <= z_band (the expert band) scores 100, the score falls
///    linearly to 0 at `tolerance` spreads beyond the band.
///  - growing: the penalty keeps growing past 0 (the rule's score goes negative, the total is
///    clamped to 0-100), so a force far beyond the benchmark costs more than one just beyond it.
///  - limit: a value beyond `limit` (on the bad side) is a safety violation: a critical error when
///    `critical`, else the rule scores 0 (or its growing penalty, whichever is lower).
struct MetricRule {
  std::string metric;         // metric name, e.g. "path_length"
  int instrument = -1;        // -1 = the session-wide value (or the sum over instruments)
  double benchmark = 0.0;     // expert value (cohort: expert median), metric unit
  double tolerance = 1.0;     // metric unit (cohort: in spreads), > 0
  double weight = 1.0;        // relative weight in the total, >= 0
  Direction direction = Direction::LowerIsBetter;
  double spread = 0.0;        // metric unit, > 0: cohort rule (robust SD of the expert cohort)
  double z_band = 2.0;        // spreads beyond the median still at expert level (cohort rules)
  bool growing = false;       // penalty not bounded at 0
  std::optional<double> limit;  // metric unit, safety limit
  bool critical = false;      // exceeding `limit` fails the session
  std::string description;    // reason text for a limit violation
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
  double score = 0.0;     // 0-100 (growing rules: may be negative)
  std::optional<double> z;  // cohort rules: (value - median) / spread, > 0 = worse than the median
  bool over_limit = false;  // the value is beyond the rule's limit
  bool no_time_credit = false;  // a time/path metric of an unfinished session (scores 0)
};

struct ScoreResult {
  double score = 0.0;                 // 0-100, weighted mean of the metric scores
  bool completed = true;              // the session completed the procedure (outcome "completed")
  double progress = 1.0;              // fraction of the procedure's steps completed (1 when completed)
  bool passed = false;                // completed, no critical error, score >= pass mark
  bool critical_failure = false;
  std::string critical_reason;        // description of the first critical event
  std::optional<double> fls_raw;      // s, cutoff - time - penalties, clamped at 0
  std::optional<double> fls_normalized;  // 0-100 (may exceed 100 if normaliser < cutoff)
  std::vector<MetricScore> per_metric;
};

/// Scores one metric value against its rule (0-100; growing rules may go below 0).
double score_metric(const MetricRule& rule, double value);
/// Signed z-score of a value against a cohort rule (> 0 = worse than the median); NaN without spread.
double rule_z(const MetricRule& rule, double value);
/// True for metrics that grow as the task gets done (total_time, step_time.*, path_length,
/// angular_path, movements, idle_time): an unfinished session did less of the task, so its low value
/// is no achievement and earns no credit.
bool needs_completion(const std::string& name);

/// Scores a session: the one source of truth for pass/fail. `task_time_s` is the completion time
/// used by the FLS score; `outcome` is the session's stored outcome. A session is passed only if
/// it completed the procedure (outcome "completed"), has no critical error (critical event or a
/// critical limit exceeded) and its score reaches the pass mark. An unfinished session scores 0 on
/// its time and path metrics and 0 FLS, and its total is scaled by `progress` (the fraction of the
/// procedure's steps completed), so doing nothing scores 0 and doing part of the task earns part.
ScoreResult score_session(const ScoringRules& rules, const std::vector<MetricValue>& values,
                          const std::vector<StoredEvent>& events, double task_time_s,
                          const std::string& outcome = "completed", double progress = 1.0);

json::Value to_json(const ScoreResult& r);

}  // namespace trocar::metrics
