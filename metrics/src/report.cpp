// Report models (JSON) for a session, a trainee and the cohort; every format is rendered from them.
#include "trocar/metrics/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>

#include "report_internal.h"
#include "trocar/metrics/metrics.h"
#include "trocar/metrics/scoring.h"

namespace trocar::metrics {

using json::Value;

std::optional<ReportFormat> parse_report_format(const std::string& name) {
  if (name == "text") return ReportFormat::Text;
  if (name == "json") return ReportFormat::Json;
  if (name == "csv") return ReportFormat::Csv;
  if (name == "html") return ReportFormat::Html;
  return std::nullopt;
}

std::string iso_utc(double unix_s) {
  const auto t = static_cast<std::time_t>(std::floor(unix_s));
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

Value opt(const std::optional<double>& v) { return v ? Value(*v) : Value(); }

Value session_json(const SessionInfo& s) {
  Value v = Value::object();
  v.set("id", static_cast<long long>(s.id));
  v.set("trainee", s.trainee);
  v.set("scenario", s.scenario);
  v.set("scenario_version", s.scenario_version);
  v.set("scenario_hash", s.scenario_hash);
  v.set("device", s.device);
  v.set("engine_version", s.engine_version);
  v.set("start_utc", iso_utc(s.start_unix));
  v.set("start_unix", s.start_unix);
  v.set("end_unix", opt(s.end_unix));
  v.set("duration_s", s.duration_s);
  v.set("outcome", s.outcome);
  v.set("abort_reason", s.abort_reason);
  Value inst = Value::array();
  for (const auto& i : s.instruments) inst.push(i);
  v.set("instruments", inst);
  v.set("sample_rate_hz", s.sample_rate_hz);
  v.set("score", opt(s.score));
  v.set("passed", s.passed ? Value(*s.passed) : Value());
  return v;
}

Result<Value> session_model(Store& store, std::int64_t id) {
  auto info = store.session(id);
  if (!info) return info.error();
  Value m = Value::object();
  m.set("report", "session");
  m.set("format_version", 1);
  m.set("session", session_json(*info));

  auto sc = store.score(id);
  if (!sc) return sc.error();
  Value rules_by_metric = Value::array();
  if (*sc) {
    const StoredScore& s = **sc;
    Value v = Value::object();
    v.set("score", s.score);
    v.set("passed", s.passed);
    v.set("critical_failure", s.critical_failure);
    v.set("critical_reason", s.critical_reason);
    v.set("fls_raw", opt(s.fls_raw));
    v.set("fls_normalized", opt(s.fls_normalized));
    m.set("score", v);
    if (auto d = json::parse(s.details_json, "score details")) rules_by_metric = (*d)["metrics"];
  } else {
    m.set("score", Value());
  }

  auto steps = store.step_results(id);
  if (!steps) return steps.error();
  Value sv = Value::array();
  for (const auto& st : *steps) {
    Value o = Value::object();
    o.set("name", st.name);
    o.set("order", st.order);
    o.set("t_start", st.t_start);
    o.set("t_end", st.t_end);
    o.set("duration_s", st.t_end - st.t_start);
    o.set("completed", st.completed);
    sv.push(o);
  }
  m.set("steps", sv);

  ScoringRules rules;
  if (auto js = json::parse(info->scoring_rules_json, "scoring rules"))
    if (auto r = rules_from_json(*js)) rules = std::move(*r);
  auto metrics = store.metrics(id);
  if (!metrics) return metrics.error();
  Value mv = Value::array();
  for (const auto& x : *metrics) {
    Value o = Value::object();
    o.set("name", x.name);
    o.set("instrument", x.instrument);
    o.set("instrument_name", x.instrument >= 0 && x.instrument < static_cast<int>(info->instruments.size())
                                 ? Value(info->instruments[static_cast<std::size_t>(x.instrument)])
                                 : Value(x.instrument < 0 ? "all" : "instrument " + std::to_string(x.instrument)));
    o.set("value", std::isfinite(x.value) ? Value(x.value) : Value());
    o.set("unit", x.unit);
    o.set("source", x.source);
    // the benchmark of this metric, from the rules the session was scored with
    Value bench, tol, weight, dir, score, spread, z, z_band, expert;
    for (const auto& r : rules_by_metric.items()) {
      if (r["metric"].as_string() == x.name && static_cast<int>(r["instrument"].as_number(-1)) == x.instrument) {
        bench = r["benchmark"];
        tol = r["tolerance"];
        weight = r["weight"];
        dir = r["direction"];
        score = r["score"];
        spread = r["spread"];
        z = r["z"];
        // at expert level: the rule scores 100 (within the expert band, or at or better than an
        // absolute benchmark) and the value is within its limit
        expert = Value(r["score"].as_number(0) >= 100.0 - 1e-9 && !r["over_limit"].as_bool(false));
        for (const auto& rule : rules.metrics)
          if (rule.metric == x.name && rule.instrument == x.instrument && rule.spread > 0) z_band = rule.z_band;
      }
    }
    o.set("benchmark", bench);
    o.set("tolerance", tol);
    o.set("weight", weight);
    o.set("direction", dir);
    o.set("score", score);
    o.set("spread", spread);
    o.set("z_band", z_band);
    o.set("z", z);
    o.set("expert_level", expert);
    mv.push(o);
  }
  m.set("metrics", mv);

  auto events = store.events(id);
  if (!events) return events.error();
  Value ev = Value::array();
  for (const auto& e : *events) {
    Value o = Value::object();
    o.set("t", e.t);
    o.set("type", e.type);
    auto payload = json::parse(e.payload_json, "event payload");
    o.set("payload", payload ? *payload : Value(e.payload_json));
    ev.push(o);
  }
  m.set("events", ev);

  auto samples = store.samples(id);
  if (!samples) return samples.error();
  m.set("path", detail::path_model(*info, *samples));
  return m;
}

Result<Value> trainee_model(Store& store, const std::string& trainee) {
  SessionFilter f;
  f.trainee = trainee;
  auto sessions = store.sessions(f);
  if (!sessions) return sessions.error();
  if (sessions->empty()) return make_error(store.path(), "no sessions for trainee '" + trainee + "'");
  Value m = Value::object();
  m.set("report", "trainee");
  m.set("format_version", 1);
  m.set("trainee", trainee);
  Value list = Value::array();
  std::map<std::string, std::vector<const SessionInfo*>> by_scenario;
  for (const auto& s : *sessions) {
    list.push(session_json(s));
    by_scenario[s.scenario].push_back(&s);
  }
  m.set("sessions", list);
  Value curves = Value::array();
  for (const auto& [scenario, ss] : by_scenario) {
    Value c = Value::object();
    c.set("scenario", scenario);
    Value pts = Value::array();
    std::optional<double> first, last, best;
    for (const auto* s : ss) {
      if (!s->score) continue;
      Value p = Value::object();
      p.set("session", static_cast<long long>(s->id));
      p.set("start_unix", s->start_unix);
      p.set("score", *s->score);
      p.set("duration_s", s->duration_s);
      pts.push(p);
      if (!first) first = *s->score;
      last = *s->score;
      best = best ? std::max(*best, *s->score) : *s->score;
    }
    c.set("points", pts);
    c.set("first_score", opt(first));
    c.set("last_score", opt(last));
    c.set("best_score", opt(best));
    if (auto r = detail::add_progress(store, ss, c); !r) return r.error();
    curves.push(c);
  }
  m.set("learning_curves", curves);
  return m;
}

Result<Value> cohort_model(Store& store) {
  auto sessions = store.sessions();
  if (!sessions) return sessions.error();
  if (sessions->empty()) return make_error(store.path(), "no sessions in this database yet (run a session first)");
  Value m = Value::object();
  m.set("report", "cohort");
  m.set("format_version", 1);
  std::map<std::string, std::map<std::string, std::vector<const SessionInfo*>>> grid;
  for (const auto& s : *sessions) grid[s.scenario][s.trainee].push_back(&s);
  Value scenarios = Value::array();
  for (const auto& [scenario, trainees] : grid) {
    Value sc = Value::object();
    sc.set("scenario", scenario);
    Value rows = Value::array();
    Value pass;  // the pass mark of the scenario (from the first trainee's benchmarks)
    for (const auto& [trainee, ss] : trainees) {
      int completed = 0, passed = 0, scored = 0;
      double sum = 0;
      std::optional<double> best, last, best_time;
      for (const auto* s : ss) {
        if (s->outcome == "completed") {
          ++completed;
          best_time = best_time ? std::min(*best_time, s->duration_s) : s->duration_s;
        }
        if (s->passed && *s->passed) ++passed;
        if (s->score) {
          ++scored;
          sum += *s->score;
          best = best ? std::max(*best, *s->score) : *s->score;
          last = *s->score;
        }
      }
      Value r = Value::object();
      r.set("trainee", trainee);
      r.set("sessions", static_cast<int>(ss.size()));
      r.set("completed", completed);
      r.set("passed", passed);
      r.set("best_score", opt(best));
      r.set("last_score", opt(last));
      r.set("mean_score", scored ? Value(sum / scored) : Value());
      r.set("best_time_s", opt(best_time));
      Value progress = Value::object();
      if (auto ok = detail::add_progress(store, ss, progress); !ok) return ok.error();
      const Value& prof = progress["proficiency"];
      r.set("attempts", progress["attempts"]);
      r.set("attempts_to_proficiency", prof["attempts_to_proficiency"]);
      r.set("proficiency", prof["status"]);
      Value scores = Value::array();
      for (const auto& a : progress["attempt_list"].items())
        if (a["score"].is_number()) {
          Value p = Value::object();
          p.set("attempt", a["attempt"]);
          p.set("session", a["session"]);
          p.set("score", a["score"]);
          scores.push(p);
        }
      r.set("scores", scores);
      if (pass.is_null()) pass = progress["pass_score"];
      rows.push(r);
    }
    sc.set("trainees", rows);
    sc.set("pass_score", pass);
    scenarios.push(sc);
  }
  m.set("scenarios", scenarios);
  return m;
}

}  // namespace

Result<Value> report_model(Store& store, const ReportRequest& request) {
  if (request.session) return session_model(store, *request.session);
  if (request.trainee) return trainee_model(store, *request.trainee);
  return cohort_model(store);
}

Result<std::string> make_report(Store& store, const ReportRequest& request) {
  auto m = report_model(store, request);
  if (!m) return m.error();
  switch (request.format) {
    case ReportFormat::Json: return m->dump(2) + "\n";
    case ReportFormat::Csv: return detail::csv_report(*m);
    case ReportFormat::Html: return detail::html_report(store, *m, request);
    case ReportFormat::Text: break;
  }
  return detail::text_report(*m);
}

}  // namespace trocar::metrics
