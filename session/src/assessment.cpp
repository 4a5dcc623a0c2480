// Proficiency benchmarks and validity evidence from cohorts of scripted trainees: see cohort.h.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <set>

#include "trocar/session/cohort.h"

namespace trocar::session {

namespace json = metrics::json;

namespace {

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

std::string num(double v) { return std::isfinite(v) ? json::number_text(v) : "0/0"; }

GroupStats stats_of(const std::vector<double>& v, int completed, int passed) {
  GroupStats g;
  g.n = static_cast<int>(v.size());
  g.completed = completed;
  g.passed = passed;
  g.mean = mean(v);
  g.sd = stddev(v);
  g.median = median(v);
  g.min = v.empty() ? 0 : *std::min_element(v.begin(), v.end());
  g.max = v.empty() ? 0 : *std::max_element(v.begin(), v.end());
  return g;
}

json::Value group_json(const GroupStats& g) {
  json::Value o = json::Value::object();
  o.set("n", g.n);
  o.set("completed", g.completed);
  o.set("passed", g.passed);
  o.set("mean", g.mean);
  o.set("sd", g.sd);
  o.set("median", g.median);
  o.set("min", g.min);
  o.set("max", g.max);
  return o;
}

json::Value metric_json(const MetricValidity& m) {
  json::Value o = json::Value::object();
  o.set("metric", m.key);
  o.set("label", m.label);
  o.set("better", m.higher_is_better ? "higher" : "lower");
  o.set("expert", group_json(m.group[0]));
  o.set("intermediate", group_json(m.group[1]));
  o.set("novice", group_json(m.group[2]));
  o.set("d_expert_novice", m.d_expert_novice);
  o.set("d_expert_intermediate", m.d_expert_intermediate);
  o.set("d_intermediate_novice", m.d_intermediate_novice);
  o.set("auc_expert_novice", m.auc_expert_novice);
  o.set("auc_expert_intermediate", m.auc_expert_intermediate);
  o.set("auc_intermediate_novice", m.auc_intermediate_novice);
  o.set("overlap_expert_novice", m.overlap_expert_novice);
  o.set("ordered", m.ordered);
  o.set("test_retest_icc", std::isfinite(m.icc) ? json::Value(m.icc) : json::Value());
  return o;
}

}  // namespace

namespace {

// The smallest spread a force benchmark may have, N. The relative floor (5 % of the cohort's median)
// collapses when a task needs almost no force (the flap drill's expert folds a weightless flap
// with about 0.01 N), and then a gentle 0.2 N touch would read as 80 spreads off. So force metrics
// also get the same 5 % of the published expert level in a box trainer (Horeman et al. 2010,
// Surg Endosc: expert tool-tissue force 2.6 N peak, 0.9 N mean): 0.13 N for peaks, 0.045 N for
// means and RMS. Keys are "name" or "name@instrument".
double force_spread_floor(const std::string& key) {
  const std::string name = key.substr(0, key.find('@'));
  if (name == "force_peak" || name == "device_force_peak") return 0.05 * 2.6;
  if (name == "force_rms" || name == "device_force_rms" || name == "force_mean_nonzero") return 0.05 * 0.9;
  return 0.0;
}

}  // namespace

BenchmarkSet derive_benchmarks(const std::vector<CohortSession>& experts) {
  BenchmarkSet b;
  b.experts = static_cast<int>(experts.size());
  b.generated_utc = utc_now();
  if (!experts.empty()) b.first_seed = experts.front().seed;
  std::set<std::string> keys;
  for (const auto& s : experts)
    if (s.outcome == "completed") {
      ++b.completed;
      for (const auto& [k, v] : s.metrics) keys.insert(k);
    }
  for (const std::string& k : keys) {
    std::vector<double> v;
    for (const auto& s : experts)
      if (s.outcome == "completed")
        if (auto it = s.metrics.find(k); it != s.metrics.end() && std::isfinite(it->second)) v.push_back(it->second);
    if (v.empty()) continue;
    Benchmark m;
    m.key = k;
    m.n = static_cast<int>(v.size());
    m.median = median(v);
    m.spread = std::max({robust_spread(v), 0.05 * std::fabs(m.median), force_spread_floor(k)});
    m.p10 = quantile(v, 0.1);
    m.p90 = quantile(v, 0.9);
    b.metrics.push_back(m);
  }
  return b;
}

std::string benchmarks_lua(const BenchmarkSet& b) {
  std::string s;
  s += "-- Benchmarks of scenario '" + b.scenario + "' from an expert cohort: written by `trocar proficiency`.\n";
  s += "-- Do not edit by hand; rerun the command. Each metric: the median of the completed expert\n";
  s += "-- sessions, spread = max(1.4826 x median absolute deviation, 5 % of |median|; for forces also 5 %\n";
  s += "-- of the published expert level: 0.13 N peak, 0.045 N mean/RMS), the 10th and 90th\n";
  s += "-- percentiles and n. Keys are metric names, \"name@instrument\" for per-instrument values.\n";
  s += "return {\n";
  s += "  format = 1,\n";
  s += "  scenario = \"" + b.scenario + "\",\n";
  s += "  scenario_version = \"" + b.scenario_version + "\",\n";
  s += "  cohort = \"scripted:expert\",  -- population model 1 (docs/metrics.md, scripted populations)\n";
  s += "  population_model = 1,\n";
  s += "  experts = " + std::to_string(b.experts) + ",\n";
  s += "  completed = " + std::to_string(b.completed) + ",\n";
  s += "  first_seed = " + std::to_string(b.first_seed) + ",\n";
  s += "  attempt = 0,\n";
  s += "  generated_utc = \"" + b.generated_utc + "\",\n";
  s += "  metrics = {\n";
  for (const Benchmark& m : b.metrics) {
    s += "    [\"" + m.key + "\"] = { median = " + num(m.median) + ", spread = " + num(m.spread) + ", p10 = " +
         num(m.p10) + ", p90 = " + num(m.p90) + ", n = " + std::to_string(m.n) + " },\n";
  }
  s += "  },\n}\n";
  return s;
}

ValidityReport validity_from_cohorts(const std::vector<CohortSession> groups[3], const std::vector<MetricSpec>& specs,
                                     int attempts) {
  ValidityReport r;
  r.attempts = attempts;
  r.per_group = static_cast<int>(groups[0].size()) / std::max(1, attempts);
  if (!groups[0].empty()) r.first_seed = groups[0].front().seed;
  auto value_of = [](const CohortSession& s, const std::string& key) {
    if (key.empty()) return s.score;
    auto it = s.metrics.find(key);
    return it == s.metrics.end() ? std::nan("") : it->second;
  };
  auto build = [&](const std::string& key, const std::string& label, bool higher) {
    MetricValidity m;
    m.key = key.empty() ? "score" : key;
    m.label = label;
    m.higher_is_better = higher;
    std::vector<double> v[3];  // first attempts, oriented so that larger = better
    for (int g = 0; g < 3; ++g) {
      std::vector<double> raw;
      int completed = 0, passed = 0;
      for (const auto& s : groups[g]) {
        if (s.attempt != 0) continue;
        const double x = value_of(s, key);
        if (!std::isfinite(x)) continue;
        raw.push_back(x);
        v[g].push_back(higher ? x : -x);
        completed += s.outcome == "completed";
        passed += s.passed;
      }
      m.group[g] = stats_of(raw, completed, passed);
    }
    m.d_expert_novice = cohens_d(v[0], v[2]);
    m.d_expert_intermediate = cohens_d(v[0], v[1]);
    m.d_intermediate_novice = cohens_d(v[1], v[2]);
    m.auc_expert_novice = auc(v[0], v[2]);
    m.auc_expert_intermediate = auc(v[0], v[1]);
    m.auc_intermediate_novice = auc(v[1], v[2]);
    m.overlap_expert_novice = overlapping_pairs(v[0], v[2]);
    m.ordered = mean(v[0]) > mean(v[1]) && mean(v[1]) > mean(v[2]);
    // test-retest: every trainee with attempts 0 and 1
    std::vector<std::vector<double>> rows;
    if (attempts >= 2)
      for (int g = 0; g < 3; ++g)
        for (const auto& s : groups[g]) {
          if (s.attempt != 0) continue;
          for (const auto& t : groups[g])
            if (t.seed == s.seed && t.attempt == 1) {
              const double a = value_of(s, key), b2 = value_of(t, key);
              if (std::isfinite(a) && std::isfinite(b2)) rows.push_back({a, b2});
            }
        }
    m.icc = icc_2_1(rows);
    return m;
  };
  r.total = build("", "total score", true);
  for (const MetricSpec& sp : specs) r.metrics.push_back(build(sp.key, sp.label, sp.higher_is_better));
  r.no_overlap = r.total.overlap_expert_novice == 0 && r.total.group[0].n > 0 && r.total.group[2].n > 0;
  r.intermediates_between = r.total.group[0].mean > r.total.group[1].mean && r.total.group[1].mean > r.total.group[2].mean;
  return r;
}

json::Value to_json(const ValidityReport& r) {
  json::Value o = json::Value::object();
  o.set("report", "validity");
  o.set("format_version", 1);
  o.set("scenario", r.scenario);
  o.set("per_group", r.per_group);
  o.set("attempts", r.attempts);
  o.set("first_seed", static_cast<double>(r.first_seed));
  o.set("no_overlap", r.no_overlap);
  o.set("intermediates_between", r.intermediates_between);
  o.set("total", metric_json(r.total));
  json::Value ms = json::Value::array();
  for (const auto& m : r.metrics) ms.push(metric_json(m));
  o.set("metrics", ms);
  return o;
}

std::string validity_text(const ValidityReport& r) {
  std::string s;
  char line[400];
  std::snprintf(line, sizeof line,
                "validity of '%s': %d trainees per group (seeds %llu..), %d attempt%s each\n"
                "groups: E = scripted:expert, I = scripted:intermediate, N = scripted:novice (first attempts)\n\n",
                r.scenario.c_str(), r.per_group, static_cast<unsigned long long>(r.first_seed), r.attempts,
                r.attempts == 1 ? "" : "s");
  s += line;
  std::snprintf(line, sizeof line, "%-34s %17s %17s %17s %6s %6s %6s %5s %6s\n", "metric", "E mean (sd)", "I mean (sd)",
                "N mean (sd)", "d(E,N)", "AUC EN", "AUC EI", "ovl", "ICC");
  s += line;
  auto row = [&](const MetricValidity& m) {
    char b[3][40];
    for (int g = 0; g < 3; ++g) std::snprintf(b[g], sizeof b[g], "%.4g (%.3g)", m.group[g].mean, m.group[g].sd);
    std::snprintf(line, sizeof line, "%-34s %17s %17s %17s %6.2f %6.2f %6.2f %5d %6.2f%s\n", m.label.substr(0, 34).c_str(),
                  b[0], b[1], b[2], m.d_expert_novice, m.auc_expert_novice, m.auc_expert_intermediate,
                  m.overlap_expert_novice, m.icc, m.ordered ? "" : "  (not ordered E > I > N)");
    s += line;
  };
  row(r.total);
  for (const auto& m : r.metrics) row(m);
  std::snprintf(line, sizeof line,
                "\ncompleted / passed: E %d/%d, I %d/%d, N %d/%d of %d\n"
                "expert and novice totals overlap: %s; intermediates between: %s\n",
                r.total.group[0].completed, r.total.group[0].passed, r.total.group[1].completed,
                r.total.group[1].passed, r.total.group[2].completed, r.total.group[2].passed, r.per_group,
                r.no_overlap ? "no" : "YES", r.intermediates_between ? "yes" : "NO");
  s += line;
  return s;
}

std::string validity_csv(const ValidityReport& r) {
  std::string s =
      "metric,better,expert_mean,expert_sd,intermediate_mean,intermediate_sd,novice_mean,novice_sd,d_expert_novice,"
      "auc_expert_novice,auc_expert_intermediate,auc_intermediate_novice,overlap_expert_novice,ordered,test_retest_icc\n";
  auto field = [&](const std::string& x) {
    s.push_back(',');
    s.append(x);
  };
  auto row = [&](const MetricValidity& m) {
    s.append(m.key);
    field(m.higher_is_better ? "higher" : "lower");
    for (int g = 0; g < 3; ++g) {
      field(num(m.group[g].mean));
      field(num(m.group[g].sd));
    }
    field(num(m.d_expert_novice));
    field(num(m.auc_expert_novice));
    field(num(m.auc_expert_intermediate));
    field(num(m.auc_intermediate_novice));
    field(std::to_string(m.overlap_expert_novice));
    field(m.ordered ? "1" : "0");
    field(std::isfinite(m.icc) ? num(m.icc) : std::string());
    s.push_back('\n');
  };
  row(r.total);
  for (const auto& m : r.metrics) row(m);
  return s;
}

}  // namespace trocar::session
