// Cohorts of scripted trainees (population.h) run through a scenario, and the statistics that
// turn them into benchmarks (`trocar proficiency`) and validity evidence (`trocar report
// --validity`). Definitions and references: docs/metrics.md §10-§12.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "trocar/result.h"
#include "trocar/session/population.h"

namespace trocar::session {

/// One session of a cohort: who, the outcome, the score and every stored metric value.
struct CohortSession {
  Skill skill = Skill::Expert;
  std::uint64_t seed = 0;
  int attempt = 0;
  std::string outcome;
  double score = 0.0;
  bool passed = false;
  std::map<std::string, double> metrics;  // "name" (session-wide) or "name@instrument"
  std::int64_t session_id = 0;
};

struct CohortOptions {
  std::string scenario_path;
  std::string data_root;        // "" = found from the scenario path
  std::string db_path;          // sessions are stored here ("" = a temporary file, removed after)
  int threads = 2;              // sessions run in parallel, one scenario load per thread
  std::function<void(const std::string&)> print;  // one line per session; null = silent
};

/// Runs trainees `first_seed` .. `first_seed + count - 1` of a skill group, each for `attempts`
/// attempts (0 .. attempts-1). Sessions come back ordered by (seed, attempt).
Result<std::vector<CohortSession>> run_cohort(const CohortOptions& options, Skill skill, int count,
                                              std::uint64_t first_seed, int attempts);

// ---- statistics ----
double median(std::vector<double> v);
/// Robust spread: 1.4826 x median absolute deviation (equals the SD for normal data).
double robust_spread(const std::vector<double>& v);
double mean(const std::vector<double>& v);
double stddev(const std::vector<double>& v);  // sample SD (n - 1)
/// Cohen's d of a against b with the pooled SD (> 0: a larger).
double cohens_d(const std::vector<double>& a, const std::vector<double>& b);
/// AUC = P(a > b) + 0.5 P(a = b) (Mann-Whitney U / (n_a n_b)): 1 = every a above every b.
double auc(const std::vector<double>& a, const std::vector<double>& b);
/// Overlap: the number of pairs (a_i, b_j) with a_i <= b_j when a should lie above b (0 = none).
int overlapping_pairs(const std::vector<double>& a, const std::vector<double>& b);
/// ICC(2,1), two-way random, absolute agreement (Shrout & Fleiss 1979; Koo & Li 2016) of
/// rows = subjects, columns = repetitions; NaN with fewer than 2 subjects.
double icc_2_1(const std::vector<std::vector<double>>& rows);

/// Metric keys of a cohort session map: "name" for session-wide values, "name@instrument".
std::string metric_key(const std::string& name, const std::string& instrument);

}  // namespace trocar::session

#include "trocar/metrics/json.h"

namespace trocar::session {

// ---- proficiency benchmarks (trocar proficiency) ----
struct Benchmark {
  std::string key;        // metric_key()
  double median = 0.0;    // expert median, metric unit
  double spread = 0.0;    // max(robust spread, 5 % of |median|, force floor), metric unit
  double p10 = 0.0, p90 = 0.0;
  int n = 0;              // completed expert sessions with the metric
};
struct BenchmarkSet {
  std::string scenario, scenario_version;
  int experts = 0, completed = 0;
  std::uint64_t first_seed = 1;
  std::string generated_utc;
  std::vector<Benchmark> metrics;
};
/// Benchmarks from the completed sessions of an expert cohort.
BenchmarkSet derive_benchmarks(const std::vector<CohortSession>& experts);
/// The Lua module the scenario requires (scenarios/lib/benchmarks/NAME.lua), with provenance.
std::string benchmarks_lua(const BenchmarkSet& b);

// ---- validity evidence (trocar report --validity) ----
struct GroupStats {
  int n = 0, completed = 0, passed = 0;
  double mean = 0, sd = 0, median = 0, min = 0, max = 0;
};
struct MetricValidity {
  std::string key, label;
  bool higher_is_better = false;
  GroupStats group[3];              // expert, intermediate, novice (first attempts)
  double d_expert_novice = 0, d_expert_intermediate = 0, d_intermediate_novice = 0;  // Cohen's d, oriented: > 0 = first better
  double auc_expert_novice = 0, auc_expert_intermediate = 0, auc_intermediate_novice = 0;  // P(first better)
  int overlap_expert_novice = 0;    // pairs where the novice is as good or better
  bool ordered = false;             // group means expert > intermediate > novice (oriented)
  double icc = 0;                   // test-retest ICC(2,1) over all trainees, attempts 0 and 1
};
struct ValidityReport {
  std::string scenario;
  int per_group = 0, attempts = 0;
  std::uint64_t first_seed = 1;
  MetricValidity total;             // the total score
  std::vector<MetricValidity> metrics;  // each scored metric (the rule's own value)
  bool no_overlap = false;          // every expert total above every novice total
  bool intermediates_between = false;  // intermediate mean strictly between expert and novice means
};
struct MetricSpec {
  std::string key, label;
  bool higher_is_better = false;
};
/// Statistics of three groups' sessions (each group ordered by seed, then attempt).
ValidityReport validity_from_cohorts(const std::vector<CohortSession> groups[3], const std::vector<MetricSpec>& specs,
                                     int attempts);
metrics::json::Value to_json(const ValidityReport& r);
std::string validity_text(const ValidityReport& r);
std::string validity_csv(const ValidityReport& r);

}  // namespace trocar::session
