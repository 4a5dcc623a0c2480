// Report models (JSON) for a session, a trainee and the cohort, and their text and CSV renderings.
#include "trocar/metrics/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>

#include "report_internal.h"
#include "trocar/metrics/metrics.h"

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
    Value bench, tol, weight, dir, score;
    for (const auto& r : rules_by_metric.items()) {
      if (r["metric"].as_string() == x.name && static_cast<int>(r["instrument"].as_number(-1)) == x.instrument) {
        bench = r["benchmark"];
        tol = r["tolerance"];
        weight = r["weight"];
        dir = r["direction"];
        score = r["score"];
      }
    }
    o.set("benchmark", bench);
    o.set("tolerance", tol);
    o.set("weight", weight);
    o.set("direction", dir);
    o.set("score", score);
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
    curves.push(c);
  }
  m.set("learning_curves", curves);
  return m;
}

Result<Value> cohort_model(Store& store) {
  auto sessions = store.sessions();
  if (!sessions) return sessions.error();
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
      rows.push(r);
    }
    sc.set("trainees", rows);
    scenarios.push(sc);
  }
  m.set("scenarios", scenarios);
  return m;
}

std::string num(const Value& v, int decimals = 3) {
  if (!v.is_number()) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v.as_number());
  return buf;
}

std::string pad(const std::string& s, std::size_t w) { return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' '); }

std::string text_report(const Value& m) {
  std::string o;
  const std::string kind = m["report"].as_string();
  if (kind == "session") {
    const Value& s = m["session"];
    o += "Session " + num(s["id"], 0) + ": " + s["trainee"].as_string() + " / " + s["scenario"].as_string() + " " +
         s["scenario_version"].as_string() + "\n";
    o += "  started   " + s["start_utc"].as_string() + ", duration " + num(s["duration_s"], 1) + " s, device " +
         s["device"].as_string() + ", engine " + s["engine_version"].as_string() + "\n";
    o += "  outcome   " + s["outcome"].as_string();
    if (!s["abort_reason"].as_string().empty()) o += " (" + s["abort_reason"].as_string() + ")";
    o += "\n";
    const Value& sc = m["score"];
    if (sc.is_object()) {
      o += "  score     " + num(sc["score"], 1) + " / 100, " + (sc["passed"].as_bool() ? "PASS" : "FAIL");
      if (sc["critical_failure"].as_bool()) o += " (critical error: " + sc["critical_reason"].as_string() + ")";
      if (sc["fls_raw"].is_number()) o += "; FLS-style " + num(sc["fls_raw"], 1) + " s (" + num(sc["fls_normalized"], 1) + ")";
      o += "\n";
    } else {
      o += "  score     not scored\n";
    }
    if (!m["steps"].items().empty()) {
      o += "\nSteps\n";
      for (const auto& st : m["steps"].items())
        o += "  " + pad(st["name"].as_string(), 32) + pad(num(st["duration_s"], 1) + " s", 12) +
             (st["completed"].as_bool() ? "done" : "not completed") + "\n";
    }
    o += "\nMetrics                                         value        unit    benchmark  score\n";
    for (const auto& x : m["metrics"].items()) {
      o += "  " + pad(x["name"].as_string() + " [" + x["instrument_name"].as_string() + "]", 46) + pad(num(x["value"], 4), 13) +
           pad(x["unit"].as_string(), 8) + pad(num(x["benchmark"], 3), 11) + num(x["score"], 0) + "\n";
    }
    o += "\nEvents (" + std::to_string(m["events"].items().size()) + ")\n";
    for (const auto& e : m["events"].items())
      o += "  " + pad(num(e["t"], 3) + " s", 12) + pad(e["type"].as_string(), 24) + e["payload"].dump() + "\n";
  } else if (kind == "trainee") {
    o += "Trainee " + m["trainee"].as_string() + ": " + std::to_string(m["sessions"].items().size()) + " sessions\n\n";
    o += "  id     started               scenario              outcome    duration  score\n";
    for (const auto& s : m["sessions"].items())
      o += "  " + pad(num(s["id"], 0), 7) + pad(s["start_utc"].as_string(), 22) + pad(s["scenario"].as_string(), 22) +
           pad(s["outcome"].as_string(), 11) + pad(num(s["duration_s"], 1) + " s", 10) + num(s["score"], 1) + "\n";
    o += "\nLearning curves\n";
    for (const auto& c : m["learning_curves"].items()) {
      o += "  " + pad(c["scenario"].as_string(), 22) + "first " + num(c["first_score"], 1) + ", last " +
           num(c["last_score"], 1) + ", best " + num(c["best_score"], 1) + ":";
      for (const auto& p : c["points"].items()) {
        o += ' ';
        o += num(p["score"], 0);
      }
      o += "\n";
    }
  } else {
    o += "Cohort\n";
    for (const auto& sc : m["scenarios"].items()) {
      o += "\n" + sc["scenario"].as_string() + "\n";
      o += "  trainee               sessions completed passed  best   last   mean   best time\n";
      for (const auto& r : sc["trainees"].items())
        o += "  " + pad(r["trainee"].as_string(), 22) + pad(num(r["sessions"], 0), 9) + pad(num(r["completed"], 0), 10) +
             pad(num(r["passed"], 0), 7) + pad(num(r["best_score"], 1), 7) + pad(num(r["last_score"], 1), 7) +
             pad(num(r["mean_score"], 1), 7) + num(r["best_time_s"], 1) + " s\n";
    }
  }
  return o;
}

std::string csv_field(const Value& v) {
  std::string s = v.is_string() ? v.as_string() : v.is_null() ? "" : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string csv_report(const Value& m) {
  std::string o;
  auto row = [&](std::initializer_list<Value> fields) {
    bool first = true;
    for (const auto& f : fields) {
      if (!first) o += ',';
      o += csv_field(f);
      first = false;
    }
    o += '\n';
  };
  const std::string kind = m["report"].as_string();
  if (kind == "session") {
    const std::string id = num(m["session"]["id"], 0);
    row({"session", "kind", "name", "instrument", "value", "unit", "benchmark", "tolerance", "weight", "score"});
    for (const auto& st : m["steps"].items())
      row({id, "step", st["name"], Value(), st["duration_s"], "s", Value(), Value(), Value(), Value()});
    for (const auto& x : m["metrics"].items())
      row({id, "metric", x["name"], x["instrument_name"], x["value"], x["unit"], x["benchmark"], x["tolerance"], x["weight"], x["score"]});
    if (m["score"].is_object())
      row({id, "score", "total", Value(), m["score"]["score"], "0-100", Value(), Value(), Value(), m["score"]["score"]});
  } else if (kind == "trainee") {
    row({"trainee", "session", "start_utc", "scenario", "outcome", "duration_s", "score", "passed"});
    for (const auto& s : m["sessions"].items())
      row({m["trainee"], s["id"], s["start_utc"], s["scenario"], s["outcome"], s["duration_s"], s["score"], s["passed"]});
  } else {
    row({"scenario", "trainee", "sessions", "completed", "passed", "best_score", "last_score", "mean_score", "best_time_s"});
    for (const auto& sc : m["scenarios"].items())
      for (const auto& r : sc["trainees"].items())
        row({sc["scenario"], r["trainee"], r["sessions"], r["completed"], r["passed"], r["best_score"], r["last_score"],
             r["mean_score"], r["best_time_s"]});
  }
  return o;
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
    case ReportFormat::Csv: return csv_report(*m);
    case ReportFormat::Html: return detail::html_report(store, *m);
    case ReportFormat::Text: break;
  }
  return text_report(*m);
}

}  // namespace trocar::metrics
