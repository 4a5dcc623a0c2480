// Cohorts of scripted trainees and their statistics: see cohort.h.
#include "trocar/session/cohort.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>

#include <unistd.h>

#include "trocar/lua/scenario.h"
#include "trocar/metrics/store.h"
#include "trocar/session/session.h"

namespace trocar::session {

namespace fs = std::filesystem;

std::string metric_key(const std::string& name, const std::string& instrument) {
  return instrument.empty() ? name : name + "@" + instrument;
}

Result<std::vector<CohortSession>> run_cohort(const CohortOptions& options, Skill skill, int count,
                                              std::uint64_t first_seed, int attempts) {
  std::vector<CohortSession> out(static_cast<std::size_t>(std::max(0, count) * std::max(1, attempts)));
  const bool temp_db = options.db_path.empty();
  const int threads = std::clamp(options.threads, 1, 8);
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::string first_error;
  auto worker = [&](int thread_index) {
    // one database per thread (SQLite allows one writer at a time)
    // temporary databases in memory-backed /dev/shm when there is one (cohort runs wait on commits)
    std::error_code ec0;
    const fs::path tmp = fs::is_directory("/dev/shm", ec0) ? fs::path("/dev/shm") : fs::temp_directory_path();
    const std::string db = temp_db ? (tmp / ("trocar-cohort-" + std::to_string(::getpid()) + "-" +
                                                                    std::to_string(thread_index) + ".db"))
                                         .string()
                                   : (threads == 1 ? options.db_path : options.db_path + "." + std::to_string(thread_index));
    for (std::size_t k; (k = next.fetch_add(1)) < out.size();) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (!first_error.empty()) return;
      }
      CohortSession& cs = out[k];
      cs.skill = skill;
      cs.seed = first_seed + k / static_cast<std::size_t>(std::max(1, attempts));
      cs.attempt = static_cast<int>(k % static_cast<std::size_t>(std::max(1, attempts)));
      // a fresh load per session: the scenario's Lua state (its counters, handlers' upvalues) belongs
      // to one run
      lua::LoadOptions lo;
      lo.data_root = options.data_root;
      lua::LoadResult loaded = lua::load_scenario(options.scenario_path, lo);
      if (!loaded.ok()) {
        std::lock_guard<std::mutex> lock(mu);
        if (first_error.empty())
          first_error = options.scenario_path + ": " + (loaded.problems.empty() ? "cannot load" : loaded.problems.front().text());
        return;
      }
      lua::Scenario& sc = *loaded.scenario;
      SessionOptions so;
      so.device = std::string("scripted:") + skill_name(skill);
      so.seed = static_cast<std::int64_t>(cs.seed);
      so.attempt = cs.attempt;
      so.trainee = std::string(skill_name(skill)) + "-" + std::to_string(cs.seed);
      so.db_path = db;
      so.progress_interval = 0;
      so.print = [](const std::string&) {};
      auto r = run_session(sc, so);
      if (!r.ok()) {
        std::lock_guard<std::mutex> lock(mu);
        if (first_error.empty()) first_error = r.error().message();
        return;
      }
      cs.outcome = r->outcome;
      cs.score = r->score;
      cs.passed = r->passed;
      cs.session_id = r->session_id;
      auto st = metrics::Store::open(db);
      if (st.ok()) {
        auto mv = st->metrics(r->session_id);
        if (mv.ok())
          for (const metrics::MetricValue& m : *mv) {
            const std::string inst = m.instrument >= 0 && m.instrument < static_cast<int>(sc.world.instruments.size())
                                         ? sc.world.instruments[static_cast<std::size_t>(m.instrument)].name
                                         : "";
            cs.metrics[metric_key(m.name, inst)] = m.value;
          }
      }
      if (options.print) {
        char line[200];
        std::snprintf(line, sizeof line, "  %-12s seed %3llu attempt %d: %-9s score %5.1f%s", skill_name(skill),
                      static_cast<unsigned long long>(cs.seed), cs.attempt, cs.outcome.c_str(), cs.score,
                      cs.passed ? "  passed" : "");
        std::lock_guard<std::mutex> lock(mu);
        options.print(line);
      }
    }
    if (temp_db) {
      std::error_code ec;
      for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix, ec);
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (auto& t : pool) t.join();
  if (!first_error.empty()) return make_error("cohort", first_error);
  return out;
}

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double robust_spread(const std::vector<double>& v) {
  const double m = median(v);
  std::vector<double> d;
  for (double x : v)
    if (std::isfinite(x)) d.push_back(std::fabs(x - m));
  return 1.4826 * median(d);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  return n ? s / n : std::numeric_limits<double>::quiet_NaN();
}

double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) {
      s += (x - m) * (x - m);
      ++n;
    }
  return n > 1 ? std::sqrt(s / (n - 1)) : 0.0;
}

double cohens_d(const std::vector<double>& a, const std::vector<double>& b) {
  const double na = static_cast<double>(a.size()), nb = static_cast<double>(b.size());
  if (na < 2 || nb < 2) return std::numeric_limits<double>::quiet_NaN();
  const double sa = stddev(a), sb = stddev(b);
  const double sp = std::sqrt(((na - 1) * sa * sa + (nb - 1) * sb * sb) / (na + nb - 2));
  const double diff = mean(a) - mean(b);
  if (sp <= 0) return diff == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
  return diff / sp;
}

double auc(const std::vector<double>& a, const std::vector<double>& b) {
  double u = 0;
  for (double x : a)
    for (double y : b) u += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
  return a.empty() || b.empty() ? std::numeric_limits<double>::quiet_NaN()
                                : u / (static_cast<double>(a.size()) * static_cast<double>(b.size()));
}

int overlapping_pairs(const std::vector<double>& a, const std::vector<double>& b) {
  int n = 0;
  for (double x : a)
    for (double y : b) n += x <= y ? 1 : 0;
  return n;
}

double icc_2_1(const std::vector<std::vector<double>>& rows) {
  const std::size_t n = rows.size();
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = rows.front().size();
  if (k < 2) return std::numeric_limits<double>::quiet_NaN();
  double grand = 0;
  std::vector<double> rm(n, 0.0), cm(k, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double x = rows[i][j];
      grand += x;
      rm[i] += x / static_cast<double>(k);
      cm[j] += x / static_cast<double>(n);
    }
  grand /= static_cast<double>(n * k);
  double ssr = 0, ssc = 0, sst = 0;
  for (std::size_t i = 0; i < n; ++i) ssr += static_cast<double>(k) * (rm[i] - grand) * (rm[i] - grand);
  for (std::size_t j = 0; j < k; ++j) ssc += static_cast<double>(n) * (cm[j] - grand) * (cm[j] - grand);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < k; ++j) sst += (rows[i][j] - grand) * (rows[i][j] - grand);
  const double sse = sst - ssr - ssc;
  const double msr = ssr / static_cast<double>(n - 1);
  const double msc = ssc / static_cast<double>(k - 1);
  const double mse = sse / static_cast<double>((n - 1) * (k - 1));
  const double den = msr + static_cast<double>(k - 1) * mse + static_cast<double>(k) * (msc - mse) / static_cast<double>(n);
  return den > 0 ? (msr - mse) / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace trocar::session
